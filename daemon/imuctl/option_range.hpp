#pragma once
// imuctl's numeric options are checked where CLI11 reads them, by the rule every other setting
// follows (formats/valid_range.hpp): "--rate: 1e-300 is outside its valid range (0, 100000]".

#include "setting_ranges.hpp"

#include "imud/formats/number_text.hpp"
#include "imud/formats/valid_range.hpp"

#include <CLI/CLI.hpp>

namespace imud::imuctl {

inline CLI::Validator in_range(const formats::ValidRange& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        const auto value = formats::parse_double(text);
        if (!value) return text + " is not a number (valid range " + range.text() + ")";
        if (!range.contains(*value)) return text + " is outside its valid range " + range.text();
        return {};
      },
      "in " + range.text());
}

}  // namespace imud::imuctl
