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

# FreeType draws the labels and the contact sheet's captions (render/label_text.cpp).
find_package(Freetype QUIET)

if(NOT KB_OSMESA_TARGET OR NOT KB_OIIO_TARGET OR NOT FREETYPE_FOUND)
  set(missing "")
  if(NOT KB_OSMESA_TARGET)
    list(APPEND missing "OSMesa (Debian/Ubuntu: libosmesa6-dev)")
  endif()
  if(NOT KB_OIIO_TARGET)
    list(APPEND missing "OpenImageIO (Debian/Ubuntu: libopenimageio-dev)")
  endif()
  if(NOT FREETYPE_FOUND)
    list(APPEND missing "FreeType (Debian/Ubuntu: libfreetype-dev)")
  endif()
  list(JOIN missing " and " missing)
  message(FATAL_ERROR "KEYBAKE_RENDER is ON but ${missing} was not found. Install it "
                      "(scripts/install-deps.sh) or configure with -DKEYBAKE_RENDER=OFF.")
endif()
message(STATUS "keybake render: OSMesa + OpenImageIO ${OpenImageIO_VERSION} + FreeType ${FREETYPE_VERSION_STRING}")

# Video outputs (-o anim.mp4 / .mov / .webm) through FFmpeg's libraries (Debian:
# libavcodec-dev libavformat-dev libswscale-dev): built when they are found (AUTO), required
# (ON) or left out (OFF). Users of keybake_render_loader (the CLI, --version) get
# KEYBAKE_HAS_VIDEO with them.
set(KEYBAKE_VIDEO AUTO CACHE STRING "Video outputs through FFmpeg's libraries: AUTO, ON, OFF")
set_property(CACHE KEYBAKE_VIDEO PROPERTY STRINGS AUTO ON OFF)
set(KB_HAS_VIDEO OFF)
if(NOT KEYBAKE_VIDEO STREQUAL "OFF" AND PkgConfig_FOUND)
  pkg_check_modules(KB_LIBAV QUIET IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
  if(KB_LIBAV_FOUND)
    set(KB_HAS_VIDEO ON)
  endif()
endif()
if(KEYBAKE_VIDEO STREQUAL "ON" AND NOT KB_HAS_VIDEO)
  message(FATAL_ERROR "KEYBAKE_VIDEO is ON but FFmpeg's libraries were not found (Debian: "
                      "libavcodec-dev libavformat-dev libswscale-dev; scripts/install-deps.sh)")
endif()
if(KB_HAS_VIDEO)
  message(STATUS "keybake render: video (MP4, MOV, WebM) through libavcodec ${KB_LIBAV_libavcodec_VERSION}")
else()
  message(STATUS "keybake render: no video outputs (FFmpeg's libraries not found or KEYBAKE_VIDEO=OFF)")
endif()

# keybake_render: the renderer's code, position independent so it can go into the plugin.
# render_bench.cpp is here too: `keybake bench` runs it through the plugin.
file(GLOB KB_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER KB_RENDER_SOURCES EXCLUDE REGEX "/(plugin_entry|plugin_loader)\\.cpp$")
if(NOT KB_HAS_VIDEO)
  list(FILTER KB_RENDER_SOURCES EXCLUDE REGEX "/video_file\\.cpp$")
endif()
add_library(keybake_render STATIC ${KB_RENDER_SOURCES})
kb_library(keybake_render)
target_link_libraries(keybake_render PUBLIC keybake_io ${KB_OSMESA_TARGET} ${KB_OIIO_TARGET}
                                            Freetype::Freetype)
if(KB_HAS_VIDEO)
  target_link_libraries(keybake_render PUBLIC PkgConfig::KB_LIBAV)
  target_compile_definitions(keybake_render PUBLIC KEYBAKE_HAS_VIDEO)
endif()

# The plugin keybake loads for `keybake render` only (render/plugin_loader.cpp): OSMesa pulls in
# LLVM and OpenImageIO some 250 codec libraries; linked into keybake itself they would cost
# every bake and info over a second and 180 MB before it starts. It links the same (position
# independent) core/ and io/ libraries as the binary.
add_library(keybake-render MODULE ${CMAKE_CURRENT_SOURCE_DIR}/plugin_entry.cpp)
set_target_properties(keybake-render PROPERTIES PREFIX "" SUFFIX ".so" CXX_VISIBILITY_PRESET hidden)
target_compile_options(keybake-render PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake-render PRIVATE keybake_render)
target_link_options(keybake-render PRIVATE -Wl,--as-needed)
# Every symbol resolved at link time, not at dlopen. Not under sanitizers: their runtime is
# linked into the executable only, and the plugin's instrumentation calls resolve to it.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_link_options(keybake-render PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS keybake-render LIBRARY DESTINATION lib/keybake)  # where plugin_loader.cpp looks

# The host side: finds and opens the plugin (keybake render, keybake bench). Users of it get
# KEYBAKE_HAS_RENDER.
add_library(keybake_render_loader STATIC ${CMAKE_CURRENT_SOURCE_DIR}/plugin_loader.cpp)
kb_library(keybake_render_loader)
target_link_libraries(keybake_render_loader PUBLIC keybake_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(keybake_render_loader PUBLIC KEYBAKE_HAS_RENDER)
if(KB_HAS_VIDEO)
  target_compile_definitions(keybake_render_loader PUBLIC KEYBAKE_HAS_VIDEO)
endif()
