#pragma once
// A text file written through one big buffer: writers append a line to buffer(), call end_line(), and
// the bytes reach the OS in 64 KiB blocks or on flush(). Shared by the CSV and TUM writers.

#include <cstdio>
#include <memory>
#include <string>

namespace imud::formats {

class TextFileWriter {
 public:
  /// Creates (truncates) `path`; throws FormatError when it cannot.
  explicit TextFileWriter(const std::string& path);
  ~TextFileWriter();
  TextFileWriter(const TextFileWriter&) = delete;
  TextFileWriter& operator=(const TextFileWriter&) = delete;

  std::string& buffer() { return buffer_; }
  /// Call after appending each whole line: writes the buffer out once it is large.
  void end_line() {
    if (buffer_.size() >= kFlushBytes) flush();
  }
  /// Hands everything buffered to the OS (a crash after this loses nothing written before it).
  /// False when the OS did not take it all (disk full, I/O error).
  bool flush();

 private:
  static constexpr std::size_t kFlushBytes = 1 << 16;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::string buffer_;
};

}  // namespace imud::formats
