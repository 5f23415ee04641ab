#include "imud/formats/tum_trajectory.hpp"

#include "imud/formats/format_error.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

namespace imud::formats {
namespace {

using imud::testing::TempDir;

TEST(Tum, ReadsBroadStyleLinesWithNan) {
  TempDir dir;
  const std::string path = dir.write("t.tum",
                                     "# BROAD optical reference\n"
                                     "0.000000000 0.09 -0.56 1.22 nan nan nan nan\n"
                                     "0.003500000  0.1\t0.2 0.3 0.0 0.0 0.70710678118654757 0.70710678118654757\n");
  const auto poses = read_tum_file(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_FALSE(poses[0].has_orientation());
  EXPECT_EQ(poses[1].timestamp_ns, 3'500'000);
  EXPECT_TRUE(poses[1].has_orientation());
  // File order is qx qy qz qw: this line is 90° about z.
  EXPECT_EQ(poses[1].q_world_body.w(), 0.70710678118654757);
  EXPECT_EQ(poses[1].q_world_body.z(), 0.70710678118654757);
  EXPECT_EQ(poses[1].q_world_body.x(), 0.0);
}

TEST(Tum, ALastLineWithoutNewlineIsSkippedAndReported) {
  TempDir dir;
  std::size_t cut = 99;
  const auto poses = read_tum_file(dir.write("cut.tum", "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n2 0 0 0 0"), &cut);
  EXPECT_EQ(poses.size(), 2u);
  EXPECT_EQ(cut, 3u);
  EXPECT_EQ(read_tum_file(dir.write("whole.tum", "0 0 0 0 0 0 0 1\n"), &cut).size(), 1u);
  EXPECT_EQ(cut, 0u);
}

TEST(Tum, MalformedLineNamesTheLine) {
  TempDir dir;
  const std::string path = dir.write("bad.tum", "0 0 0 0 0 0 0 1\n1 0 0 0 0 0 1\n");
  try {
    read_tum_file(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.line(), 2u);
  }
}

TEST(Tum, WriterRoundTripsTimestampsAndQuaternionOrder) {
  TempDir dir;
  const std::string path = dir.file("w.tum");
  TumPose p;
  p.timestamp_ns = 1'403'636'579'758'555'392;
  p.position_m = {1.5, -2.0, 0.25};
  p.q_world_body = fusion::Quat(0.5, -0.5, 0.5, 0.5);
  {
    TumWriter w(path, "estimate of test\nsecond line");
    w.write(p);
  }
  const std::string text = imud::testing::read_file(path);
  EXPECT_EQ(text, "# estimate of test\n# second line\n1403636579.758555392 1.5 -2 0.25 -0.5 0.5 0.5 0.5\n");
  const auto back = read_tum_file(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].timestamp_ns, p.timestamp_ns);
  EXPECT_EQ(back[0].q_world_body.coeffs(), p.q_world_body.coeffs());
}

TEST(Tum, NineDecimalPrecisionKeepsTimeExact) {
  TempDir dir;
  const std::string path = dir.file("n.tum");
  TumPose p;
  p.timestamp_ns = 1'403'636'579'758'555'392;
  p.q_world_body = fusion::Quat(0.70710678118654757, 0.0, 0.0, -0.70710678118654757);
  {
    TumWriter w(path, {}, TumPrecision::nine_decimals);
    w.write(p);
    EXPECT_TRUE(w.flush());
  }
  EXPECT_EQ(imud::testing::read_file(path),
            "1403636579.758555392 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 "
            "-0.707106781 0.707106781\n");
  EXPECT_EQ(read_tum_file(path)[0].timestamp_ns, p.timestamp_ns);
}

}  // namespace
}  // namespace imud::formats
