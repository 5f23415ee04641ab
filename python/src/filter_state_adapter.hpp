#pragma once
// A filter's state as a Python dict, as far as each filter's C++ API exposes it: the layered
// filter's layers and learnt bias (LayeredFilter::state()), the complementary filter's complete
// state (ComplementaryFilter::state()), the gyro filter's orientation. The only place the package
// reads filter internals: a change of a C++ state struct is an edit here.

#include "imud/fusion/filter.hpp"

#include <pybind11/pybind11.h>

namespace imud::python {

pybind11::dict filter_state(const fusion::OrientationFilter& filter);

/// [w, x, y, z] as a numpy array.
pybind11::object quat_array(const fusion::Quat& q);
pybind11::object vec_array(const fusion::Vec3& v);

}  // namespace imud::python
