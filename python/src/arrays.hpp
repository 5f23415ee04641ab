#pragma once
// numpy arrays in and out: shape checks with the messages the tests expect, and batches of items
// (quaternions, vectors, matrices) where one item stands for a batch of any length.

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace imud::python {

using DoubleArray = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;
using Int64Array = pybind11::array_t<std::int64_t, pybind11::array::c_style | pybind11::array::forcecast>;
using ssize = pybind11::ssize_t;

/// Items of shape `item` ({4} a quaternion, {3, 3} a matrix, {} a number): an array of exactly that
/// shape is one item (`single`; results then have no leading axis), one of shape (N, *item) is N.
struct Items {
  DoubleArray array;
  ssize count = 0;
  bool single = false;
  ssize width = 1;  // doubles per item
  /// Item i; a single item is every item (it broadcasts against a batch).
  const double* item(ssize i) const { return array.data() + (single ? 0 : i * width); }
};

/// ValueError "NAME must have shape (4,) or (N, 4), not (2, 3)" for any other shape.
Items items(pybind11::handle obj, std::initializer_list<ssize> item_shape, const char* name);

/// A new array of `count` items of shape `item`, or one item when `single`.
DoubleArray new_items(ssize count, bool single, std::initializer_list<ssize> item_shape);

/// The common length of batches that are each single or of one length; ValueError otherwise.
/// `single` says whether all of them were single.
ssize broadcast_count(std::initializer_list<const Items*> batches, bool& single);

/// An (N, cols) array, exactly two-dimensional: ValueError "NAME must have shape (N, 3), not (5,)".
DoubleArray rows(pybind11::handle obj, ssize cols, const char* name);

/// Vectors as the rows of an (N, rows) array.
template <int Rows>
DoubleArray vector_rows(const std::vector<Eigen::Matrix<double, Rows, 1>>& v) {
  DoubleArray a({static_cast<ssize>(v.size()), ssize{Rows}});
  for (std::size_t i = 0; i < v.size(); ++i) Eigen::Map<Eigen::Matrix<double, Rows, 1>>(a.mutable_data() + Rows * i) = v[i];
  return a;
}

/// An (N,) int64 array.
Int64Array int64_array(const std::vector<std::int64_t>& v);

/// "(5, 3)".
std::string shape_text(const pybind11::array& a);

}  // namespace imud::python
