# Python bindings: the compiled module _kosmodyn (pybind11) plus the pure-Python package
# python/kosmodyn/, laid out in the build tree as build/python/kosmodyn/ so that
# `PYTHONPATH=build/python python3 -c "import kosmodyn"` works without installing.
#
# Debian's own interpreter, never one found first on PATH (pyenv and the like): the
# extension must match the python3-dev headers and the python3-numpy/matplotlib packages.
if(NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the kosmodyn bindings")
endif()
find_package(Python3 COMPONENTS Interpreter Development QUIET)
# With Python3 found first, pybind11 uses CMake's FindPython mode with that interpreter.
find_package(pybind11 CONFIG QUIET)

set(KOSMODYN_PYTHON_DEFAULT OFF)
if(pybind11_FOUND AND Python3_FOUND)
  set(KOSMODYN_PYTHON_DEFAULT ON)
endif()
option(KOSMODYN_BUILD_PYTHON "Build the Python bindings (needs pybind11-dev and python3-dev)" ${KOSMODYN_PYTHON_DEFAULT})
if(NOT KOSMODYN_BUILD_PYTHON)
  message(STATUS "kosmodyn: Python bindings off (pybind11 found: ${pybind11_FOUND}, Python3 found: ${Python3_FOUND})")
  return()
endif()
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(FATAL_ERROR "KOSMODYN_BUILD_PYTHON=ON needs pybind11-dev and python3-dev (scripts/install-deps.sh)")
endif()
message(STATUS "kosmodyn: Python bindings for ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(KOSMODYN_PY_DIR ${CMAKE_CURRENT_BINARY_DIR})
set(KOSMODYN_PY_GLUE ${CMAKE_CURRENT_SOURCE_DIR}/src/yaml_edit.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/memory_run.cpp)

# NO_EXTRAS: no LTO (a link of minutes on 2 cores for no measurable gain in glue code).
pybind11_add_module(_kosmodyn NO_EXTRAS src/bindings.cpp src/montecarlo_bindings.cpp ${KOSMODYN_PY_GLUE})
target_link_libraries(_kosmodyn PRIVATE kosmodyn_core)
target_include_directories(_kosmodyn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(_kosmodyn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${KOSMODYN_PY_DIR}/kosmodyn)

# The pure-Python files, copied at build time (edits show up after the next build).
file(GLOB KOSMODYN_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kosmodyn/*.py)
set(KOSMODYN_PY_COPIES)
foreach(f ${KOSMODYN_PY_FILES})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${KOSMODYN_PY_DIR}/kosmodyn/${n}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${KOSMODYN_PY_DIR}/kosmodyn/${n}
    DEPENDS ${f} VERBATIM)
  list(APPEND KOSMODYN_PY_COPIES ${KOSMODYN_PY_DIR}/kosmodyn/${n})
endforeach()
add_custom_target(kosmodyn_python_files ALL DEPENDS ${KOSMODYN_PY_COPIES})
add_dependencies(_kosmodyn kosmodyn_python_files)
# `cmake --build build --target kosmodyn_python` builds everything Python needs.
add_custom_target(kosmodyn_python ALL DEPENDS _kosmodyn kosmodyn_python_files)

if(KOSMODYN_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${KOSMODYN_PY_DIR};MPLBACKEND=Agg;KOSMODYN_SOURCE_DIR=${PROJECT_SOURCE_DIR};KOSMODYN_BINARY=$<TARGET_FILE:kosmodyn>"
    LABELS python TIMEOUT 600)
endif()
