// The rotation library (fusion/rotation.hpp, euler.hpp, swing_twist.hpp) on numpy arrays. Every
// function takes one item ((4,) a quaternion [w, x, y, z], (3,) a vector, (3, 3) a matrix) or a
// batch of N; in a function of two, a single item pairs with every item of the other's batch.
#include "arrays.hpp"
#include "bindings.hpp"

#include "imud/fusion/euler.hpp"
#include "imud/fusion/rotation.hpp"
#include "imud/fusion/swing_twist.hpp"

#include <pybind11/stl.h>

#include <string>
#include <vector>

namespace py = pybind11;

namespace imud::python {

namespace {

using fusion::Quat;
using fusion::Vec3;
using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

constexpr std::initializer_list<ssize> kQuat{4};
constexpr std::initializer_list<ssize> kVec{3};
constexpr std::initializer_list<ssize> kMat{3, 3};
constexpr std::initializer_list<ssize> kScalar{};

Quat load_quat(const double* p) { return Quat(p[0], p[1], p[2], p[3]); }
void store_quat(const Quat& q, double* o) {
  o[0] = q.w();
  o[1] = q.x();
  o[2] = q.y();
  o[3] = q.z();
}
Vec3 load_vec(const double* p) { return Vec3(p); }
void store_vec(const Vec3& v, double* o) { Eigen::Map<Vec3>{o} = v; }
fusion::Mat3 load_mat(const double* p) { return Eigen::Map<const RowMajor3>(p); }
void store_mat(const fusion::Mat3& m, double* o) { Eigen::Map<RowMajor3>{o} = m; }

ssize width(std::initializer_list<ssize> shape) {
  ssize w = 1;
  for (const ssize d : shape) w *= d;
  return w;
}

/// out_i = f(in_i) over a batch.
template <class F>
DoubleArray map1(py::handle in, std::initializer_list<ssize> in_shape, const char* name,
                 std::initializer_list<ssize> out_shape, F f) {
  const Items a = items(in, in_shape, name);
  DoubleArray out = new_items(a.count, a.single, out_shape);
  double* o = out.mutable_data();
  const ssize w = width(out_shape);
  for (ssize i = 0; i < a.count; ++i) f(a.item(i), o + i * w);
  return out;
}

/// out_i = f(a_i, b_i), a single item broadcast against the other's batch.
template <class F>
DoubleArray map2(const Items& a, const Items& b, std::initializer_list<ssize> out_shape, F f) {
  bool single = false;
  const ssize n = broadcast_count({&a, &b}, single);
  DoubleArray out = new_items(n, single, out_shape);
  double* o = out.mutable_data();
  const ssize w = width(out_shape);
  for (ssize i = 0; i < n; ++i) f(a.item(i), b.item(i), o + i * w);
  return out;
}

fusion::EulerSequence sequence(const std::string& text) {
  const auto seq = fusion::parse_euler_sequence(text);
  if (!seq)
    throw py::value_error("unknown Euler sequence '" + text +
                          "' (e.g. 'ZYX', 'XYX', 'ZYX-extrinsic'; imud.euler_sequences() lists all 24)");
  return *seq;
}

std::string sequence_text(const fusion::EulerSequence& s) {
  std::string text;
  for (const int a : s.axes) text += static_cast<char>('X' + a);
  return text + (s.frame == fusion::EulerFrame::intrinsic ? "-intrinsic" : "-extrinsic");
}

}  // namespace

void bind_rotation(py::module_& m) {
  m.def("quat_to_matrix", [](py::handle q) {
    return map1(q, kQuat, "q", kMat, [](const double* p, double* o) { store_mat(fusion::to_matrix(load_quat(p).normalized()), o); });
  });
  m.def("matrix_to_quat", [](py::handle r) {
    return map1(r, kMat, "matrix", kQuat, [](const double* p, double* o) { store_quat(fusion::from_matrix(load_mat(p)), o); });
  });
  m.def("quat_to_rotvec", [](py::handle q) {
    return map1(q, kQuat, "q", kVec,
                [](const double* p, double* o) { store_vec(fusion::log_rotation_vector(load_quat(p).normalized()), o); });
  });
  m.def("rotvec_to_quat", [](py::handle v) {
    return map1(v, kVec, "rotvec", kQuat, [](const double* p, double* o) { store_quat(fusion::exp_rotation_vector(load_vec(p)), o); });
  });
  m.def("rotvec_to_matrix", [](py::handle v) {
    return map1(v, kVec, "rotvec", kMat,
                [](const double* p, double* o) { store_mat(fusion::matrix_from_rotation_vector(load_vec(p)), o); });
  });
  m.def("matrix_to_rotvec", [](py::handle r) {
    return map1(r, kMat, "matrix", kVec,
                [](const double* p, double* o) { store_vec(fusion::rotation_vector_from_matrix(load_mat(p)), o); });
  });
  m.def("quat_to_axis_angle", [](py::handle q) {
    const Items a = items(q, kQuat, "q");
    DoubleArray axis = new_items(a.count, a.single, kVec);
    DoubleArray angle = new_items(a.count, a.single, kScalar);
    for (ssize i = 0; i < a.count; ++i) {
      const fusion::AxisAngle aa = fusion::to_axis_angle(load_quat(a.item(i)).normalized());
      store_vec(aa.axis, axis.mutable_data() + 3 * i);
      angle.mutable_data()[i] = aa.angle_rad;
    }
    return py::make_tuple(axis, angle);
  });
  m.def("axis_angle_to_quat", [](py::handle axis, py::handle angle) {
    return map2(items(axis, kVec, "axis"), items(angle, kScalar, "angle"), kQuat,
                [](const double* ax, const double* an, double* o) {
                  store_quat(fusion::from_axis_angle(load_vec(ax).normalized(), *an), o);
                });
  });
  m.def("quat_to_euler", [](py::handle q, const std::string& seq_text) {
    const fusion::EulerSequence seq = sequence(seq_text);
    const Items a = items(q, kQuat, "q");
    DoubleArray angles = new_items(a.count, a.single, kVec);
    std::vector<ssize> lock_shape;
    if (!a.single) lock_shape.push_back(a.count);
    py::array_t<bool> lock(lock_shape);
    for (ssize i = 0; i < a.count; ++i) {
      const fusion::EulerAngles e = fusion::euler_from_quat(seq, load_quat(a.item(i)).normalized());
      for (int k = 0; k < 3; ++k) angles.mutable_data()[3 * i + k] = e.angles_rad[static_cast<std::size_t>(k)];
      lock.mutable_data()[i] = e.gimbal_lock;
    }
    return py::make_tuple(angles, lock);
  });
  m.def("euler_to_quat", [](py::handle angles, const std::string& seq_text) {
    const fusion::EulerSequence seq = sequence(seq_text);
    return map1(angles, kVec, "angles", kQuat, [&seq](const double* p, double* o) {
      store_quat(fusion::quat_from_euler(seq, {p[0], p[1], p[2]}), o);
    });
  });
  m.def("euler_sequences", [] {
    std::vector<std::string> names;
    for (const auto frame : {fusion::EulerFrame::intrinsic, fusion::EulerFrame::extrinsic})
      for (const auto& s : fusion::all_euler_sequences(frame)) names.push_back(sequence_text(s));
    return names;
  });
  m.def("quat_multiply", [](py::handle a, py::handle b) {
    return map2(items(a, kQuat, "a"), items(b, kQuat, "b"), kQuat,
                [](const double* p, const double* r, double* o) { store_quat(load_quat(p) * load_quat(r), o); });
  });
  m.def("quat_inverse", [](py::handle q) {
    return map1(q, kQuat, "q", kQuat, [](const double* p, double* o) { store_quat(fusion::inverse(load_quat(p)), o); });
  });
  m.def("quat_canonical", [](py::handle q) {
    return map1(q, kQuat, "q", kQuat, [](const double* p, double* o) { store_quat(fusion::canonical(load_quat(p)), o); });
  });
  m.def("quat_rotate", [](py::handle q, py::handle v) {
    return map2(items(q, kQuat, "q"), items(v, kVec, "v"), kVec, [](const double* p, const double* r, double* o) {
      store_vec(fusion::rotate_by_sandwich(load_quat(p), load_vec(r)), o);
    });
  });
  m.def("angle_between", [](py::handle a, py::handle b) {
    return map2(items(a, kQuat, "a"), items(b, kQuat, "b"), kScalar, [](const double* p, const double* r, double* o) {
      *o = fusion::angle_between(load_quat(p), load_quat(r));
    });
  });
  m.def("slerp", [](py::handle a, py::handle b, py::handle t) {
    const Items qa = items(a, kQuat, "a");
    const Items qb = items(b, kQuat, "b");
    const Items tt = items(t, kScalar, "t");
    bool single = false;
    const ssize n = broadcast_count({&qa, &qb, &tt}, single);
    DoubleArray out = new_items(n, single, kQuat);
    for (ssize i = 0; i < n; ++i)
      store_quat(fusion::slerp(load_quat(qa.item(i)).normalized(), load_quat(qb.item(i)).normalized(), *tt.item(i)),
                 out.mutable_data() + 4 * i);
    return out;
  });
  m.def("swing_twist", [](py::handle q, py::handle axis) {
    const Items qs = items(q, kQuat, "q");
    const Items ax = items(axis, kVec, "axis");
    bool single = false;
    const ssize n = broadcast_count({&qs, &ax}, single);
    DoubleArray swing = new_items(n, single, kQuat);
    DoubleArray twist = new_items(n, single, kQuat);
    DoubleArray swing_angle = new_items(n, single, kScalar);
    DoubleArray twist_angle = new_items(n, single, kScalar);
    for (ssize i = 0; i < n; ++i) {
      const fusion::SwingTwist st =
          fusion::swing_twist(load_quat(qs.item(i)).normalized(), load_vec(ax.item(i)).normalized());
      store_quat(st.swing, swing.mutable_data() + 4 * i);
      store_quat(st.twist, twist.mutable_data() + 4 * i);
      swing_angle.mutable_data()[i] = st.swing_angle_rad;
      twist_angle.mutable_data()[i] = st.twist_angle_rad;
    }
    return py::make_tuple(swing, twist, swing_angle, twist_angle);
  });
}

}  // namespace imud::python
