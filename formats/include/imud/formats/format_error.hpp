#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace imud::formats {

/// A file that could not be read or parsed: says which file, which line (1-based; 0 when the
/// problem is the file itself) and what is wrong.
class FormatError : public std::runtime_error {
 public:
  FormatError(std::string path, std::size_t line, const std::string& what)
      : std::runtime_error(message(path, line, what)), path_(std::move(path)), line_(line) {}
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }

 private:
  // Built by appending, not by chained operator+, which g++ 12 misreads as overlapping (-Wrestrict).
  static std::string message(const std::string& path, std::size_t line, const std::string& what) {
    std::string m = path;
    if (line != 0) m.append(":").append(std::to_string(line));
    m.append(": ").append(what);
    return m;
  }

  std::string path_;
  std::size_t line_;
};

}  // namespace imud::formats
