#include "filter_state_adapter.hpp"

#include "imud/fusion/complementary_filter.hpp"
#include "imud/fusion/layered_filter.hpp"
#include "imud/fusion/online_mag_calibration.hpp"

#include <pybind11/numpy.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace imud::python {

namespace {

// Each state struct's fields listed once, for both directions: `fields(v, s)` calls v(name, field)
// for every field, and the visitor either writes the field into a dict (ToDict) or reads it back
// from one (FromDict). A struct within a struct is a dict within the dict.

template <class V>
void fields(V& v, fusion::ClipAxisState& s) {
  v("phase", s.phase);
  v("history", s.history);
  v("v1", s.v1);
  v("t1", s.t1);
  v("v2", s.v2);
  v("t2", s.t2);
  v("rail", s.rail);
  v("entry_slope", s.entry_slope);
  v("t_enter", s.t_enter);
  v("t_last_clipped", s.t_last_clipped);
  v("peak_curvature", s.peak_curvature);
  v("peak_curvature2", s.peak_curvature2);
  v("peak_area_rad", s.peak_area_rad);
  v("peaks", s.peaks);
  v("guessed_rad", s.guessed_rad);
}

template <class V>
void fields(V& v, fusion::ClipStep& s) {
  v("t_s", s.t_s);
  v("q_inertial_body", s.q_inertial_body);
  v("guess_rad", s.guess_rad);
}

template <class V>
void fields(V& v, fusion::ClipBridgeState& s) {
  v("x", s.axes[0]);
  v("y", s.axes[1]);
  v("z", s.axes[2]);
  v("t_s", s.t_s);
  v("path", s.path);
  v("path_overflowed", s.path_overflowed);
}

template <class V, int N>
void fields(V& v, fusion::ButterworthState<N>& s) {
  v("output", s.output);
  v("s1", s.s1);
  v("s2", s.s2);
  v("samples", s.samples);
  v("elapsed_s", s.elapsed_s);
  v("steady_s1", s.steady_s1);
  v("steady_s2", s.steady_s2);
}

template <class V>
void fields(V& v, fusion::MagDisturbanceState& s) {
  v("norm_lp_uT", s.norm_lp_uT);
  v("sin_dip_lp", s.sin_dip_lp);
  v("has_lp", s.has_lp);
  v("reference_norm_uT", s.reference_norm_uT);
  v("reference_sin_dip", s.reference_sin_dip);
  v("candidate_norm_uT", s.candidate_norm_uT);
  v("candidate_sin_dip", s.candidate_sin_dip);
  v("candidate_s", s.candidate_s);
  v("undisturbed_s", s.undisturbed_s);
  v("rejected_s", s.rejected_s);
  v("disturbed", s.disturbed);
}

template <class V>
void fields(V& v, fusion::OrientationUncertaintyState& s) {
  v("sigma_bias_horizontal_rad_s", s.sigma_bias_horizontal_rad_s);
  v("sigma_bias_vertical_rad_s", s.sigma_bias_vertical_rad_s);
  v("tilt_drift_rad", s.tilt_drift_rad);
  v("tilt_noise_var_rad2", s.tilt_noise_var_rad2);
  v("tilt_residual_rad2", s.tilt_residual_rad2);
  v("has_tilt_residual", s.has_tilt_residual);
  v("heading_drift_rad", s.heading_drift_rad);
  v("heading_noise_var_rad2", s.heading_noise_var_rad2);
  v("heading_residual_rad2", s.heading_residual_rad2);
  v("has_heading_residual", s.has_heading_residual);
  v("tan_dip", s.tan_dip);
}

template <class V>
void fields(V& v, fusion::HeldRateLine& s) {
  v("slope_rad_s2", s.slope_rad_s2);
  v("last_reading_dt_s", s.last_reading_dt_s);
  v("has_slope", s.has_slope);
}

template <class V>
void fields(V& v, fusion::LostRowsBridge& s) {
  v("open", s.open);
  v("omega_before_rad_s", s.omega_before_rad_s);
  v("slope_before_rad_s2", s.slope_before_rad_s2);
  v("omega_after_rad_s", s.omega_after_rad_s);
  v("laid_rad", s.laid_rad);
  v("start_s", s.start_s);
  v("dt_s", s.dt_s);
  v("end_s", s.end_s);
  v("after_dt_s", s.after_dt_s);
}

template <class V>
void fields(V& v, fusion::TiltStartUp& s) {
  v("elapsed_s", s.elapsed_s);
  v("angle_sum_rad2", s.angle_sum_rad2);
  v("readings", s.readings);
}

template <class V>
void fields(V& v, fusion::LayeredBiasWindow& s) {
  v("duration_s", s.duration_s);
  v("tilt_rad", s.tilt_rad);
  v("heading_rad", s.heading_rad);
  v("motion", s.motion);
  v("heading", s.heading);
  v("rest", s.rest);
  v("heading_corrections", s.heading_corrections);
}

template <class V>
void fields(V& v, fusion::LayeredState& s) {
  v("q_world_body", s.q_world_body);
  v("q_inertial_body", s.q_inertial_body);
  v("q_tilt", s.q_tilt);
  v("q_heading", s.q_heading);
  v("bias_rad_s", s.bias.bias_rad_s);
  v("bias_covariance", s.bias.covariance);
  v("status", s.status);
  v("q_inertial_at_gyro", s.q_inertial_at_gyro);
  v("gyro_elapsed_s", s.gyro_elapsed_s);
  v("previous_omega_rad_s", s.previous_omega_rad_s);
  v("has_previous_omega", s.has_previous_omega);
  v("held_rate", s.held_rate);
  v("lost_rows", s.lost_rows);
  v("integrator_previous_rate_rad_s", s.integrator_previous_rate_rad_s);
  v("clip", s.clip);
  v("clipped", s.clipped);
  v("catching_up", s.catching_up);
  v("catch_up_left_s", s.catch_up_left_s);
  v("accel_lp", s.accel_lp);
  v("inv_accel_lp_norm", s.inv_accel_lp_norm);
  v("tilt_start_up", s.tilt_start_up);
  v("accel_elapsed_s", s.accel_elapsed_s);
  v("mag_elapsed_s", s.mag_elapsed_s);
  v("heading_elapsed_s", s.heading_elapsed_s);
  v("field6_sum_uT", s.field6_sum_uT);
  v("field6_readings", s.field6_readings);
  v("heading_started", s.heading_started);
  v("last_heading_steady", s.last_heading_steady);
  v("mag_init_gain", s.mag_init_gain);
  v("mag", s.mag);
  v("gyro_lp_rad_s", s.gyro_lp_rad_s);
  v("has_gyro_lp", s.has_gyro_lp);
  v("rotation_lp", s.rotation_lp);
  v("bias_world_lp", s.bias_world_lp);
  v("vertical_row_lp", s.vertical_row_lp);
  v("vertical_bias_lp_rad_s", s.vertical_bias_lp_rad_s);
  v("has_vertical_lp", s.has_vertical_lp);
  v("window", s.window);
  v("uncertainty", s.uncertainty);
}

template <class V>
void fields(V& v, fusion::ComplementaryState& s) {
  v("q_world_body", s.q_world_body);
  v("q_at_gyro", s.q_at_gyro);
  v("gyro_elapsed_s", s.gyro_elapsed_s);
  v("last_gyro_rad_s", s.last_gyro_rad_s);
  v("has_last_gyro", s.has_last_gyro);
  v("held_rate", s.held_rate);
  v("lost_rows", s.lost_rows);
  v("clip", s.clip);
  v("integral_rad_s", s.integral_rad_s);
  v("accel_world_lp_m_s2", s.accel_world_lp_m_s2);
  v("has_accel_lp", s.has_accel_lp);
  v("time_since_start_s", s.time_since_start_s);
  v("has_mag_reference", s.has_mag_reference);
  v("mag_reference_norm_uT", s.mag_reference_norm_uT);
  v("mag_reference_dip_rad", s.mag_reference_dip_rad);
  v("mag_norm_lp_uT", s.mag_norm_lp_uT);
  v("mag_sin_dip_lp", s.mag_sin_dip_lp);
  v("has_mag_lp", s.has_mag_lp);
  v("mag_startup_weight", s.mag_startup_weight);
  v("mag_rejected_s", s.mag_rejected_s);
  v("since_mag_s", s.since_mag_s);
  v("since_accel_s", s.since_accel_s);
}

template <class V>
void fields(V& v, fusion::OnlineMagState& s) {
  v("hard_iron_uT", s.hard_iron_uT);
  v("soft_iron", s.soft_iron);
  v("covariance", s.covariance);
  v("ready", s.ready);
  v("updates", s.updates);
}

template <class S, class V>
concept HasFields = requires(V& v, S& s) { fields(v, s); };

/// Writes each field into a dict: quaternions [w, x, y, z], vectors and matrices as arrays.
struct ToDict {
  py::dict d;

