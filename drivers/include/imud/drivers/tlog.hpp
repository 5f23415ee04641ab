#pragma once
// MAVLink telemetry logs (.tlog), as QGroundControl and Mission Planner write them: every MAVLink
// frame (v1 or v2) as it arrived, preceded by the ground station's receive time, an 8-byte
// big-endian count of microseconds since the Unix epoch. Nothing else: no header, no lengths.
//
// `replay:FILE.tlog` plays one through the MAVLink decoders (RawCaptureSource), each frame fed with
// its recorded receive time and paced by it (`?speed=`, `max`), with the MAVLink options of a serial
// URI (`?mavlink_raw_imu=counts`, `mavlink_msgid=…`).

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace imud::drivers {

/// True if `path` ends in ".tlog", or its first record looks like one (a time after 2001 and a
/// MAVLink start byte after it).
bool is_tlog(const std::string& path);

/// Reads the next record: `frame` gets the whole frame, `receive_ns` its time. False at the end of
/// the file, or at a record that is cut short or does not start with a MAVLink start byte (then
/// `trailing_bytes` counts what was left unread of the file from that record on).
bool read_tlog_record(std::FILE* file, std::vector<std::uint8_t>& frame, std::int64_t& receive_ns,
                      std::size_t& trailing_bytes);

}  // namespace imud::drivers
