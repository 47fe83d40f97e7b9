# core/: meshes, pose sets, time, schemes, the blend (CPU backend) and the bake loop. Knows
# no files, no GL and no device.
file(GLOB KB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(keybake_core STATIC ${KB_CORE_SOURCES})
kb_library(keybake_core)
target_link_libraries(keybake_core PUBLIC Threads::Threads)
target_compile_definitions(keybake_core PUBLIC KEYBAKE_VERSION="${PROJECT_VERSION}")
# No fused multiply-add contraction in any C++ that includes core/ (the blend body, normals):
# the CPU then rounds every product and sum as the CUDA kernels built with --fmad=false do,
# also on hosts whose -march has FMA (x86-64-v3, aarch64), and the backends agree bit for bit.
target_compile_options(keybake_core PUBLIC
  $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<CXX_COMPILER_ID:GNU,Clang,AppleClang>>:-ffp-contract=off>)
