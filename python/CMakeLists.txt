# python/: `import keybake` (docs/python.md), a pybind11 module over keybake_cli's engine.
# Built into build/python/keybake/ (PYTHONPATH=build/python), installed into the prefix's
# site-packages. KEYBAKE_PYTHON: AUTO builds it when pybind11 and Python's headers are found.
if(KEYBAKE_PYTHON STREQUAL "OFF")
  return()
endif()
# Debian's own Python (the one python3-numpy installs into and Blender 3.4 runs) rather than
# whatever python3 comes first on the PATH (pyenv, a venv); -DPython3_EXECUTABLE=... for another.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  if(KEYBAKE_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "KEYBAKE_PYTHON=ON: the Python module needs pybind11 and Python's "
                        "headers (Debian: pybind11-dev python3-dev)")
  endif()
  message(STATUS "keybake Python module: off (pybind11-dev or python3-dev not found)")
  return()
endif()
message(STATUS "keybake Python module: on (Python ${Python3_VERSION})")
# The interpreter the module is built for: tests/ runs pytest with it.
set(KEYBAKE_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")

set(KB_PY_DIR ${CMAKE_BINARY_DIR}/python/keybake)
pybind11_add_module(keybake_python MODULE NO_EXTRAS module.cpp)
target_compile_options(keybake_python PRIVATE ${KB_WARNINGS})
target_link_libraries(keybake_python PRIVATE keybake_cli)
set_target_properties(keybake_python PROPERTIES OUTPUT_NAME _keybake
                      LIBRARY_OUTPUT_DIRECTORY ${KB_PY_DIR})

# The pure-Python part beside the extension, copied at build time (edits need no reconfigure).
set(KB_PY_FILES __init__.py __init__.pyi py.typed)
set(KB_PY_COPIES)
foreach(f ${KB_PY_FILES})
  add_custom_command(OUTPUT ${KB_PY_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different
                             ${CMAKE_CURRENT_SOURCE_DIR}/keybake/${f} ${KB_PY_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/keybake/${f})
  list(APPEND KB_PY_COPIES ${KB_PY_DIR}/${f})
endforeach()
add_custom_target(keybake_python_files ALL DEPENDS ${KB_PY_COPIES})
add_dependencies(keybake_python keybake_python_files)

# cmake --install build --prefix P: P/lib/python3.X/site-packages/keybake/ (set
# KEYBAKE_PYTHON_INSTALL_DIR for another place, e.g. lib/python3.11/dist-packages with the prefix
# /usr/local, where Debian's Python and Blender 3.4 look).
set(KEYBAKE_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
    CACHE STRING "Where cmake --install puts the keybake Python package, relative to the prefix")
install(TARGETS keybake_python LIBRARY DESTINATION ${KEYBAKE_PYTHON_INSTALL_DIR}/keybake)
foreach(f ${KB_PY_FILES})
  install(FILES keybake/${f} DESTINATION ${KEYBAKE_PYTHON_INSTALL_DIR}/keybake)
endforeach()
