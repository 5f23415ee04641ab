# The Python package `imud`: the extension module _imud (pybind11) and the pure-Python layer in
# imud/, assembled in <build>/python/imud so that PYTHONPATH=<build>/python imports it from the build
# tree, and installed to <prefix>/${IMUD_PYTHON_INSTALL_DIR}/imud by `cmake --install`.
if(IMUD_SANITIZE)
  # An ASan-instrumented extension module only loads into an interpreter started with the ASan
  # runtime preloaded, and CPython's own allocations then flood the leak report: the module and its
  # tests are built in the plain pass (scripts/test), not in the sanitizer pass.
  message(FATAL_ERROR "IMUD_PYTHON and IMUD_SANITIZE exclude each other: configure with -DIMUD_PYTHON=OFF")
endif()

# A shared module links the static libraries: they need position-independent code.
set_target_properties(imud_fusion imud_formats imud_sim imud_filter_settings PROPERTIES
  POSITION_INDEPENDENT_CODE ON)

set(IMUD_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/imud)
pybind11_add_module(imud_python MODULE
  src/module.cpp
  src/errors.cpp
  src/arrays.cpp
  src/settings_adapter.cpp
  src/filter_state_adapter.cpp
  src/fuse.cpp
  src/step_filter.cpp
  src/rotation.cpp
  src/formats.cpp
  src/eval.cpp
  src/simulate.cpp
)
set_target_properties(imud_python PROPERTIES OUTPUT_NAME _imud
  LIBRARY_OUTPUT_DIRECTORY ${IMUD_PYTHON_PACKAGE_DIR})
target_link_libraries(imud_python PRIVATE imud_filter_settings imud::sim imud::formats imud::fusion)
imud_target_defaults(imud_python)
imud_unity_build(imud_python 6)
# Every file of the module includes pybind11 and Eigen: parse them once (measured on fuse.cpp: 9.1 s
# of CPU alone, 7.3 s with the header precompiled, which costs 9.2 s once for the eleven files).
target_precompile_headers(imud_python PRIVATE <pybind11/pybind11.h> <pybind11/numpy.h> <pybind11/stl.h>
  <Eigen/Core> <Eigen/Geometry>)

# The pure-Python files beside the module (configure_file: an edit is copied on the next build).
set(imud_python_sources __init__.py _filters.py _settings.py eval.py)
foreach(f ${imud_python_sources})
  configure_file(imud/${f} ${IMUD_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# Debian's python3 reads /usr/local/lib/python3.X/dist-packages: with the default prefix the
# package imports without PYTHONPATH; with another prefix, PYTHONPATH=<prefix>/<this>.
set(IMUD_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the Python package imud, relative to the prefix")
install(TARGETS imud_python LIBRARY DESTINATION ${IMUD_PYTHON_INSTALL_DIR}/imud)
foreach(f ${imud_python_sources})
  install(FILES ${IMUD_PYTHON_PACKAGE_DIR}/${f} DESTINATION ${IMUD_PYTHON_INSTALL_DIR}/imud)
endforeach()

if(IMUD_BUILD_TESTS)
  # pytest (Debian python3-pytest) on python/tests, with the interpreter the module was built for;
  # the results are compared with the imuctl binary of this build.
  add_test(NAME python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES
    # No __pycache__ in the source tree (the tests are read from there).
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;IMUD_IMUCTL=$<TARGET_FILE:imuctl>;IMUD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    LABELS python)
endif()
