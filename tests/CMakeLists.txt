# keybake_tests: every tests/**/*_test.cpp (the tree mirrors the sources), the renderer's
# and the GPU's when those are built. Linked against the libraries, not the binary's objects;
# the binary tests run build/keybake (KEYBAKE_EXE).
find_package(GTest REQUIRED)
find_package(TinyGLTF REQUIRED)  # reads back what the glTF writer wrote

file(GLOB_RECURSE KB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER KB_TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")
# The tests that use the GPU go to keybake_gpu_tests (below), run one at a time.
set(KB_GPU_TEST_SOURCES ${KB_TEST_SOURCES})
list(FILTER KB_GPU_TEST_SOURCES INCLUDE REGEX "/tests/cuda/(cuda_[a-z_]+|device_cli)_test\\.cpp$")
list(FILTER KB_TEST_SOURCES EXCLUDE REGEX "/tests/cuda/(cuda_[a-z_]+|device_cli)_test\\.cpp$")
if(NOT TARGET keybake_render)
  list(FILTER KB_TEST_SOURCES EXCLUDE REGEX "/tests/render/")
endif()
if(NOT TARGET keybake_cuda)
  # blend_body_test (the shared kernel body on the CPU) and device_cli_test (--device with and
  # without CUDA) need no CUDA build.
  list(FILTER KB_GPU_TEST_SOURCES EXCLUDE REGEX "/tests/cuda/cuda_[a-z_]+_test\\.cpp$")
endif()

# With keybake's own operator new (cli/huge_pages.cpp), as the binary has it.
add_executable(keybake_tests ${KB_TEST_SOURCES} support/fixtures.cpp
                             ${PROJECT_SOURCE_DIR}/cli/huge_pages.cpp)
target_compile_options(keybake_tests PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake_tests PRIVATE keybake_cli keybake_figure OpenMeshCore
                                            TinyGLTF::TinyGLTF GTest::gtest_main)
target_compile_definitions(keybake_tests PRIVATE
  KEYBAKE_EXE="$<TARGET_FILE:keybake>"
  KEYBAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  KEYBAKE_BINARY_DIR="${CMAKE_BINARY_DIR}")  # cli/install_test.cpp: cmake --install of it
add_dependencies(keybake_tests keybake)
if(TARGET keybake_render)
  target_link_libraries(keybake_tests PRIVATE keybake_render)
  # Rendering tests write their failed images (actual + difference) here for a person.
  file(GLOB KB_RENDER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp)
  set_source_files_properties(${KB_RENDER_TESTS} PROPERTIES COMPILE_DEFINITIONS
    "KEYBAKE_RENDER_ARTIFACTS=\"${CMAKE_BINARY_DIR}/render-test-artifacts\"")
endif()
include(GoogleTest)
gtest_discover_tests(keybake_tests DISCOVERY_TIMEOUT 60)

# GPU tests (they skip without a usable device): one at a time under ctest -j, so a card in
# exclusive-process mode, or one that a benchmark is timing, is never shared between them.
add_executable(keybake_gpu_tests ${KB_GPU_TEST_SOURCES} support/fixtures.cpp)
target_compile_options(keybake_gpu_tests PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake_gpu_tests PRIVATE keybake_cli keybake_figure OpenMeshCore
                                                TinyGLTF::TinyGLTF GTest::gtest_main)
target_compile_definitions(keybake_gpu_tests PRIVATE
  KEYBAKE_EXE="$<TARGET_FILE:keybake>" KEYBAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(keybake_gpu_tests keybake)
gtest_discover_tests(keybake_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES RESOURCE_LOCK gpu)

# docs/farm.md's Slurm job array (scripts/farm-array.sbatch) on a real single-node Slurm
# (scripts/slurm-local.sh): the array, one element cancelled while it runs, then resumed with
# --skip-existing, each time compared byte for byte with one whole bake. Skips (77) where
# Slurm cannot run: not root, slurm-wlm/munge missing, the daemons not starting; and under a
# sanitizer build (scripts/ci-hardening.sh), where it would repeat the release build's run.
add_test(NAME SlurmFarm.ArrayCancelResume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_farm_test.sh
                 $<TARGET_FILE:keybake> $<TARGET_FILE:keybake-make-sample>)
set_tests_properties(SlurmFarm.ArrayCancelResume PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 240 RESOURCE_LOCK slurm)

# The Python module (python/, docs/python.md) with pytest: arrays in and out against the CLI's
# files, the same bytes from keybake.write as from keybake bake, errors, Ctrl-C, flat memory.
# Each run has its own --basetemp: pytest's default one is shared, and a session removes the
# older sessions' folders, which would pull files from under a test running beside it.
if(TARGET keybake_python)
  add_test(NAME Python.Module
           COMMAND ${KEYBAKE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-module
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
  set_tests_properties(Python.Module PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;KEYBAKE_BIN=$<TARGET_FILE:keybake>")
  # keybake.render: the renderer plugin from Python, the CLI's bytes (skips without it).
  add_test(NAME Python.Render
           COMMAND ${KEYBAKE_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest-render
                   ${CMAKE_CURRENT_SOURCE_DIR}/python/test_render.py)
  set_tests_properties(Python.Render PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;KEYBAKE_BIN=$<TARGET_FILE:keybake>")
  # The Blender add-on (blender/keybake_blender.py) in Blender 3.4, headless: installed from
  # its file, the operator run on a pose set built in code, the evaluated mesh against
  # keybake.bake. Skips (77) where Blender is not installed.
  add_test(NAME Python.BlenderAddOn
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/blender_addon_test.sh
                   ${CMAKE_BINARY_DIR}/python ${PROJECT_SOURCE_DIR}/blender/keybake_blender.py)
  set_tests_properties(Python.BlenderAddOn PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
