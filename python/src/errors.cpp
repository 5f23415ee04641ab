// C++ exceptions as Python exceptions, with the C++ message unchanged (file, line, key):
//   formats::FormatError  → imud.FormatError (a ValueError) with .path and .line
//   sim::ScenarioError    → imud.ScenarioError (a ValueError)
//   std::invalid_argument → ValueError (pybind11's own translation)
#include "bindings.hpp"

#include "imud/formats/format_error.hpp"
#include "imud/sim/scenario.hpp"

namespace py = pybind11;

namespace imud::python {

void bind_errors(py::module_& m) {
  static py::exception<formats::FormatError> format_error(m, "FormatError", PyExc_ValueError);
  static py::exception<sim::ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const formats::FormatError& e) {
      // py::exception::operator() raises; calling the type as an object makes the instance.
      py::object error = py::reinterpret_borrow<py::object>(format_error)(e.what());
      error.attr("path") = e.path();
      error.attr("line") = e.line();
      PyErr_SetObject(format_error.ptr(), error.ptr());
    } catch (const sim::ScenarioError& e) {
      PyErr_SetString(scenario_error.ptr(), e.what());
    }
  });
}

}  // namespace imud::python
