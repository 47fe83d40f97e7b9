# libFuzzer targets (configure with -DKEYBAKE_FUZZ=ON and clang; see docs/reliability.md):
#   ply_fuzz off_fuzz times_fuzz frames_fuzz names_fuzz lines_fuzz, and keybake-make-seeds.
# The code under test is compiled here a second time with coverage instrumentation and
# ASan + UBSan (every UB report aborts), whatever flags the rest of the build uses.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KEYBAKE_FUZZ needs clang (libFuzzer): "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

set(KB_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                       -fno-omit-frame-pointer)
set(KB_ROOT ${PROJECT_SOURCE_DIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})  # build-fuzz/tests/fuzz/
add_library(keybake_fuzz_lib STATIC
  ${KB_ROOT}/io/ply_reader.cpp ${KB_ROOT}/io/off_reader.cpp ${KB_ROOT}/io/mesh_reader.cpp
  ${KB_ROOT}/io/inputs.cpp ${KB_ROOT}/io/frame_pattern.cpp ${KB_ROOT}/io/paths.cpp
  ${KB_ROOT}/io/vertex_lines.cpp
  ${KB_ROOT}/core/timeline.cpp ${KB_ROOT}/core/mesh.cpp ${KB_ROOT}/core/pose_set.cpp
  ${KB_ROOT}/core/thread_pool.cpp)
target_include_directories(keybake_fuzz_lib PUBLIC ${KB_ROOT})
target_compile_options(keybake_fuzz_lib PUBLIC ${KB_FUZZ_SANITIZERS} -g
                       PRIVATE -fsanitize=fuzzer-no-link ${KB_WARNINGS})
target_link_options(keybake_fuzz_lib PUBLIC ${KB_FUZZ_SANITIZERS})
target_link_libraries(keybake_fuzz_lib PUBLIC Threads::Threads OpenMeshCore)

set(KB_FUZZERS ply off times frames names lines)
foreach(name ${KB_FUZZERS})
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${KB_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE keybake_fuzz_lib)
endforeach()

add_executable(keybake-make-seeds make_seeds.cpp)
target_include_directories(keybake-make-seeds PRIVATE ${KB_ROOT})

add_custom_target(keybake_fuzzers DEPENDS ply_fuzz off_fuzz times_fuzz frames_fuzz names_fuzz
                                          lines_fuzz keybake-make-seeds)
