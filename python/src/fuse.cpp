// _imud.fuse: the tracker (the code imud and `imuctl fuse` run) over numpy arrays, one estimate per
// row; and _imud.tracker_loop_seconds, the same loop on samples prepared in C++, for the benchmark.
#include "arrays.hpp"
#include "bindings.hpp"
#include "filter_state_adapter.hpp"
#include "settings_adapter.hpp"

#include "imud/fusion/offline_smoother.hpp"
#include "imud/fusion/output_reference.hpp"
#include "imud/fusion/tracker.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <ctime>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

namespace py = pybind11;

namespace imud::python {

namespace {

/// The arrays of one fuse call, checked: gyr (N, 3); acc and mag (N, 3) or absent; a timestamp per
/// row, given or k·dt.
class Inputs {
 public:
  Inputs(py::handle gyr, py::handle acc, py::handle mag, py::handle timestamps_ns, py::handle dt_s)
      : gyr_(rows(gyr, 3, "gyr")), n_(gyr_.shape(0)) {
    if (!acc.is_none()) acc_ = same_length(rows(acc, 3, "acc"), "acc");
    if (!mag.is_none()) mag_ = same_length(rows(mag, 3, "mag"), "mag");
    const double* g = gyr_.data();
    for (ssize i = 0; i < 3 * n_; ++i)
      if (!std::isfinite(g[i]))
        throw py::value_error("gyr[" + std::to_string(i / 3) + "] is not finite: every row needs a rate " +
                              "(acc and mag rows may be nan: no reading)");
    if (timestamps_ns.is_none() == dt_s.is_none())
      throw py::value_error("give either dt (seconds between rows) or timestamps_ns (one per row)");
    if (!timestamps_ns.is_none()) {
      Int64Array t = Int64Array::ensure(timestamps_ns);
      if (!t || t.ndim() != 1 || t.shape(0) != n_)
        throw py::value_error("timestamps_ns must be integers of shape (" + std::to_string(n_) + ",)" +
                              (t ? ", not " + shape_text(t) : std::string()));
      t_ = t;
    } else {
      const double dt = py::cast<double>(dt_s);
      if (!(dt > 0.0 && dt <= 3600.0)) throw py::value_error("dt must be > 0 and <= 3600 s");
      dt_s_ = dt;
    }
  }

  ssize size() const { return n_; }

  void sample(ssize i, fusion::ImuSample& s) const {
    s.timestamp_ns = t_ ? t_->data()[i] : std::llround(static_cast<double>(i) * dt_s_ * 1e9);
    const double* g = gyr_.data() + 3 * i;
    s.gyro_rad_s = {g[0], g[1], g[2]};
    // nan readings go to the tracker as they are, as the CSV reader passes them: its input guard
    // counts them and treats them as absent.
    if (acc_) s.accel_m_s2 = Eigen::Vector3d(acc_->data() + 3 * i);
    if (mag_) s.mag_uT = Eigen::Vector3d(mag_->data() + 3 * i);
  }

 private:
  DoubleArray same_length(DoubleArray a, const char* name) const {
    if (a.shape(0) != n_)
      throw py::value_error(std::string(name) + " has " + std::to_string(a.shape(0)) + " rows, gyr " +
                            std::to_string(n_));
    return a;
  }

