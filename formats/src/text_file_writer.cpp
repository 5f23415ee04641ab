#include "imud/formats/text_file_writer.hpp"

#include "imud/formats/format_error.hpp"

#include <cerrno>
#include <cstring>

namespace imud::formats {

TextFileWriter::TextFileWriter(const std::string& path) : file_(std::fopen(path.c_str(), "wb"), &std::fclose) {
  if (!file_) throw FormatError(path, 0, std::string("cannot create: ") + std::strerror(errno));
}

TextFileWriter::~TextFileWriter() { flush(); }

bool TextFileWriter::flush() {
  bool ok = true;
  if (!buffer_.empty()) {
    ok = std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get()) == buffer_.size();
    buffer_.clear();
  }
  return std::fflush(file_.get()) == 0 && ok;
}

}  // namespace imud::formats
