#pragma once
// Opening the files imud and imuctl read (recordings, configuration, scenarios) only when they are
// regular files. A device or a FIFO given by mistake would otherwise be read without end
// (/dev/zero: memory; /dev/urandom: a core) or block before anything else starts (a FIFO), and a
// reader stuck in such a read does not see a stop request.

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace imud::formats {

using FilePtr = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

/// What `path` is when it exists but is not a regular file ("/dev/zero is a character device, not a
/// regular file"); empty for a regular file (symlinks followed) or a path that is not there (yet).
/// Never blocks, never reads.
std::optional<std::string> not_a_regular_file(const std::string& path);

/// Opens a regular file for reading; throws FormatError (line 0) naming the path otherwise. The open
/// does not block on a FIFO, and the check is made on the opened descriptor (no race with a rename).
FilePtr open_regular_file(const std::string& path);

/// The whole content of a regular file; FormatError otherwise or on a read error.
std::string read_regular_file(const std::string& path);

}  // namespace imud::formats
