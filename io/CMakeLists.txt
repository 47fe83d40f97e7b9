# io/: pose readers (PLY/OFF of our own, OpenMesh for OBJ/STL/OM), inputs, the output-format
# table and every file writer (per-frame meshes, PC2, glTF), atomic output.
file(GLOB KB_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(keybake_io STATIC ${KB_IO_SOURCES})
kb_library(keybake_io)
target_link_libraries(keybake_io PUBLIC keybake_core PRIVATE OpenMeshCore meshoptimizer::meshoptimizer)
