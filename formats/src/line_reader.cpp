#include "imud/formats/line_reader.hpp"

#include "imud/formats/regular_file.hpp"

#include <cstring>

namespace imud::formats {

namespace {
constexpr std::size_t kChunkBytes = 1 << 20;
}

LineReader::LineReader(const std::string& path)
    : path_(path), file_(open_regular_file(path)), buffer_(kChunkBytes) {}

bool LineReader::refill() {
  if (eof_) return false;
  // Move the partial line to the front, grow if one line is longer than the buffer.
  const std::size_t pending = end_ - begin_;
  if (pending > 0 && begin_ > 0) std::memmove(buffer_.data(), buffer_.data() + begin_, pending);
  begin_ = 0;
  end_ = pending;
  if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);
  const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_.get());
  if (got == 0) {
    eof_ = true;
    return false;
  }
  end_ += got;
  return true;
}

bool LineReader::next(std::string_view& line) {
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const void* nl = std::memchr(start, '\n', end_ - begin_);
    if (nl != nullptr) {
      const char* stop = static_cast<const char*>(nl);
      std::size_t len = static_cast<std::size_t>(stop - start);
      begin_ += len + 1;
      if (len > 0 && start[len - 1] == '\r') --len;
      line = std::string_view(start, len);
      ++line_number_;
      return true;
    }
    if (!refill()) {
      if (end_ > begin_) {  // last line without a newline
        const char* s = buffer_.data() + begin_;
        std::size_t len = end_ - begin_;
        begin_ = end_;
        if (len > 0 && s[len - 1] == '\r') --len;
        line = std::string_view(s, len);
        ++line_number_;
        unterminated_ = true;
        return true;
      }
      return false;
    }
  }
}

}  // namespace imud::formats