  template <class T>
  void operator()(const char* name, T& x) {
    d[name] = value(x);
  }

  template <class T>
  static py::object value(T& x) {
    if constexpr (std::is_same_v<T, fusion::Quat>) {
      return quat_array(x);
    } else if constexpr (std::is_same_v<T, fusion::ClipAxisState::Phase>) {
      return py::int_(static_cast<int>(x));
    } else if constexpr (requires { T::RowsAtCompileTime; T::ColsAtCompileTime; }) {
      if constexpr (T::ColsAtCompileTime == 1) {
        py::array_t<double> a(T::RowsAtCompileTime);
        for (py::ssize_t k = 0; k < T::RowsAtCompileTime; ++k) a.mutable_at(k) = x(k);
        return a;
      } else {
        py::array_t<double> a({py::ssize_t{T::RowsAtCompileTime}, py::ssize_t{T::ColsAtCompileTime}});
        for (py::ssize_t r = 0; r < T::RowsAtCompileTime; ++r)
          for (py::ssize_t c = 0; c < T::ColsAtCompileTime; ++c) a.mutable_at(r, c) = x(r, c);
        return a;
      }
    } else if constexpr (requires(T& t) { t.has_value(); }) {
      return x ? value(*x) : py::none();
    } else if constexpr (requires(T& t) { t.push_back(t.front()); }) {  // a list of its items
      py::list items;
      for (auto& item : x) items.append(value(item));
      return items;
    } else if constexpr (HasFields<T, ToDict>) {
      ToDict inner;
      fields(inner, x);
      return inner.d;
    } else {
      return py::cast(x);
    }
  }
};

/// Reads each field back from a dict; every key must be there (a state is restored whole, or not
/// at all: a partial one would mix two filters' histories). Errors name the key's path.
struct FromDict {
  py::dict d;
  std::string path;

