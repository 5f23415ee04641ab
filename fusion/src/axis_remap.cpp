#include "imud/fusion/axis_remap.hpp"

#include <cctype>

namespace imud::fusion {

std::optional<AxisRemap> AxisRemap::parse(std::string_view text) {
  std::string compact;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      compact += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (compact == "identity") return AxisRemap{};
  AxisRemap r;
  std::size_t pos = 0;
  bool used[3] = {false, false, false};
  for (int k = 0; k < 3; ++k) {
    if (k > 0) {
      if (pos >= compact.size() || compact[pos] != ',') return std::nullopt;
      ++pos;
    }
    double sign = 1.0;
    if (pos < compact.size() && (compact[pos] == '+' || compact[pos] == '-')) {
      sign = compact[pos] == '-' ? -1.0 : 1.0;
      ++pos;
    }
    if (pos >= compact.size()) return std::nullopt;
    const char c = compact[pos++];
    if (c < 'x' || c > 'z') return std::nullopt;
    const int axis = c - 'x';
    if (used[axis]) return std::nullopt;
    used[axis] = true;
    r.axis_[static_cast<std::size_t>(k)] = axis;
    r.sign_[static_cast<std::size_t>(k)] = sign;
  }
  if (pos != compact.size()) return std::nullopt;
  if (r.matrix().determinant() < 0.0) return std::nullopt;
  return r;
}

std::array<AxisRemap, 24> AxisRemap::all() {
  std::array<AxisRemap, 24> out{};
  std::size_t n = 0;
  static constexpr std::array<std::array<int, 3>, 6> kPermutations{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& p : kPermutations) {
    for (int signs = 0; signs < 8; ++signs) {
      AxisRemap r;
      r.axis_ = p;
      for (std::size_t k = 0; k < 3; ++k) r.sign_[k] = (signs >> k) & 1 ? -1.0 : 1.0;
      if (r.matrix().determinant() > 0.0) out[n++] = r;
    }
  }
  return out;
}

Mat3 AxisRemap::matrix() const {
  Mat3 m = Mat3::Zero();
  for (int k = 0; k < 3; ++k) m(k, axis_[static_cast<std::size_t>(k)]) = sign_[static_cast<std::size_t>(k)];
  return m;
}

std::string AxisRemap::text() const {
  std::string out;
  for (std::size_t k = 0; k < 3; ++k) {
    if (k > 0) out += ',';
    if (sign_[k] < 0) out += '-';
    out += static_cast<char>('x' + axis_[k]);
  }
  return out;
}

}  // namespace imud::fusion