  DoubleArray gyr_;
  ssize n_;
  std::optional<DoubleArray> acc_;
  std::optional<DoubleArray> mag_;
  std::optional<Int64Array> t_;
  double dt_s_ = 0.0;
};

py::dict counters_dict(const fusion::TrackerCounters& c) {
  py::dict d;
  d["samples_in"] = c.samples_in;
  d["samples_accepted"] = c.samples_accepted;
  d["dropped_nonfinite_gyro"] = c.dropped_nonfinite_gyro;
  d["dropped_implausible_gyro"] = c.dropped_implausible_gyro;
  d["dropped_duplicate_time"] = c.dropped_duplicate_time;
  d["dropped_backward_time"] = c.dropped_backward_time;
  d["accel_nonfinite"] = c.accel_nonfinite;
  d["mag_nonfinite"] = c.mag_nonfinite;
  d["accel_implausible"] = c.accel_implausible;
  d["mag_implausible"] = c.mag_implausible;
  d["gaps"] = c.gaps;
  d["long_steps"] = c.long_steps;
  d["gyro_held"] = c.gyro_held;
  d["accel_held"] = c.accel_held;
  d["mag_held"] = c.mag_held;
  d["gyro_saturated"] = c.gyro_saturated;
  d["accel_saturated"] = c.accel_saturated;
  d["mag_saturated"] = c.mag_saturated;
  d["accel_rejected"] = c.accel_rejected;
  d["mag_disturbed"] = c.mag_disturbed;
  d["rest_samples"] = c.rest_samples;
  return d;
}

/// The output arrays of one fuse call, a row per input row; a row the tracker dropped is nan. The
/// pointers are taken while the GIL is held, so the loops can fill them without it.
class Outputs {
 public:
  explicit Outputs(ssize n)
      : quat_({n, ssize{4}}), bias_({n, ssize{3}}), status_(n), accepted_(n), q_(quat_.mutable_data()),
        b_(bias_.mutable_data()), s_(status_.mutable_data()), a_(accepted_.mutable_data()) {}

  void dropped(ssize i) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 4; ++k) q_[4 * i + k] = nan;
    for (int k = 0; k < 3; ++k) b_[3 * i + k] = nan;
    s_[i] = 0;
    a_[i] = false;
  }

  void set(ssize i, const fusion::Estimate& e) {
    const fusion::Quat& q = e.q_world_body;
    q_[4 * i] = q.w();
    q_[4 * i + 1] = q.x();
    q_[4 * i + 2] = q.y();
    q_[4 * i + 3] = q.z();
    for (int k = 0; k < 3; ++k) b_[3 * i + k] = e.gyro_bias_rad_s(k);
    s_[i] = e.status;
    a_[i] = true;
  }

  void into(py::dict& result) const {
    result["quat"] = quat_;
    result["bias"] = bias_;
    result["status"] = status_;
    result["accepted"] = accepted_;
  }

 private:
  DoubleArray quat_;
  DoubleArray bias_;
  py::array_t<std::uint32_t> status_;
  py::array_t<bool> accepted_;
  double* q_;
  double* b_;
  std::uint32_t* s_;
  bool* a_;
};

py::dict fuse(py::handle gyr, py::handle acc, py::handle mag, py::handle timestamps_ns, py::handle dt_s,
              const std::string& filter, const py::dict& settings, bool offline, py::handle online_mag_start) {
  const Inputs in(gyr, acc, mag, timestamps_ns, dt_s);
  DeviceSettings device = device_settings(filter, settings);
  fusion::TrackerConfig& config = device.tracker;
  if (config.online_mag.enabled && offline) throw py::value_error("online_mag does not apply to offline=True");
  if (!online_mag_start.is_none()) {
    if (!config.online_mag.enabled) throw py::value_error("online_mag_state: needs online_mag={\"enabled\": True}");
    if (!py::isinstance<py::dict>(online_mag_start)) throw py::value_error("online_mag_state: expected a dict");
    config.online_mag.initial_state = online_mag_state_from_dict(py::reinterpret_borrow<py::dict>(online_mag_start));
  }
  // The daemon's last stage: the declination turns the magnetic world into the true one.
  const fusion::OutputReference reference(device.declination_deg);
  const ssize n = in.size();
  Outputs out(n);
  py::dict result;
  result["online_mag"] = py::none();
  if (offline) {
    fusion::OfflineParams params;
    params.tracker = config;
    if (const auto error = fusion::offline_params_error(params)) throw py::value_error(*error);
    fusion::TrackerCounters counters;
    {
      py::gil_scoped_release unlocked;
      std::vector<fusion::ImuSample> samples(static_cast<std::size_t>(n));
      for (ssize i = 0; i < n; ++i) in.sample(i, samples[static_cast<std::size_t>(i)]);
      for (ssize i = 0; i < n; ++i) out.dropped(i);  // until the smoother says which rows it kept
      counters = fusion::smooth_offline(samples, params, [&out, &reference](std::size_t i, fusion::Estimate e) {
        reference.apply(e);
        out.set(static_cast<ssize>(i), e);
      });
    }
    result["counters"] = counters_dict(counters);
    result["state"] = py::none();  // two passes: no one filter state to return
    result["online_mag"] = py::none();
  } else {
    std::optional<fusion::Tracker> tracker;
    try {
      tracker.emplace(config);
    } catch (const std::invalid_argument& e) {  // an online_mag_state the estimator does not take
      throw py::value_error(e.what());
    }
    {
      py::gil_scoped_release unlocked;  // the arrays are held above; nothing here touches Python
      fusion::ImuSample sample;
      for (ssize i = 0; i < n; ++i) {
        in.sample(i, sample);
        if (auto e = tracker->update(sample)) {
          reference.apply(*e);
          out.set(i, *e);
        } else {
          out.dropped(i);
        }
      }
    }
    result["counters"] = counters_dict(tracker->counters());
    result["state"] = filter_state(tracker->filter());
    if (const auto* m = tracker->online_mag()) result["online_mag"] = online_mag_state(*m);
  }
  out.into(result);
  return result;
}