  py::handle need(const char* name) const {
    if (!d.contains(name)) throw py::key_error("state: missing key '" + path + name + "'");
    return d[name];
  }

  template <class T>
  void operator()(const char* name, T& x) {
    read(need(name), path + name, x);
  }

  template <class T>
  static void read(py::handle obj, const std::string& key, T& x) {
    try {
      if constexpr (std::is_same_v<T, fusion::Quat>) {
        const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
        if (!a || a.ndim() != 1 || a.shape(0) != 4) throw py::value_error("state: " + key + " must have shape (4,)");
        x = fusion::Quat(a.at(0), a.at(1), a.at(2), a.at(3));
      } else if constexpr (std::is_same_v<T, fusion::ClipAxisState::Phase>) {
        const int p = obj.cast<int>();
        if (p < 0 || p > 2) throw py::value_error("state: " + key + " must be 0, 1 or 2");
        x = static_cast<fusion::ClipAxisState::Phase>(p);
      } else if constexpr (requires { T::RowsAtCompileTime; T::ColsAtCompileTime; }) {
        const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
        constexpr py::ssize_t rows = T::RowsAtCompileTime, cols = T::ColsAtCompileTime;
        const bool ok = a && (cols == 1 ? (a.ndim() == 1 && a.shape(0) == rows)
                                        : (a.ndim() == 2 && a.shape(0) == rows && a.shape(1) == cols));
        if (!ok) {
          throw py::value_error("state: " + key + " must have shape (" + std::to_string(rows) +
                                (cols == 1 ? ",)" : ", " + std::to_string(cols) + ")"));
        }
        for (py::ssize_t r = 0; r < rows; ++r)
          for (py::ssize_t c = 0; c < cols; ++c) x(r, c) = a.data()[r * cols + c];
      } else if constexpr (requires(T& t) { t.has_value(); }) {
        if (obj.is_none()) {
          x.reset();
        } else {
          typename T::value_type v;
          read(obj, key, v);
          x = v;
        }
      } else if constexpr (requires(T& t) { t.push_back(t.front()); }) {
        if (!py::isinstance<py::list>(obj)) throw py::value_error("state: " + key + " must be a list");
        x.clear();
        const auto items = py::reinterpret_borrow<py::list>(obj);
        for (std::size_t k = 0; k < items.size(); ++k) {
          typename T::value_type item{};
          read(items[k], key + "[" + std::to_string(k) + "]", item);
          x.push_back(item);
        }
      } else if constexpr (HasFields<T, FromDict>) {
        if (!py::isinstance<py::dict>(obj)) throw py::value_error("state: " + key + " must be a dict");
        FromDict inner{py::reinterpret_borrow<py::dict>(obj), key + "."};
        fields(inner, x);
      } else if constexpr (std::is_same_v<T, bool>) {
        if (!py::isinstance<py::bool_>(obj)) throw py::value_error("state: " + key + " must be True or False");
        x = obj.cast<bool>();
      } else {
        x = obj.cast<T>();
      }
    } catch (const py::cast_error&) {
      throw py::value_error("state: " + key + " has the wrong type");
    }
  }
};

template <class State>
py::dict to_dict(State s) {
  ToDict v;
  fields(v, s);
  return v.d;
}

/// From a default state, not the filter's current one: a field the lists above missed would then
/// show as a filter that does not continue (python/tests), rather than pass unseen.
template <class State>
State from_dict(const py::dict& d) {
  State s{};
  FromDict v{d, ""};
  fields(v, s);
  return s;
}

}  // namespace

