cmake_minimum_required(VERSION 3.25)
project(keybake VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KEYBAKE_TESTS "Build the test suite" ON)
option(KEYBAKE_WERROR "Treat warnings in keybake's own code as errors" OFF)
option(KEYBAKE_RENDER "Build the OSMesa renderer (keybake render)" ON)
set(KEYBAKE_CUDA AUTO CACHE STRING "Build the CUDA backend: AUTO (when nvcc is found), ON, OFF")
set_property(CACHE KEYBAKE_CUDA PROPERTY STRINGS AUTO ON OFF)

find_package(Threads REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(meshoptimizer REQUIRED)

set(KB_WARNINGS -Wall -Wextra -Wshadow -Wno-unused-parameter)
if(KEYBAKE_WERROR)
  # -Wrestrict stays a warning: GCC 12 reports it falsely inside std::string's operator+
  # (GCC bug 105329).
  list(APPEND KB_WARNINGS -Werror -Wno-error=restrict)
endif()

# core + io: everything but the command line.
file(GLOB KB_CORE_SOURCES CONFIGURE_DEPENDS core/*.cpp)
file(GLOB KB_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
add_library(keybake_lib STATIC ${KB_CORE_SOURCES} ${KB_IO_SOURCES})
target_include_directories(keybake_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(keybake_lib PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake_lib PUBLIC Threads::Threads
                      PRIVATE OpenMeshCore TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer)
target_compile_definitions(keybake_lib PUBLIC KEYBAKE_VERSION="${PROJECT_VERSION}")

# The procedural figure (tests/support/figure.h): the shipped sample, the tests and the
# meshes keybake bench renders.
add_library(keybake_figure STATIC tests/support/figure.cpp tests/support/blender_ply.cpp)
target_compile_options(keybake_figure PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake_figure PUBLIC keybake_lib)

# cli/render_*.cpp are added by render/CMakeLists.txt when the renderer is built.
file(GLOB KB_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp bench/*.cpp)
list(FILTER KB_CLI_SOURCES EXCLUDE REGEX "/cli/render_[a-z_]+\\.cpp$")
add_executable(keybake ${KB_CLI_SOURCES})
target_compile_options(keybake PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake PRIVATE keybake_lib keybake_figure CLI11::CLI11 nlohmann_json::nlohmann_json)

# Writes the shipped sample (samples/wave) from the procedural figure in tests/support.
add_executable(keybake-make-sample tools/make_sample.cpp)
target_link_libraries(keybake-make-sample PRIVATE keybake_figure)

# Prints the weight tables of docs/schemes.md.
add_executable(keybake-weights-table tools/weights_table.cpp)
target_link_libraries(keybake-weights-table PRIVATE keybake_lib)

if(KEYBAKE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  # tests/render and tests/cuda are added by render/ and cuda/ when those are built.
  file(GLOB_RECURSE KB_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cpp)
  list(FILTER KB_TEST_SOURCES EXCLUDE REGEX "/tests/(render|cuda|fuzz)/")
  add_executable(keybake_tests ${KB_TEST_SOURCES} tests/support/fixtures.cpp)
  target_compile_options(keybake_tests PRIVATE ${KB_WARNINGS})
  target_link_libraries(keybake_tests PRIVATE keybake_lib keybake_figure OpenMeshCore TinyGLTF::TinyGLTF
                                            nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(keybake_tests PRIVATE
    KEYBAKE_EXE="$<TARGET_FILE:keybake>"
    KEYBAKE_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(keybake_tests keybake)
  include(GoogleTest)
  gtest_discover_tests(keybake_tests DISCOVERY_TIMEOUT 60)
endif()

# Optional parts, each in its own directory: they add their library to keybake (and their
# tests to keybake_tests) and define KEYBAKE_HAS_RENDER / KEYBAKE_HAS_CUDA for cli/.
add_subdirectory(render)
add_subdirectory(cuda)

# libFuzzer targets for the readers and parsers (clang only; docs/reliability.md).
option(KEYBAKE_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(KEYBAKE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
