# The OSMesa renderer (keybake render): a FrameSink that draws every baked frame offscreen
# with Mesa's llvmpipe and writes PNG/GIF through OpenImageIO. Needs no display and no GPU.
if(NOT KEYBAKE_RENDER)
  message(STATUS "keybake render: off (KEYBAKE_RENDER=OFF)")
  return()
endif()

# OSMesa: pkg-config osmesa (libosmesa6-dev), else a plain library + header search.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(KB_OSMESA QUIET IMPORTED_TARGET osmesa)
endif()
if(KB_OSMESA_FOUND)
  set(KB_OSMESA_TARGET PkgConfig::KB_OSMESA)
else()
  find_library(KB_OSMESA_LIBRARY NAMES OSMesa OSMesa32 OSMesa16)
  find_path(KB_OSMESA_INCLUDE_DIR GL/osmesa.h)
  if(KB_OSMESA_LIBRARY AND KB_OSMESA_INCLUDE_DIR)
    add_library(kb_osmesa INTERFACE)
    target_link_libraries(kb_osmesa INTERFACE ${KB_OSMESA_LIBRARY})
    target_include_directories(kb_osmesa INTERFACE ${KB_OSMESA_INCLUDE_DIR})
    set(KB_OSMESA_TARGET kb_osmesa)
  endif()
endif()

# OpenImageIO: pkg-config first. Debian 12's CMake config (OIIO 2.4) stops configuration
# with a fatal error when the command-line tools (openimageio-tools) are not installed, as
# it checks for /usr/bin/iconvert & co, so it is only the fallback.
if(PkgConfig_FOUND)
  pkg_check_modules(KB_OIIO QUIET IMPORTED_TARGET OpenImageIO)
endif()
if(KB_OIIO_FOUND)
  set(KB_OIIO_TARGET PkgConfig::KB_OIIO)
  set(OpenImageIO_VERSION ${KB_OIIO_VERSION})
else()
  find_package(OpenImageIO CONFIG QUIET)
  if(OpenImageIO_FOUND)
    set(KB_OIIO_TARGET OpenImageIO::OpenImageIO)
  endif()
endif()

if(NOT KB_OSMESA_TARGET OR NOT KB_OIIO_TARGET)
  set(missing "")
  if(NOT KB_OSMESA_TARGET)
    list(APPEND missing "OSMesa (Debian/Ubuntu: libosmesa6-dev)")
  endif()
  if(NOT KB_OIIO_TARGET)
    list(APPEND missing "OpenImageIO (Debian/Ubuntu: libopenimageio-dev)")
  endif()
  list(JOIN missing " and " missing)
  message(FATAL_ERROR "KEYBAKE_RENDER is ON but ${missing} was not found. Install it "
                      "(scripts/install-deps.sh) or configure with -DKEYBAKE_RENDER=OFF.")
endif()
message(STATUS "keybake render: OSMesa + OpenImageIO ${OpenImageIO_VERSION}")

# keybake_render: the renderer's code, position independent so it can go into the plugin.
# It names no core library: the plugin links its own PIC copy of core (below), the tests link
# keybake_lib. render_bench.cpp is here too: `keybake bench` runs it through the plugin.
file(GLOB KB_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER KB_RENDER_SOURCES EXCLUDE REGEX "/render_plugin\\.cpp$")
add_library(keybake_render STATIC ${KB_RENDER_SOURCES})
set_target_properties(keybake_render PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                CXX_VISIBILITY_PRESET hidden)
target_include_directories(keybake_render PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_options(keybake_render PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake_render PUBLIC ${KB_OSMESA_TARGET} ${KB_OIIO_TARGET} Threads::Threads)

# The plugin keybake loads for `keybake render` only (cli/render_command.cpp): OSMesa pulls in
# LLVM and OpenImageIO some 250 codec libraries; linked into keybake itself they would cost
# every bake and info over a second and 180 MB before it starts. It carries the parts of
# core/ and io/ the renderer calls, compiled position independent.
add_library(keybake_render_core STATIC ${KB_CORE_SOURCES} ${CMAKE_SOURCE_DIR}/io/atomic_file.cpp
                                       ${CMAKE_SOURCE_DIR}/io/frame_pattern.cpp)
set_target_properties(keybake_render_core PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                     CXX_VISIBILITY_PRESET hidden)
target_include_directories(keybake_render_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(keybake_render_core PUBLIC Threads::Threads)
add_library(keybake-render MODULE ${CMAKE_CURRENT_SOURCE_DIR}/render_plugin.cpp)
set_target_properties(keybake-render PROPERTIES PREFIX "" SUFFIX ".so"
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
target_compile_options(keybake-render PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake-render PRIVATE keybake_render keybake_render_core)
# Every symbol resolved at link time, not at dlopen. Not under sanitizers: their runtime is
# linked into the executable only, and the plugin's instrumentation calls resolve to it.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_link_options(keybake-render PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS keybake-render LIBRARY DESTINATION lib/keybake)

target_sources(keybake PRIVATE ${CMAKE_SOURCE_DIR}/cli/render_command.cpp
                               ${CMAKE_SOURCE_DIR}/cli/render_plugin.cpp)
target_link_libraries(keybake PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(keybake PRIVATE KEYBAKE_HAS_RENDER)
add_dependencies(keybake keybake-render)

if(TARGET keybake_tests)
  file(GLOB KB_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/render/*_test.cpp)
  target_sources(keybake_tests PRIVATE ${KB_RENDER_TESTS})
  target_link_libraries(keybake_tests PRIVATE keybake_render)
  target_compile_definitions(keybake_tests PRIVATE KEYBAKE_HAS_RENDER)
  # Rendering tests write their failed images (actual + difference) here for a person.
  set_source_files_properties(${KB_RENDER_TESTS} PROPERTIES COMPILE_DEFINITIONS
    "KEYBAKE_RENDER_ARTIFACTS=\"${CMAKE_BINARY_DIR}/render-test-artifacts\"")
endif()
