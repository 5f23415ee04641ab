#include "imud/fusion/axis_remap.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace imud::fusion {
namespace {

TEST(AxisRemap, ParsesSignedAxesAndAppliesThem) {
  const auto r = AxisRemap::parse("x,-z,y");
  ASSERT_TRUE(r.has_value());
  // body_x = sensor_x, body_y = -sensor_z, body_z = sensor_y, written out by hand.
  EXPECT_EQ(r->apply(Vec3(1, 2, 3)), Vec3(1, -3, 2));
  EXPECT_EQ(r->text(), "x,-z,y");
  const auto spaced = AxisRemap::parse(" +Y , -X , Z ");
  ASSERT_TRUE(spaced.has_value());
  EXPECT_EQ(spaced->apply(Vec3(1, 2, 3)), Vec3(2, -1, 3));
}

TEST(AxisRemap, IdentityForms) {
  for (const char* text : {"identity", "x,y,z", "+x,+y,+z", "IDENTITY"}) {
    const auto r = AxisRemap::parse(text);
    ASSERT_TRUE(r.has_value()) << text;
    EXPECT_TRUE(r->is_identity()) << text;
  }
  EXPECT_TRUE(AxisRemap{}.is_identity());
}

TEST(AxisRemap, RejectsMalformedRepeatedAndMirrored) {
  for (const char* text : {"", "x", "x,y", "x,y,z,", "x,y,w", "x,x,z", "x,y,-z", "-x,y,z", "y,x,z",
                           "x;y;z", "--x,y,z", "x,y,z x"}) {
    EXPECT_FALSE(AxisRemap::parse(text).has_value()) << text;
  }
}

TEST(AxisRemap, AllTwentyFourAreDistinctProperRotationsAndRoundTrip) {
  std::set<std::string> texts;
  for (const AxisRemap& r : AxisRemap::all()) {
    const Mat3 m = r.matrix();
    EXPECT_NEAR(m.determinant(), 1.0, 1e-15) << r.text();
    EXPECT_TRUE((m * m.transpose()).isApprox(Mat3::Identity())) << r.text();
    const auto back = AxisRemap::parse(r.text());
    ASSERT_TRUE(back.has_value()) << r.text();
    const Vec3 v(0.3, -1.7, 2.9);
    EXPECT_EQ(back->apply(v), r.apply(v));
    EXPECT_TRUE((m * v).isApprox(r.apply(v))) << r.text();
    texts.insert(r.text());
  }
  EXPECT_EQ(texts.size(), 24u);
  EXPECT_TRUE(AxisRemap::all()[0].is_identity());
}

// A remap is a rotation, so a gyro rate and an accelerometer reading rotate alike: the rotation
// between body and sensor frames is what the matrix says.
TEST(AxisRemap, RemappedRatePreservesRotationSense) {
  const auto r = AxisRemap::parse("y,z,x");
  ASSERT_TRUE(r.has_value());
  const Vec3 a(1, 0, 0), b(0, 1, 0);
  EXPECT_TRUE(r->apply(a).cross(r->apply(b)).isApprox(r->apply(a.cross(b))));
}

}  // namespace
}  // namespace imud::fusion
