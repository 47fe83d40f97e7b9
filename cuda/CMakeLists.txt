# The CUDA backend (docs/cuda.md#building): built when nvcc is found (KEYBAKE_CUDA=AUTO, the
# default) or required (ON: the configure fails without nvcc); never with OFF. Defines
# keybake_cuda (whose users, cli/ and bench/, get KEYBAKE_HAS_CUDA) and the keybake-cuda-bench
# tool that scripts/gpu-check.sh runs; tests/CMakeLists.txt adds the GPU tests when it exists.

if(KEYBAKE_CUDA STREQUAL "OFF")
  message(STATUS "keybake: CUDA backend off (KEYBAKE_CUDA=OFF)")
  return()
endif()
if(NOT KEYBAKE_CUDA MATCHES "^(AUTO|ON)$")
  message(FATAL_ERROR "KEYBAKE_CUDA=${KEYBAKE_CUDA}: use AUTO, ON or OFF")
endif()

include(CheckLanguage)
check_language(CUDA)
if(NOT CMAKE_CUDA_COMPILER)
  # check_language finds no CUDA compiler when nvcc is missing, and also when it cannot build
  # a test program (a host compiler nvcc does not support, an architecture it lacks).
  find_program(KB_NVCC nvcc NO_CMAKE_SYSTEM_PATH)
  if(KB_NVCC)
    string(CONCAT KB_NO_CUDA "${KB_NVCC} cannot build a test program (why: "
                  "CMakeFiles/CMakeError.log; a host compiler newer than nvcc knows needs "
                  "-allow-unsupported-compiler in CUDAFLAGS)")
  else()
    set(KB_NO_CUDA "no CUDA compiler (nvcc) was found: put nvcc on the PATH or set CMAKE_CUDA_COMPILER")
  endif()
  if(KEYBAKE_CUDA STREQUAL "ON")
    message(FATAL_ERROR "KEYBAKE_CUDA=ON but ${KB_NO_CUDA}; or use -DKEYBAKE_CUDA=AUTO|OFF")
  endif()
  message(STATUS "keybake: CUDA backend not built (KEYBAKE_CUDA=AUTO: ${KB_NO_CUDA})")
  return()
endif()

# Real code for the GPUs people have (Turing, Ampere, Ada, Hopper) and compute_90 PTX that
# the driver compiles for anything newer (Blackwell). CUDA 13 still supports sm_75.
set(KEYBAKE_CUDA_ARCHITECTURES "75-real;80-real;86-real;89-real;90-real;90-virtual"
    CACHE STRING "CUDA_ARCHITECTURES of the keybake kernels")

enable_language(CUDA)
find_package(CUDAToolkit REQUIRED)
message(STATUS "keybake: CUDA backend on (nvcc ${CMAKE_CUDA_COMPILER_VERSION}, "
               "architectures ${KEYBAKE_CUDA_ARCHITECTURES})")

add_library(keybake_cuda STATIC blend_kernel.cu normals_kernel.cu cuda_device.cpp
                                cuda_backend.cpp blend_timing.cpp)
target_link_libraries(keybake_cuda PUBLIC keybake_core CUDA::cudart_static)
# Users of keybake_cuda (cli/, bench/, the tests) get KEYBAKE_HAS_CUDA.
target_compile_definitions(keybake_cuda INTERFACE KEYBAKE_HAS_CUDA)
target_include_directories(keybake_cuda PUBLIC ${PROJECT_SOURCE_DIR})
set_target_properties(keybake_cuda PROPERTIES
  CUDA_ARCHITECTURES "${KEYBAKE_CUDA_ARCHITECTURES}"
  CUDA_STANDARD 17
  CUDA_STANDARD_REQUIRED ON
  POSITION_INDEPENDENT_CODE ON)
# --fmad=false: no fused multiply-add contraction, so the GPU rounds every product and sum
# exactly as the CPU build does (x86-64 without FMA) and frames agree bit for bit.
string(REPLACE ";" "," KB_CUDA_HOST_WARNINGS "${KB_WARNINGS}")
target_compile_options(keybake_cuda PRIVATE
  $<$<COMPILE_LANGUAGE:CXX>:${KB_WARNINGS}>
  $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false -Xcompiler=${KB_CUDA_HOST_WARNINGS}>)
if(KEYBAKE_WERROR)
  target_compile_options(keybake_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--Werror=all-warnings>)
endif()

# Times the blend kernel against a device-to-device copy, and counts the transfers.
add_executable(keybake-cuda-bench cuda_bench.cpp)
target_compile_options(keybake-cuda-bench PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake-cuda-bench PRIVATE keybake_cuda)
