// The extension module imud._imud. Its functions take and return numpy arrays; the documented
// Python API (argument handling, docstrings, result objects) is the package imud around it.
#include "bindings.hpp"

PYBIND11_MODULE(_imud, m) {
  m.doc() = "imud's fusion, formats and simulator (C++); use the package imud, not this module.";
  imud::python::bind_errors(m);
  imud::python::bind_settings(m);
  imud::python::bind_fuse(m);
  imud::python::bind_step_filter(m);
  imud::python::bind_rotation(m);
  imud::python::bind_formats(m);
  imud::python::bind_eval(m);
  imud::python::bind_simulate(m);
}
