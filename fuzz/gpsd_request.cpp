// The client protocol's input side: a client's bytes, cut into requests by RequestSplitter in
// arbitrary reads, each parsed by parse_request (which never throws). Every request is at most
// kMaxRequestLength long, and a WATCH policy survives the trip through its own WATCH reply:
// printed as a request and parsed again it gives the same policy.

#include "fuzz_util.hpp"

#include "gpsd_protocol.hpp"

#include <string>

namespace {

using namespace imud::daemon;
using imud::fuzz::require;

bool same_policy(const WatchPolicy& a, const WatchPolicy& b) {
  return a.enable == b.enable && a.json == b.json && a.imu == b.imu && a.timing == b.timing &&
         a.rate_hz == b.rate_hz && a.frame == b.frame && a.device == b.device;
}

void check_round_trip(const WatchPolicy& policy) {
  const std::string request = "?WATCH=" + watch_object(policy).dump() + ";";
  const Request again = parse_request(request);
  require(again.kind == Request::Kind::watch);
  require(same_policy(apply_watch(WatchPolicy{}, again.watch), policy));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto bytes = imud::fuzz::bytes_of(data, size);
  (void)parse_request(imud::fuzz::text_of(data + 1, size - 1));

  RequestSplitter splitter;
  WatchPolicy policy;
  imud::fuzz::for_each_read(bytes.subspan(1), data[0], [&](std::span<const std::uint8_t> read) {
    splitter.feed(imud::fuzz::text_of(read.data(), read.size()));
    while (const auto text = splitter.next()) {
      require(text->size() <= kMaxRequestLength);
      const Request request = parse_request(*text);
      if (request.kind == Request::Kind::error) require(!request.error.empty());
      if (request.kind != Request::Kind::watch) continue;
      policy = apply_watch(policy, request.watch);
      check_round_trip(policy);
    }
  });
  return 0;
}
