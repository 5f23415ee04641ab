#pragma once
// What a pure decoder returns: the decoded message, or why the bytes were not one.

#include <string_view>
#include <utility>
#include <variant>

namespace imud::drivers {

enum class DecodeError {
  truncated,            // fewer bytes than the message needs
  oversized,            // more bytes than one message
  bad_start,            // wrong start byte or message marker
  bad_checksum,         // checksum or CRC mismatch
  unsupported_message,  // a valid frame of a kind imud does not use (skipped, counted)
  malformed,            // a field that does not parse (text protocols) or an unsupported flag
  non_finite,           // NaN or infinity in a float field
};

constexpr std::string_view to_string(DecodeError e) {
  switch (e) {
    case DecodeError::truncated: return "truncated";
    case DecodeError::oversized: return "oversized";
    case DecodeError::bad_start: return "bad start byte";
    case DecodeError::bad_checksum: return "bad checksum";
    case DecodeError::unsupported_message: return "unsupported message";
    case DecodeError::malformed: return "malformed";
    case DecodeError::non_finite: return "non-finite value";
  }
  return "?";
}

/// An expected-like result: a value of T or a DecodeError.
template <class T>
class Decoded {
 public:
  Decoded(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor): return value or error
  Decoded(DecodeError error) : v_(error) {}   // NOLINT(google-explicit-constructor)
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  const T& value() const { return std::get<0>(v_); }
  const T& operator*() const { return value(); }
  const T* operator->() const { return &value(); }
  DecodeError error() const { return std::get<1>(v_); }

 private:
  std::variant<T, DecodeError> v_;
};

}  // namespace imud::drivers
