#pragma once
// Buffered line-by-line reading of a text file, with line numbers; much faster than std::getline
// on an ifstream, which matters when a fuse over millions of samples is mostly parsing.

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace imud::formats {

class LineReader {
 public:
  /// Throws FormatError when the file cannot be opened or is not a regular file.
  explicit LineReader(const std::string& path);
  /// Next line without its terminator (LF or CR LF); false at end of file. The view is valid until
  /// the next call. A last line without a terminator is returned too.
  bool next(std::string_view& line);
  std::size_t line_number() const { return line_number_; }
  /// True once next() returned a last line that had no terminator: in a file written line by line,
  /// the line a crash or a full disk cut short.
  bool last_line_unterminated() const { return unterminated_; }
  const std::string& path() const { return path_; }

 private:
  bool refill();

  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;  // first unread byte in buffer_
  std::size_t end_ = 0;    // one past the last valid byte
  bool eof_ = false;
  bool unterminated_ = false;
  std::size_t line_number_ = 0;
};

}  // namespace imud::formats
