#include "settings_adapter.hpp"

#include "bindings.hpp"
#include "layered_settings.hpp"

#include <algorithm>
#include <cmath>

namespace py = pybind11;

namespace imud::python {

namespace {

// The device-level settings of the configuration file that the package also takes.
constexpr std::string_view kLatency = "latency_s";
constexpr std::string_view kGapThreshold = "gap_threshold_s";

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw py::value_error(name + ": " + what);
}

double number(py::handle value, const std::string& name) {
  // bool is an int in Python; a flag given to a number setting is a mistake, not 0 or 1.
  if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)))
    fail(name, "expected a number");
  const double v = value.cast<double>();
  if (std::isnan(v)) fail(name, "expected a number");
  return v;
}

std::string known_names() {
  std::string list = std::string(kLatency) + ", " + std::string(kGapThreshold);
  for (const auto& s : daemon::layered_settings()) list += ", " + std::string(s.name);
  return list;
}

void set_layered(fusion::LayeredParams& params, const daemon::LayeredSetting& s, py::handle value,
                 const std::string& name) {
  if (s.flag) {
    if (!py::isinstance<py::bool_>(value)) fail(name, "expected true or false");
    s.flag(params) = value.cast<bool>();
    return;
  }
  const double v = number(value, name);
  if (const auto error = daemon::range_error(s, v)) fail(name, *error);
  s.number(params) = v;
}

py::list layered_settings_table() {
  py::list table;
  for (const auto& s : daemon::layered_settings()) {
    py::dict row;
    row["name"] = std::string(s.name);
    row["unit"] = std::string(s.unit);
    row["doc"] = std::string(s.doc);
    row["default"] = daemon::default_text(s);
    row["range"] = daemon::range_text(s);
    table.append(row);
  }
  return table;
}

}  // namespace

fusion::TrackerConfig tracker_config(const std::string& filter, const py::dict& settings) {
  const auto names = fusion::known_filter_names();
  if (std::find(names.begin(), names.end(), filter) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw py::value_error("unknown filter '" + filter + "' (known: " + list + ")");
  }
  fusion::TrackerConfig config;
  config.filter = filter;
  for (const auto& [key, value] : settings) {
    const auto name = py::cast<std::string>(key);
    if (name == kLatency) {
      if (const auto error = fusion::set_latency(config, number(value, name))) fail(name, *error);
    } else if (name == kGapThreshold) {
      if (!value.is_none())
        if (const auto error = fusion::set_gap_threshold(config, number(value, name))) fail(name, *error);
    } else if (const auto* s = daemon::find_layered_setting(name)) {
      if (filter != "layered") fail(name, "is a setting of the layered filter, not of '" + filter + "'");
      set_layered(config.layered, *s, value, name);
    } else {
      fail(name, "unknown key (known here: " + known_names() + ")");
    }
  }
  return config;
}

void bind_settings(py::module_& m) {
  m.def("layered_settings", &layered_settings_table,
        "The layered filter's settings: name, unit, doc, default and range of each.");
  m.def(
      "check_settings",
      [](const std::string& filter, const py::dict& settings) { (void)tracker_config(filter, settings); },
      py::arg("filter"), py::arg("settings"));
}

}  // namespace imud::python
