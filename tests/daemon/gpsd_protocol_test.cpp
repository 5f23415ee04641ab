#include "gpsd_protocol.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

std::vector<std::string> split_all(std::string_view bytes) {
  RequestSplitter s;
  s.feed(bytes);
  std::vector<std::string> out;
  while (auto r = s.next()) out.push_back(*r);
  return out;
}

TEST(RequestSplitter, AcceptsNewlineSemicolonAndBareJson) {
  EXPECT_EQ(split_all("?WATCH={\"enable\":true,\"json\":true};"),
            std::vector<std::string>{"?WATCH={\"enable\":true,\"json\":true}"});
  EXPECT_EQ(split_all("?WATCH={\"enable\":true}\r\n"), std::vector<std::string>{"?WATCH={\"enable\":true}"});
  EXPECT_EQ(split_all("?POLL;?DEVICES;\n?VERSION;"), (std::vector<std::string>{"?POLL", "?DEVICES", "?VERSION"}));
  EXPECT_EQ(split_all("junk\n"), std::vector<std::string>{"junk"});
}

TEST(RequestSplitter, SemicolonInsideJsonStringDoesNotSplit) {
  EXPECT_EQ(split_all("?WATCH={\"device\":\"a;b}\"};"), std::vector<std::string>{"?WATCH={\"device\":\"a;b}\"}"});
}

TEST(RequestSplitter, WaitsForTheRestOfARequest) {
  RequestSplitter s;
  s.feed("?WATCH={\"ena");
  EXPECT_FALSE(s.next());
  s.feed("ble\":true};");
  EXPECT_EQ(s.next(), "?WATCH={\"enable\":true}");
  EXPECT_FALSE(s.next());
}

TEST(RequestSplitter, OverlongRequestIsReportedAndDiscardedToNewline) {
  RequestSplitter s;
  s.feed("?WATCH={\"x\":\"" + std::string(kMaxRequestLength + 10, 'a'));
  EXPECT_EQ(s.next(), std::string(kTooLongRequest));
  s.feed("still the same line\n?POLL;");
  EXPECT_EQ(s.next(), "?POLL");
  EXPECT_EQ(parse_request(std::string(kTooLongRequest)).kind, Request::Kind::error);
}

TEST(RequestSplitter, ConfiguredLimitIsTheOneEnforcedAndReported) {
  RequestSplitter s(80);
  const std::string fits = "?WATCH={\"device\":\"" + std::string(60, 'd') + "\"}";  // 80 characters
  ASSERT_EQ(fits.size(), 80u);
  s.feed(fits + "\n");
  EXPECT_EQ(s.next(), fits);
  s.feed("?WATCH={\"device\":\"" + std::string(61, 'd') + "\"}\n");  // 81: one too many
  EXPECT_EQ(s.next(), std::string(kTooLongRequest));
  EXPECT_EQ(parse_request(std::string(kTooLongRequest), 80).error, "request too long (at most 80 characters)");
}

TEST(ParseRequest, StatsIsImudsOwnRequest) {
  EXPECT_EQ(parse_request("?STATS;").kind, Request::Kind::stats);
  EXPECT_EQ(parse_request("?STATS={}").kind, Request::Kind::error);
}

TEST(ParseRequest, SimpleCommands) {
  EXPECT_EQ(parse_request("?POLL").kind, Request::Kind::poll);
  EXPECT_EQ(parse_request("?POLL;").kind, Request::Kind::poll);
  EXPECT_EQ(parse_request("?DEVICES").kind, Request::Kind::devices);
  EXPECT_EQ(parse_request("?VERSION").kind, Request::Kind::version);
  EXPECT_EQ(parse_request("?WATCH").kind, Request::Kind::watch);
}

TEST(ParseRequest, ErrorsForAnythingElse) {
  for (const char* bad : {"hello", "?", "?FOO;", "?WATCH={", "?WATCH=[1]", "?WATCH={\"enable\":\"yes\"}",
                          "?WATCH={\"rate\":-1}", "?WATCH={\"frame\":\"XYZ\"}", "?POLL={}", ""}) {
    const auto r = parse_request(bad);
    EXPECT_EQ(r.kind, Request::Kind::error) << bad;
    EXPECT_FALSE(r.error.empty()) << bad;
  }
}

