// BROAD's error metrics (fusion/metrics.hpp) on numpy arrays: per-sample errors and the RMSEs of a
// trajectory against a reference, as `imuctl eval` computes them.
#include "arrays.hpp"
#include "bindings.hpp"

#include "imud/fusion/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace py = pybind11;

namespace imud::python {

namespace {

py::dict orientation_errors(py::handle q_est, py::handle q_truth) {
  const Items a = items(q_est, {4}, "q_est");
  const Items b = items(q_truth, {4}, "q_truth");
  bool single = false;
  const ssize n = broadcast_count({&a, &b}, single);
  DoubleArray total = new_items(n, single, {});
  DoubleArray heading = new_items(n, single, {});
  DoubleArray inclination = new_items(n, single, {});
  for (ssize i = 0; i < n; ++i) {
    const double* p = a.item(i);
    const double* r = b.item(i);
    const fusion::OrientationError e =
        fusion::orientation_error(fusion::Quat(p[0], p[1], p[2], p[3]), fusion::Quat(r[0], r[1], r[2], r[3]));
    total.mutable_data()[i] = e.total_rad;
    heading.mutable_data()[i] = e.heading_rad;
    inclination.mutable_data()[i] = e.inclination_rad;
  }
  py::dict d;
  d["total_rad"] = total;
  d["heading_rad"] = heading;
  d["inclination_rad"] = inclination;
  return d;
}

/// Rows sorted by time, stably (as imuctl eval sorts what it reads).
std::vector<fusion::StampedOrientation> stamped(py::handle t_obj, py::handle q_obj, const char* name) {
  const DoubleArray q = rows(q_obj, 4, name);
  const Int64Array t = Int64Array::ensure(t_obj);
  if (!t || t.ndim() != 1 || t.shape(0) != q.shape(0))
    throw py::value_error(std::string(name) + ": one timestamp per row needed (" + std::to_string(q.shape(0)) + ")");
  std::vector<fusion::StampedOrientation> out(static_cast<std::size_t>(q.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double* p = q.data() + 4 * i;
    out[i] = {t.data()[i], fusion::Quat(p[0], p[1], p[2], p[3])};
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& x, const auto& y) { return x.timestamp_ns < y.timestamp_ns; });
  return out;
}

py::dict compare(py::handle est_t, py::handle est_q, py::handle truth_t, py::handle truth_q, py::handle ranges_obj,
                 double tolerance_ms) {
  if (!(tolerance_ms >= 0.0 && tolerance_ms <= 1e6)) throw py::value_error("tolerance_ms must be in [0, 1e6]");
  const auto estimate = stamped(est_t, est_q, "estimate");
  const auto truth = stamped(truth_t, truth_q, "truth");
  std::vector<fusion::TimeRange> ranges;
  if (!ranges_obj.is_none()) {
    const Int64Array r = Int64Array::ensure(ranges_obj);
    if (!r || r.ndim() != 2 || r.shape(1) != 2) throw py::value_error("ranges must have shape (K, 2): start_ns, end_ns");
    for (ssize i = 0; i < r.shape(0); ++i) ranges.push_back({r.data()[2 * i], r.data()[2 * i + 1]});
  }
  const auto tolerance_ns = static_cast<std::int64_t>(std::llround(tolerance_ms * 1e6));
  const fusion::TrajectoryErrors e = fusion::compare_trajectories(estimate, truth, ranges, tolerance_ns);
  py::dict d;
  d["total_rmse_deg"] = e.total_rmse_deg;
  d["heading_rmse_deg"] = e.heading_rmse_deg;
  d["inclination_rmse_deg"] = e.inclination_rmse_deg;
  d["matched"] = e.matched;
  d["outside_ranges"] = e.outside_ranges;
  d["no_truth_row"] = e.no_truth_row;
  d["truth_missing"] = e.truth_missing;
  d["estimate_missing"] = e.estimate_missing;
  return d;
}

}  // namespace

void bind_eval(py::module_& m) {
  m.def("orientation_errors", &orientation_errors, py::arg("q_est"), py::arg("q_truth"));
  m.def("compare", &compare, py::arg("estimate_timestamps_ns"), py::arg("estimate_quat"),
        py::arg("truth_timestamps_ns"), py::arg("truth_quat"), py::arg("ranges"), py::arg("tolerance_ms"));
}

}  // namespace imud::python
