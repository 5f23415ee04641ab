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
// Eight ASCII bytes at p as one little-endian word (memcpy: no alignment or aliasing assumptions).
inline std::uint64_t load_eight(const char* p) {
  std::uint64_t word;
  std::memcpy(&word, p, sizeof word);
  return word;
}

// True if every byte of the word is '0'..'9' (0x30..0x39): the high nibble of each byte must be 3,
// and adding 6 must not carry into it (0x3A..0x3F would reach 0x4_).
inline bool all_eight_digits(std::uint64_t word) {
  constexpr std::uint64_t kHigh = 0xF0F0F0F0F0F0F0F0u;
  return ((word & kHigh) | (((word + 0x0606060606060606u) & kHigh) >> 4)) == 0x3333333333333333u;
}

// The value of eight ASCII digits in a word, first digit in the lowest byte, with three multiplies
// instead of eight: adjacent digits are combined into pairs (10 a + b), pairs into quadruples
// (100 ab + cd), and the two quadruples into the result (10⁴ abcd + efgh), each step working on all
// lanes of the word at once.
inline std::uint32_t eight_digit_value(std::uint64_t word) {
  word -= 0x3030303030303030u;                  // bytes are now digit values 0..9
  word = word * 10 + (word >> 8);               // byte 2k holds the pair 10 d[2k] + d[2k+1]
  constexpr std::uint64_t kPairMask = 0x000000FF000000FFu;
  constexpr std::uint64_t kOuter = 100 + (1'000'000ull << 32);  // weights of pairs 0 and 2
  constexpr std::uint64_t kInner = 1 + (10'000ull << 32);       // weights of pairs 1 and 3
  return static_cast<std::uint32_t>(
      (((word & kPairMask) * kOuter) + (((word >> 16) & kPairMask) * kInner)) >> 32);
}

// Appends the decimal digits at p to value (value·10ⁿ + digits), eight at a time where it can, and
// returns how many it read; p is left on the first non-digit. Only the count tells whether value
// overflowed: callers reject counts that cannot fit (unsigned wrap-around is defined behaviour).
inline int accumulate_digits(const char*& p, const char* end, std::uint64_t& value) {
  int count = 0;
  while (end - p >= 8) {
    const std::uint64_t word = load_eight(p);
    if (!all_eight_digits(word)) break;
    value = value * 100'000'000u + eight_digit_value(word);
    p += 8;
    count += 8;
  }
  for (; p != end && static_cast<unsigned>(*p - '0') < 10u; ++p, ++count)
    value = value * 10 + static_cast<unsigned>(*p - '0');
  return count;
}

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
  int digits = accumulate_digits(p, end, mantissa);
  int fraction_digits = 0;
  if (p != end && *p == '.') {
    ++p;
    fraction_digits = accumulate_digits(p, end, mantissa);
    digits += fraction_digits;
  }
  if (p != end || digits == 0 || digits > 15) return false;
  const double magnitude = static_cast<double>(mantissa) / kPow10[fraction_digits];
  value = negative ? -magnitude : magnitude;
  return true;
}

// Writes v < 10⁹ as exactly nine digits with leading zeros, two digits per division by a constant
// (which the compiler turns into a multiply) from a table of the hundred pairs.
void write_nine_digits(char* out, std::uint32_t v) {
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  out[0] = static_cast<char>('0' + v / 100'000'000u);
  std::uint32_t rest = v % 100'000'000u;
  const std::uint32_t high = rest / 10'000u;
  const std::uint32_t low = rest % 10'000u;
  std::memcpy(out + 1, kPairs + 2 * (high / 100u), 2);
  std::memcpy(out + 3, kPairs + 2 * (high % 100u), 2);
  std::memcpy(out + 5, kPairs + 2 * (low / 100u), 2);
  std::memcpy(out + 7, kPairs + 2 * (low % 100u), 2);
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
  {
    // Fast path: plain non-negative digits, up to 18 of them (always below 2⁶³), as timestamps are.
    const char* p = field.data();
    const char* const end = p + field.size();
    std::uint64_t value = 0;
    const int digits = accumulate_digits(p, end, value);
    if (p == end && digits > 0 && digits <= 18) return static_cast<std::int64_t>(value);
  }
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
  // Rounding half up by truncating x + 0.5 (x ≥ 0), cheaper than llround's library call. The sum is
  // exact for x ≥ 0.5; below, only an x within 2⁻⁵⁴ of 0.5 can round up, 5e-10 off at worst.
  const auto units = static_cast<std::uint32_t>(std::abs(value) * 1e9 + 0.5);
  char text[16];
  char* p = text;
  if (value < 0.0 && units != 0) *p++ = '-';
  *p++ = static_cast<char>('0' + units / 1'000'000'000u);
  *p++ = '.';
  write_nine_digits(p, units % 1'000'000'000u);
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
  char digits[9];
  write_nine_digits(digits, static_cast<std::uint32_t>(mag % 1'000'000'000u));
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