TEST(ParseRequest, WatchFieldsAndExtensions) {
  const auto r = parse_request(R"(?WATCH={"enable":true,"json":true,"rate":60,"frame":"NED","imu":true,"device":"d","nmea":false})");
  ASSERT_EQ(r.kind, Request::Kind::watch);
  EXPECT_EQ(r.watch.enable, true);
  EXPECT_EQ(r.watch.json, true);
  EXPECT_EQ(r.watch.rate_hz, 60.0);
  EXPECT_EQ(r.watch.frame, WorldFrame::ned);
  EXPECT_EQ(r.watch.imu, true);
  EXPECT_EQ(r.watch.device, "d");
  EXPECT_FALSE(r.watch.nmea);
  EXPECT_TRUE(parse_request(R"(?WATCH={"enable":true,"nmea":true})").watch.nmea);
}

TEST(ApplyWatch, EnableImpliesJsonAndDisableStops) {
  WatchPolicy p;
  p = apply_watch(p, parse_request(R"(?WATCH={"enable":true})").watch);
  EXPECT_TRUE(p.streaming());
  p = apply_watch(p, parse_request(R"(?WATCH={"rate":10})").watch);
  EXPECT_TRUE(p.streaming());
  EXPECT_EQ(p.rate_hz, 10.0);
  p = apply_watch(p, parse_request(R"(?WATCH={"enable":false})").watch);
  EXPECT_FALSE(p.streaming());
  EXPECT_EQ(p.rate_hz, 10.0);
}

TEST(Objects, LinesEndInCrLfAndNeverContainNull) {
  const std::string v = to_line(version_object());
  ASSERT_GE(v.size(), 2u);
  EXPECT_EQ(v.substr(v.size() - 2), "\r\n");
  EXPECT_EQ(v.find("null"), std::string::npos);
  EXPECT_NE(v.find("\"class\":\"VERSION\""), std::string::npos);
  EXPECT_NE(v.find("\"proto_major\":3"), std::string::npos);

  DeviceInfo gone{"imu0", "replay", std::nullopt};
  const auto d = device_object(gone);
  EXPECT_EQ(d["activated"], 0);
  DeviceInfo active{"imu0", "replay", 1'700'000'000'123'000'000LL};
  EXPECT_EQ(device_object(active)["activated"], "2023-11-14T22:13:20.123Z");
  EXPECT_EQ(devices_object({gone, active})["devices"].size(), 2u);
}

TEST(Objects, WatchEchoesThePolicy) {
  WatchPolicy p;
  p.enable = p.json = true;
  p.rate_hz = 60;
  p.frame = WorldFrame::ned;
  const auto w = watch_object(p);
  EXPECT_EQ(w["class"], "WATCH");
  EXPECT_EQ(w["enable"], true);
  EXPECT_EQ(w["rate"], 60.0);
  EXPECT_EQ(w["frame"], "NED");
  EXPECT_FALSE(w.contains("device"));
}

TEST(Iso8601, FormatsUtcWithMilliseconds) {
  EXPECT_EQ(iso8601_utc(0), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(iso8601_utc(1'234'567'890'999'999'999LL), "2009-02-13T23:31:30.999Z");
  EXPECT_EQ(iso8601_utc(-1'000'000), "1969-12-31T23:59:59.999Z");
  // The formatted second is reused within a second and redone for another one, in either direction.
  EXPECT_EQ(iso8601_utc(1'234'567'890'000'000'000LL), "2009-02-13T23:31:30.000Z");
  EXPECT_EQ(iso8601_utc(1'234'567'890'500'000'000LL), "2009-02-13T23:31:30.500Z");
  EXPECT_EQ(iso8601_utc(1'234'567'891'001'000'000LL), "2009-02-13T23:31:31.001Z");
  EXPECT_EQ(iso8601_utc(1'234'567'890'042'000'000LL), "2009-02-13T23:31:30.042Z");
  std::string appended = "t=";
  append_iso8601_utc(appended, 86'400'000'000'000LL + 7'000'000);
  EXPECT_EQ(appended, "t=1970-01-02T00:00:00.007Z");
}

}  // namespace
}  // namespace imud::daemon
