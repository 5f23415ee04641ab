// replay:FILE?offline=1 through the real imud: the recorded estimates (--record's estimate.tum) are
// the smoothed ones `imuctl fuse --offline` writes for the same file, sample for sample, and not the
// online tracker's. And the option's refusals.

#include "imud_process.hpp"

#include "imud/formats/tum_trajectory.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <cmath>

namespace imud::e2e {
namespace {

double max_quaternion_difference(const std::vector<formats::TumPose>& a, const std::vector<formats::TumPose>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    d = std::max(d, (a[k].q_world_body.coeffs() - b[k].q_world_body.coeffs()).cwiseAbs().maxCoeff());
  return d;
}

TEST(OfflineReplayE2e, PublishesTheSmoothedEstimates) {
  ScratchDir dir("offline_replay");
  write_motion_csv(dir.file("motion.csv"), 3000, 1000.0);
  const auto fuse = [&](const std::vector<std::string>& extra, const std::string& out) {
    std::vector<std::string> args{"fuse", dir.file("motion.csv"), "--out", dir.file(out)};
    args.insert(args.end(), extra.begin(), extra.end());
    ImudProcess p(imuctl_binary(), args, dir.file(out + ".log"));
    return p.wait_exit(60s);
  };
  ASSERT_EQ(fuse({"--offline"}, "offline.tum"), 0) << read_text(dir.file("offline.tum.log"));
  ASSERT_EQ(fuse({}, "online.tum"), 0) << read_text(dir.file("online.tum.log"));

  {
    ImudProcess imud({"--device", "replay:" + dir.file("motion.csv") + "?speed=max&offline=1", "--record",
                      dir.file("rec"), "--listen", "127.0.0.1:0"},
                     dir.file("imud.log"));
    ASSERT_TRUE(imud.wait_for_log("end of data")) << imud.log();
    EXPECT_NE(imud.log().find("offline: 3000 samples read and smoothed"), std::string::npos) << imud.log();
    imud.signal(SIGTERM);
    EXPECT_EQ(imud.wait_exit(), 0);
  }
  const auto recorded = formats::read_tum_file((only_device_dir(dir.file("rec")) / "estimate.tum").string());
  const auto offline = formats::read_tum_file(dir.file("offline.tum"));
  const auto online = formats::read_tum_file(dir.file("online.tum"));
  ASSERT_EQ(recorded.size(), offline.size());
  ASSERT_EQ(online.size(), offline.size());
  // Both written with at least nine decimals.
  EXPECT_LT(max_quaternion_difference(recorded, offline), 1e-8);
  // The online estimates differ (so the comparison above can tell the two apart).
  EXPECT_GT(max_quaternion_difference(recorded, online), 1e-5);
}

TEST(OfflineReplayE2e, Refusals) {
  ScratchDir dir("offline_refusals");
  write_motion_csv(dir.file("motion.csv"), 100, 1000.0);
  ImudProcess bad({"--device", "replay:" + dir.file("motion.csv") + "?offline=2", "--listen", "127.0.0.1:0"},
                  dir.file("bad.log"));
  const auto code = bad.wait_exit(30s);
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(bad.log().find("offline must be 0 or 1"), std::string::npos) << bad.log();

  ImudProcess init(imuctl_binary(),
                   {"fuse", dir.file("motion.csv"), "--out", dir.file("x.tum"), "--offline", "--init", "1,0,0,0"},
                   dir.file("init.log"));
  EXPECT_EQ(init.wait_exit(30s), 2);
  EXPECT_NE(read_text(dir.file("init.log")).find("--init does not apply to --offline"), std::string::npos);
}

}  // namespace
}  // namespace imud::e2e
