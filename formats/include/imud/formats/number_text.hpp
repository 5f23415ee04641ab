#pragma once
// Locale-independent number parsing and printing (std::from_chars / std::to_chars), shared by the
// text formats.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace imud::formats {

/// Parses a whole field as a double ("nan" and "inf" accepted; surrounding spaces trimmed).
std::optional<double> parse_double(std::string_view field);
/// Parses a whole field as a signed 64-bit integer.
std::optional<std::int64_t> parse_int64(std::string_view field);
/// Parses seconds with up to nine decimals ("12.003500000") exactly into nanoseconds, without a
/// round trip through double; accepts more decimals by rounding to the nearest ns.
std::optional<std::int64_t> parse_seconds_to_ns(std::string_view field);

/// Appends the shortest text that reads back to exactly `value`.
void append_double(std::string& out, double value);
void append_int64(std::string& out, std::int64_t value);
/// Appends |value| <= 2 with exactly nine decimals ("-0.707106781"), much faster than the shortest
/// form; anything larger or non-finite falls back to append_double. Error <= 5e-10.
void append_nine_decimals(std::string& out, double value);
/// Appends ns as seconds with nine decimals, exactly ("-0.000000001" for −1 ns).
void append_ns_as_seconds(std::string& out, std::int64_t timestamp_ns);

/// Splits `line` at `sep` into at most `max_fields` views; returns how many were found (which may
/// exceed max_fields, in which case only the first max_fields are stored).
std::size_t split_fields(std::string_view line, char sep, std::string_view* fields,
                         std::size_t max_fields);

}  // namespace imud::formats