py::object quat_array(const fusion::Quat& q) {
  py::array_t<double> a(4);
  auto r = a.mutable_unchecked<1>();
  r(0) = q.w();
  r(1) = q.x();
  r(2) = q.y();
  r(3) = q.z();
  return a;
}

py::object vec_array(const fusion::Vec3& v) {
  py::array_t<double> a(3);
  auto r = a.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < 3; ++k) r(k) = v(k);
  return a;
}

py::dict filter_state(const fusion::OrientationFilter& filter) {
  if (const auto* layered = dynamic_cast<const fusion::LayeredFilter*>(&filter)) return to_dict(layered->state());
  if (const auto* comp = dynamic_cast<const fusion::ComplementaryFilter*>(&filter)) return to_dict(comp->state());
  py::dict d;
  d["q_world_body"] = quat_array(filter.q_world_body());
  return d;
}

void set_filter_state(fusion::OrientationFilter& filter, const py::dict& state) {
  if (auto* layered = dynamic_cast<fusion::LayeredFilter*>(&filter)) {
    layered->set_state(from_dict<fusion::LayeredState>(state));
  } else if (auto* comp = dynamic_cast<fusion::ComplementaryFilter*>(&filter)) {
    comp->set_state(from_dict<fusion::ComplementaryState>(state));
  } else {
    throw py::value_error("the " + std::string(filter.name()) + " filter's state cannot be set");
  }
}

py::dict online_mag_state(const fusion::OnlineMagCalibrator& m) {
  py::dict d = to_dict(m.state());
  // Read only: what the estimate says of itself, beside the state that restores it.
  d["hard_iron_sigma_uT"] = m.hard_iron_sigma_uT();
  const fusion::OnlineMagCounters& c = m.counters();
  py::dict counters;
  counters["pairs_used"] = c.pairs_used;
  counters["pairs_gated"] = c.pairs_gated;
  counters["entries_disturbed"] = c.entries_disturbed;
  counters["relearns"] = c.relearns;
  counters["nis_mean"] = c.nis_mean;
  d["counters"] = counters;
  return d;
}

fusion::OnlineMagState online_mag_state_from_dict(const py::dict& state) {
  return from_dict<fusion::OnlineMagState>(state);
}

}  // namespace imud::python
