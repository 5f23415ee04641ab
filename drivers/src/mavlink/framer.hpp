#pragma once
// MAVLink framer, v1 and v2 in one stream. A v2 frame is 0xFD, len, incompat, compat, seq, sysid,
// compid, msgid (3 bytes), payload, CRC (2 bytes) [, 13-byte signature when incompat & 0x01]; a v1
// frame 0xFE, len, seq, sysid, compid, msgid (1 byte), payload, CRC. Only frames whose CRC can be
// checked (ids with a known CRC_EXTRA, see crc_extra()) are returned. A start byte followed by an id
// without a known CRC_EXTRA, an unknown incompat flag, or a CRC mismatch is dropped one byte at a
// time, so a stray start byte inside another message never swallows the real frames that follow;
// frames of other ids are scanned past in the same way.

#include "imud/drivers/framer.hpp"

namespace imud::drivers::mavlink {

class MavlinkFramer final : public Framer {
 public:
  void feed(std::span<const std::uint8_t> bytes) override { queue_.append(bytes); }
  std::optional<std::span<const std::uint8_t>> next_frame() override;
  void reset() override { queue_.clear(); }
  /// Candidate frames skipped for an id imud cannot check.
  std::uint64_t unknown_ids() const { return unknown_ids_; }
  std::uint64_t v1_frames() const { return v1_frames_; }
  std::uint64_t v2_frames() const { return v2_frames_; }

 private:
  ByteQueue queue_;
  std::uint64_t unknown_ids_ = 0;
  std::uint64_t v1_frames_ = 0;
  std::uint64_t v2_frames_ = 0;
};

}  // namespace imud::drivers::mavlink
