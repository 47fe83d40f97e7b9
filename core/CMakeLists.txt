# core/: meshes, pose sets, time, schemes, the blend (CPU backend) and the bake loop. Knows
# no files, no GL and no device.
file(GLOB KB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(keybake_core STATIC ${KB_CORE_SOURCES})
kb_library(keybake_core)
target_link_libraries(keybake_core PUBLIC Threads::Threads)
target_compile_definitions(keybake_core PUBLIC KEYBAKE_VERSION="${PROJECT_VERSION}")
