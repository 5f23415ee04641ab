#include "arrays.hpp"

#include <algorithm>

namespace py = pybind11;

namespace imud::python {

namespace {

std::string dims_text(std::initializer_list<ssize> dims, bool leading_n) {
  std::string text = "(";
  if (leading_n) text += dims.size() == 0 ? "N," : "N, ";
  std::size_t k = 0;
  for (const ssize d : dims) {
    text += std::to_string(d);
    if (++k < dims.size()) text += ", ";
  }
  if (!leading_n && dims.size() == 1) text += ",";
  return text + ")";
}

DoubleArray as_double_array(py::handle obj, const char* name) {
  DoubleArray a = DoubleArray::ensure(obj);  // converts lists and other dtypes; empty when it cannot
  if (!a) throw py::type_error(std::string(name) + " must be an array of numbers");
  return a;
}

}  // namespace

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) {
    text += std::to_string(a.shape(k));
    if (k + 1 < a.ndim() || a.ndim() == 1) text += k + 1 < a.ndim() ? ", " : ",";
  }
  return text + ")";
}

Items items(py::handle obj, std::initializer_list<ssize> item_shape, const char* name) {
  Items out;
  out.array = as_double_array(obj, name);
  const auto rank = static_cast<ssize>(item_shape.size());
  const ssize nd = out.array.ndim();
  bool matches = nd == rank || nd == rank + 1;
  if (matches) {
    ssize k = nd - rank;
    for (const ssize d : item_shape) matches = matches && out.array.shape(k++) == d;
  }
  if (!matches)
    throw py::value_error(std::string(name) + " must have shape " + dims_text(item_shape, false) + " or " +
                          dims_text(item_shape, true) + ", not " + shape_text(out.array));
  out.single = nd == rank;
  out.count = out.single ? 1 : out.array.shape(0);
  for (const ssize d : item_shape) out.width *= d;
  return out;
}

DoubleArray new_items(ssize count, bool single, std::initializer_list<ssize> item_shape) {
  std::vector<ssize> shape;
  if (!single) shape.push_back(count);
  for (const ssize d : item_shape) shape.push_back(d);  // (insert() of a range: g++ 12 -Wstringop-overflow)
  return DoubleArray(shape);
}

ssize broadcast_count(std::initializer_list<const Items*> batches, bool& single) {
  ssize count = 1;
  single = true;
  for (const Items* b : batches) {
    if (b->single) continue;
    if (!single && b->count != count)
      throw py::value_error("batches of different lengths: " + std::to_string(count) + " and " +
                            std::to_string(b->count));
    count = b->count;
    single = false;
  }
  return count;
}

Int64Array int64_array(const std::vector<std::int64_t>& v) {
  Int64Array a(static_cast<ssize>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

DoubleArray rows(py::handle obj, ssize cols, const char* name) {
  DoubleArray a = as_double_array(obj, name);
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw py::value_error(std::string(name) + " must have shape (N, " + std::to_string(cols) + "), not " +
                          shape_text(a));
  return a;
}

}  // namespace imud::python
