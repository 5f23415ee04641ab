# The Python package `imud` (python/): pybind11 and numpy from Debian (pybind11-dev, python3-dev,
# python3-numpy); nothing is downloaded. On by default when pybind11 and the interpreter's headers
# are found (outside a sanitizer build); -DIMUD_PYTHON=ON makes a missing one an error instead of
# a silent omission.
# The Debian interpreter first: numpy and pytest come from Debian's packages, which a python3 from
# pyenv or a virtualenv earlier on PATH does not see.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 2.6 CONFIG QUIET)
set(imud_python_default OFF)
# Not in a sanitizer build (python/CMakeLists.txt says why).
if(Python3_FOUND AND pybind11_FOUND AND NOT IMUD_SANITIZE)
  set(imud_python_default ON)
endif()
option(IMUD_PYTHON "Build the Python package imud (python/; needs pybind11-dev, python3-dev, python3-numpy)"
       ${imud_python_default})
if(IMUD_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "IMUD_PYTHON is on but pybind11 (pybind11-dev) or the Python headers (python3-dev) "
                        "were not found")
  endif()
  add_subdirectory(python)
else()
  message(STATUS "imud: the Python package is not built (IMUD_PYTHON=OFF)")
endif()
