#pragma once
// The path a serial device's bytes take (framer → decoder → assembler, as the serial source runs
// it), fed one fuzz input as a stream of reads: every sample that comes out must be finite.

#include "fuzz_util.hpp"

#include "imud/drivers/serial/sample_decoder.hpp"

namespace imud::fuzz {

/// data[0] picks the read lengths; the rest is the stream.
inline void run_serial_stream(std::string_view protocol, const drivers::ProtocolOptions& options,
                              std::span<const std::uint8_t> data) {
  if (data.empty()) return;
  const auto decoder = drivers::make_sample_decoder(protocol, options);
  constexpr std::int64_t read_interval_ns = 1'000'000;
  std::int64_t host_ns = read_interval_ns;
  fusion::ImuSample sample;
  for_each_read(data.subspan(1), data[0], [&](std::span<const std::uint8_t> read) {
    decoder->feed(read, host_ns);
    host_ns += read_interval_ns;
    while (decoder->next_sample(sample)) require(sample_is_finite(sample));
  });
  require(decoder->counters().samples <= decoder->framer_counters().frames);
}

}  // namespace imud::fuzz
