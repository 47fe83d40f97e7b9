# cli/: the keybake command. keybake_cli holds the commands and the plain functions that
# check flags (cli/options.h), so tests call them directly; main.cpp only parses and maps
# errors to exit codes.
file(GLOB KB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER KB_CLI_SOURCES EXCLUDE REGEX "/cli/(main|huge_pages)\\.cpp$")
if(NOT TARGET keybake_render_loader)
  list(FILTER KB_CLI_SOURCES EXCLUDE REGEX "/cli/render_[a-z_]+\\.cpp$")
endif()
add_library(keybake_cli STATIC ${KB_CLI_SOURCES})
kb_library(keybake_cli)
target_link_libraries(keybake_cli PUBLIC keybake_io keybake_bench CLI11::CLI11
                                         nlohmann_json::nlohmann_json)
# Their KEYBAKE_HAS_CUDA / KEYBAKE_HAS_RENDER reach every user of keybake_cli.
if(TARGET keybake_cuda)
  target_link_libraries(keybake_cli PUBLIC keybake_cuda)
endif()
if(TARGET keybake_render_loader)
  target_link_libraries(keybake_cli PUBLIC keybake_render_loader)
endif()

# huge_pages.cpp replaces operator new: the executable's alone (see the file).
add_executable(keybake main.cpp huge_pages.cpp)
target_compile_options(keybake PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake PRIVATE keybake_cli)
if(TARGET keybake-render)
  add_dependencies(keybake keybake-render)
endif()