/// CPU seconds of this thread (not wall time: on a shared machine that counts the waits for a core).
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// CPU seconds the tracker takes over the rows, prepared as ImuSamples first (not timed), keeping
/// what imud.fuse returns per sample (orientation, bias, status) in memory allocated inside the
/// timed loop as fuse's output arrays are: the C++ loop that imud.fuse's cost is measured against.
double tracker_loop_seconds(py::handle gyr, py::handle acc, py::handle mag, py::handle timestamps_ns,
                            py::handle dt_s, const std::string& filter, const py::dict& settings) {
  const Inputs in(gyr, acc, mag, timestamps_ns, dt_s);
  fusion::Tracker tracker(device_settings(filter, settings).tracker);
  std::vector<fusion::ImuSample> samples(static_cast<std::size_t>(in.size()));
  for (ssize i = 0; i < in.size(); ++i) in.sample(i, samples[static_cast<std::size_t>(i)]);
  struct Row {
    fusion::Quat q_world_body;
    fusion::Vec3 gyro_bias_rad_s;
    std::uint32_t status;
  };
  py::gil_scoped_release unlocked;
  const double t0 = thread_cpu_s();
  std::vector<Row> out;
  out.reserve(samples.size());
  for (const auto& sample : samples)
    if (const auto e = tracker.update(sample)) out.push_back({e->q_world_body, e->gyro_bias_rad_s, e->status});
  return thread_cpu_s() - t0;
}

}  // namespace

void bind_fuse(py::module_& m) {
  // The status bits of every estimate (fusion/estimate.hpp), as the wire protocol publishes them.
  m.attr("STATUS_INITIALIZING") = static_cast<std::uint32_t>(fusion::kStatusInitializing);
  m.attr("STATUS_AT_REST") = static_cast<std::uint32_t>(fusion::kStatusAtRest);
  m.attr("STATUS_ACCEL_REJECTED") = static_cast<std::uint32_t>(fusion::kStatusAccelRejected);
  m.attr("STATUS_MAG_DISTURBED") = static_cast<std::uint32_t>(fusion::kStatusMagDisturbed);
  m.attr("STATUS_GAP") = static_cast<std::uint32_t>(fusion::kStatusGap);
  m.attr("STATUS_SATURATED") = static_cast<std::uint32_t>(fusion::kStatusSaturated);
  m.attr("STATUS_CLOCK_RESTART") = static_cast<std::uint32_t>(fusion::kStatusClockRestart);
  m.attr("STATUS_HELD") = static_cast<std::uint32_t>(fusion::kStatusHeld);
  m.def("filter_names", &fusion::known_filter_names);
  m.def("fuse", &fuse, py::arg("gyr"), py::arg("acc"), py::arg("mag"), py::arg("timestamps_ns"), py::arg("dt"),
        py::arg("filter"), py::arg("settings"), py::arg("offline"), py::arg("online_mag_state"));
  m.def("tracker_loop_seconds", &tracker_loop_seconds, py::arg("gyr"), py::arg("acc"), py::arg("mag"),
        py::arg("timestamps_ns"), py::arg("dt"), py::arg("filter"), py::arg("settings"));
}

}  // namespace imud::python
