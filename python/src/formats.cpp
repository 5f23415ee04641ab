// EuRoC-style IMU CSV and TUM trajectories (formats/) as numpy arrays; BROAD's movement ranges.
#include "arrays.hpp"
#include "bindings.hpp"

#include "imud/formats/euroc_csv.hpp"
#include "imud/formats/format_error.hpp"
#include "imud/formats/time_ranges.hpp"
#include "imud/formats/tum_trajectory.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

namespace py = pybind11;

namespace imud::python {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

py::dict read_euroc(const std::string& path, bool skip_bad_lines) {
  formats::EurocCsvReader reader(path, formats::CsvReadOptions{skip_bad_lines});
  std::vector<std::int64_t> t;
  std::vector<Eigen::Vector3d> gyr, acc, mag;
  bool any_mag = false;
  fusion::ImuSample s;
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(kNan);
  while (reader.next(s)) {
    t.push_back(s.timestamp_ns);
    gyr.push_back(s.gyro_rad_s);
    acc.push_back(s.accel_m_s2 ? *s.accel_m_s2 : nan3);
    mag.push_back(s.mag_uT ? *s.mag_uT : nan3);
    any_mag = any_mag || s.mag_uT.has_value();
  }
  py::dict d;
  d["timestamps_ns"] = int64_array(t);
  d["gyr"] = vector_rows(gyr);
  d["acc"] = vector_rows(acc);
  d["mag"] = any_mag ? py::object(vector_rows(mag)) : py::none();
  d["skipped_lines"] = reader.skipped_lines();
  d["first_skip_reason"] = reader.first_skip_reason();
  d["cut_last_line"] = reader.cut_last_line();
  return d;
}

Int64Array timestamps(py::handle obj, ssize n) {
  Int64Array t = Int64Array::ensure(obj);
  if (!t || t.ndim() != 1 || t.shape(0) != n)
    throw py::value_error("timestamps_ns must be integers of shape (" + std::to_string(n) + ",)");
  return t;
}

void write_euroc(const std::string& path, py::handle timestamps_ns, py::handle gyr_obj, py::handle acc_obj,
                 py::handle mag_obj) {
  const DoubleArray gyr = rows(gyr_obj, 3, "gyr");
  const ssize n = gyr.shape(0);
  const Int64Array t = timestamps(timestamps_ns, n);
  const DoubleArray acc = rows(acc_obj, 3, "acc");
  if (acc.shape(0) != n) throw py::value_error("acc must have as many rows as gyr");
  std::optional<DoubleArray> mag;
  if (!mag_obj.is_none()) {
    mag = rows(mag_obj, 3, "mag");
    if (mag->shape(0) != n) throw py::value_error("mag must have as many rows as gyr");
  }
  formats::EurocCsvWriter writer(path, mag.has_value());
  fusion::ImuSample s;
  for (ssize i = 0; i < n; ++i) {
    s.timestamp_ns = t.data()[i];
    s.gyro_rad_s = Eigen::Vector3d(gyr.data() + 3 * i);
    s.accel_m_s2 = Eigen::Vector3d(acc.data() + 3 * i);
    if (mag) s.mag_uT = Eigen::Vector3d(mag->data() + 3 * i);
    writer.write(s);
  }
  if (!writer.flush()) throw formats::FormatError(path, 0, "write failed");
}

py::dict read_tum(const std::string& path) {
  std::size_t cut = 0;
  const std::vector<formats::TumPose> poses = formats::read_tum_file(path, &cut);
  const auto n = static_cast<ssize>(poses.size());
  Int64Array t(n);
  DoubleArray position({n, ssize{3}});
  DoubleArray quat({n, ssize{4}});
  for (ssize i = 0; i < n; ++i) {
    const formats::TumPose& p = poses[static_cast<std::size_t>(i)];
    t.mutable_data()[i] = p.timestamp_ns;
    Eigen::Map<Eigen::Vector3d>(position.mutable_data() + 3 * i) = p.position_m;
    double* q = quat.mutable_data() + 4 * i;
    q[0] = p.q_world_body.w();
    q[1] = p.q_world_body.x();
    q[2] = p.q_world_body.y();
    q[3] = p.q_world_body.z();
  }
  py::dict d;
  d["timestamps_ns"] = t;
  d["position"] = position;
  d["quat"] = quat;
  d["cut_last_line"] = cut;
  return d;
}

void write_tum(const std::string& path, py::handle timestamps_ns, py::handle quat_obj, py::handle position_obj,
               const std::string& header, bool nine_decimals) {
  const DoubleArray quat = rows(quat_obj, 4, "quat");
  const ssize n = quat.shape(0);
  const Int64Array t = timestamps(timestamps_ns, n);
  std::optional<DoubleArray> position;
  if (!position_obj.is_none()) {
    position = rows(position_obj, 3, "position");
    if (position->shape(0) != n) throw py::value_error("position must have as many rows as quat");
  }
  formats::TumWriter writer(path, header,
                            nine_decimals ? formats::TumPrecision::nine_decimals : formats::TumPrecision::exact);
  for (ssize i = 0; i < n; ++i) {
    formats::TumPose p;
    p.timestamp_ns = t.data()[i];
    if (position) p.position_m = Eigen::Vector3d(position->data() + 3 * i);
    const double* q = quat.data() + 4 * i;
    p.q_world_body = fusion::Quat(q[0], q[1], q[2], q[3]);
    writer.write(p);
  }
  if (!writer.flush()) throw formats::FormatError(path, 0, "write failed");
}

Int64Array read_ranges(const std::string& path) {
  const auto ranges = formats::read_time_ranges(path);
  Int64Array a({static_cast<ssize>(ranges.size()), ssize{2}});
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    a.mutable_data()[2 * i] = ranges[i].start_ns;
    a.mutable_data()[2 * i + 1] = ranges[i].end_ns;
  }
  return a;
}

}  // namespace

void bind_formats(py::module_& m) {
  m.def("read_euroc", &read_euroc, py::arg("path"), py::arg("skip_bad_lines") = false);
  m.def("write_euroc", &write_euroc, py::arg("path"), py::arg("timestamps_ns"), py::arg("gyr"), py::arg("acc"),
        py::arg("mag") = py::none());
  m.def("read_tum", &read_tum, py::arg("path"));
  m.def("write_tum", &write_tum, py::arg("path"), py::arg("timestamps_ns"), py::arg("quat"),
        py::arg("position") = py::none(), py::arg("header") = "", py::arg("nine_decimals") = false);
  m.def("read_ranges", &read_ranges, py::arg("path"));
}

}  // namespace imud::python
