#pragma once
// Text from a peer (a request, a header) as it may appear in a log line: control bytes (ESC, CR,
// LF, …), DEL and bytes above 0x7e become \xNN, and the backslash \\, so that what a client sends
// can neither move the terminal's cursor nor forge a line of its own in the log.

#include <string>
#include <string_view>

namespace imud::daemon {

inline std::string printable(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\') {
      out += "\\\\";
    } else if (c < 0x20 || c >= 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace imud::daemon
