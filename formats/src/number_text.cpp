#include "imud/formats/number_text.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace imud::formats {

namespace {
std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}
}  // namespace

namespace {
// Clinger's fast path for the plain decimals that IMU files are made of ("-0.00532674488"): with at
// most 15 significant digits the digits form an integer m < 2^53 and the number is m / 10^k with
// k ≤ 15, both exact doubles, so one IEEE division gives the correctly rounded value, the same
// double from_chars returns. Anything else (exponents, nan, spaces, '+', more digits) returns false
// and takes the general path.
bool parse_plain_decimal(std::string_view field, double& value) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  const char* p = field.data();
  const char* const end = p + field.size();
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  std::uint64_t mantissa = 0;
  int digits = 0;
  int fraction_digits = 0;
  for (; p != end && static_cast<unsigned>(*p - '0') < 10u; ++p, ++digits)
    mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  if (p != end && *p == '.') {
    for (++p; p != end && static_cast<unsigned>(*p - '0') < 10u; ++p, ++digits, ++fraction_digits)
      mantissa = mantissa * 10 + static_cast<unsigned>(*p - '0');
  }
  if (p != end || digits == 0 || digits > 15) return false;
  const double magnitude = static_cast<double>(mantissa) / kPow10[fraction_digits];
  value = negative ? -magnitude : magnitude;
  return true;
}
}  // namespace

std::optional<double> parse_double(std::string_view field) {
  if (double fast = 0.0; parse_plain_decimal(field, fast)) return fast;
  field = trim(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || ptr != field.data() + field.size() || field.empty()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_int64(std::string_view field) {
  field = trim(field);
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || ptr != field.data() + field.size() || field.empty()) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_seconds_to_ns(std::string_view field) {
  field = trim(field);
  bool negative = false;
  if (!field.empty() && (field.front() == '-' || field.front() == '+')) {
    negative = field.front() == '-';
    field.remove_prefix(1);
  }
  const auto dot = field.find('.');
  const std::string_view whole = field.substr(0, dot);
  std::string_view frac = dot == std::string_view::npos ? std::string_view{} : field.substr(dot + 1);
  if (whole.empty() && frac.empty()) return std::nullopt;
  std::int64_t seconds = 0;
  if (!whole.empty()) {
    const auto [p, ec] = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
    if (ec != std::errc{} || p != whole.data() + whole.size()) return std::nullopt;
    if (seconds > std::numeric_limits<std::int64_t>::max() / 1'000'000'000 - 1) return std::nullopt;
  }
  std::int64_t nanos = 0;
  int digits = 0;
  bool round_up = false;
  for (std::size_t n = 0; n < frac.size(); ++n) {
    const char ch = frac[n];
    if (ch < '0' || ch > '9') return std::nullopt;
    if (digits < 9) {
      nanos = nanos * 10 + (ch - '0');
      ++digits;
    } else if (digits == 9) {
      round_up = ch >= '5';
      ++digits;
    }
  }
  for (; digits < 9; ++digits) nanos *= 10;
  std::int64_t total = seconds * 1'000'000'000 + nanos + (round_up ? 1 : 0);
  return negative ? -total : total;
}

void append_double(std::string& out, double value) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, ec == std::errc{} ? ptr : buf);
}

void append_int64(std::string& out, std::int64_t value) {
  char buf[24];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, ec == std::errc{} ? ptr : buf);
}

void append_nine_decimals(std::string& out, double value) {
  if (!(std::abs(value) <= 2.0)) {
    append_double(out, value);
    return;
  }
  const auto units = static_cast<std::uint64_t>(std::llround(std::abs(value) * 1e9));
  char text[16];
  char* p = text;
  if (value < 0.0 && units != 0) *p++ = '-';
  *p++ = static_cast<char>('0' + units / 1'000'000'000u);
  *p++ = '.';
  std::uint64_t fraction = units % 1'000'000'000u;
  for (int k = 8; k >= 0; --k) {
    p[k] = static_cast<char>('0' + fraction % 10u);
    fraction /= 10u;
  }
  out.append(text, static_cast<std::size_t>(p + 9 - text));
}

void append_ns_as_seconds(std::string& out, std::int64_t timestamp_ns) {
  // Work in unsigned magnitude so INT64_MIN does not overflow.
  const bool negative = timestamp_ns < 0;
  const std::uint64_t mag = negative ? 0 - static_cast<std::uint64_t>(timestamp_ns)
                                     : static_cast<std::uint64_t>(timestamp_ns);
  if (negative) out.push_back('-');
  char buf[24];
  auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, mag / 1'000'000'000u);
  out.append(buf, ptr);
  out.push_back('.');
  std::uint64_t frac = mag % 1'000'000'000u;
  char digits[9];
  for (int n = 8; n >= 0; --n) {
    digits[n] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  out.append(digits, 9);
}

std::size_t split_fields(std::string_view line, char sep, std::string_view* fields,
                         std::size_t max_fields) {
  // memchr from field to field: this runs for every line of every file.
  const char* p = line.data();
  const char* const end = p + line.size();
  std::size_t count = 0;
  for (;;) {
    const auto* hit = static_cast<const char*>(std::memchr(p, sep, static_cast<std::size_t>(end - p)));
    const char* const stop = hit != nullptr ? hit : end;
    if (count < max_fields) fields[count] = std::string_view(p, static_cast<std::size_t>(stop - p));
    ++count;
    if (hit == nullptr) return count;
    p = hit + 1;
  }
}

}  // namespace imud::formats
