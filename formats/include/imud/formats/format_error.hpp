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
      : std::runtime_error(path + (line ? ":" + std::to_string(line) : std::string{}) + ": " + what),
        path_(std::move(path)),
        line_(line) {}
  const std::string& path() const { return path_; }
  std::size_t line() const { return line_; }

 private:
  std::string path_;
  std::size_t line_;
};

}  // namespace imud::formats
