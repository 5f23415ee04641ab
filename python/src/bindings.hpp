#pragma once
// One bind_* function per part of the package; module.cpp calls them in order.

#include <pybind11/pybind11.h>

namespace imud::python {

void bind_errors(pybind11::module_& m);
void bind_fuse(pybind11::module_& m);
void bind_step_filter(pybind11::module_& m);
void bind_settings(pybind11::module_& m);
void bind_rotation(pybind11::module_& m);
void bind_formats(pybind11::module_& m);
void bind_eval(pybind11::module_& m);
void bind_simulate(pybind11::module_& m);

}  // namespace imud::python
