# keybake bench: blend, disk, glTF, render and CUDA rows, each against the machine's own
# limit. The render rows run inside the render plugin; the CUDA rows when keybake_cuda is built.
file(GLOB KB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(keybake_bench STATIC ${KB_BENCH_SOURCES})
kb_library(keybake_bench)
target_link_libraries(keybake_bench PUBLIC keybake_io keybake_figure PRIVATE nlohmann_json::nlohmann_json)
if(TARGET keybake_cuda)
  target_link_libraries(keybake_bench PRIVATE keybake_cuda)
endif()
if(TARGET keybake_render_loader)
  target_link_libraries(keybake_bench PRIVATE keybake_render_loader)
endif()
