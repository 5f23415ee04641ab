#include "imud/formats/euroc_csv.hpp"

#include "imud/formats/format_error.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace imud::formats {
namespace {

using imud::testing::TempDir;

// The first lines of EuRoC MH_01_easy/mav0/imu0/data.csv, as published (CR LF line ends).
constexpr const char* kEurocHead =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\r\n"
    "1403636579758555392,-0.099134701513277898,0.14032447186034408,0.02094395102393195,"
    "8.1476917083333333,-0.37592158333333331,-2.4026292499999999\r\n"
    "1403636579763555584,-0.099134701513277898,0.14032447186034408,0.021642082724729685,"
    "8.033280791666666,-0.40861041666666664,-2.4026292499999999\r\n";

TEST(EurocCsv, ReadsRealEurocLines) {
  TempDir dir;
  EurocCsvReader reader(dir.write("data.csv", kEurocHead));
  fusion::ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.timestamp_ns, 1403636579758555392);
  EXPECT_EQ(s.gyro_rad_s.x(), -0.099134701513277898);
  EXPECT_EQ(s.accel_m_s2->z(), -2.4026292499999999);
  EXPECT_FALSE(s.mag_uT.has_value());
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.timestamp_ns, 1403636579763555584);
  EXPECT_FALSE(reader.next(s));
}

TEST(EurocCsv, ReadsMagnetometerColumns) {
  TempDir dir;
  EurocCsvReader reader(dir.write("m.csv", "#h\n0,1,2,3,4,5,6,7,8,9\n3500000,0,0,0,0,0,9.8,10,20,-40\n"));
  fusion::ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(*s.mag_uT, Eigen::Vector3d(7, 8, 9));
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.timestamp_ns, 3'500'000);
  EXPECT_EQ(*s.mag_uT, Eigen::Vector3d(10, 20, -40));
  EXPECT_FALSE(reader.next(s));
  EXPECT_EQ(reader.cut_last_line(), 0u);
}

TEST(EurocCsv, ALastLineWithoutNewlineIsSkippedAsCutEvenWhenItParses) {
  // "9.8" cut to "9." by a full disk still parses, to a wrong value: the line is skipped either way,
  // also when bad lines are otherwise errors.
  TempDir dir;
  for (const char* last : {"3500000,0,0,0,0,0,9.", "3500000,0,0"}) {
    EurocCsvReader reader(dir.write("cut.csv", std::string("#h\n0,1,2,3,4,5,6\n") + last));
    fusion::ImuSample s;
    ASSERT_TRUE(reader.next(s));
    EXPECT_EQ(s.timestamp_ns, 0);
    EXPECT_FALSE(reader.next(s)) << last;
    EXPECT_EQ(reader.cut_last_line(), 3u);
    EXPECT_EQ(reader.skipped_lines(), 1u);
    EXPECT_EQ(reader.first_skip_reason(), "line 3: cut short (no final newline)");
  }
}

TEST(EurocCsv, TimestampsBeyondTwoToTheSixtyTwoNanosecondsAreMalformed) {
  TempDir dir;
  const std::string path = dir.write("t.csv", "4611686018427387904,0,0,0,0,0,9.8\n-9223372036854775808,0,0,0,0,0,9.8\n");
  EurocCsvReader reader(path);
  fusion::ImuSample s;
  ASSERT_TRUE(reader.next(s));  // 2^62 itself is valid
  EXPECT_EQ(s.timestamp_ns, 4611686018427387904);
  try {
    reader.next(s);
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("t.csv:2: timestamp [ns] = -9223372036854775808 is outside its valid range"),
              std::string::npos)
        << e.what();
  }
}

TEST(EurocCsv, WhatIsNotARegularFileIsRefusedWithoutReading) {
  try {
    EurocCsvReader reader("/dev/zero");
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: is a character device, not a regular file");
  }
  EXPECT_THROW(EurocCsvReader("/tmp"), FormatError);
}

TEST(EurocCsv, BadLineFailsWithItsLineNumber) {
  TempDir dir;
  const std::string path = dir.write("bad.csv", "#h\n0,1,2,3,4,5,6\n1,1,2,x,4,5,6\n");
  EurocCsvReader reader(path);
  fusion::ImuSample s;
  ASSERT_TRUE(reader.next(s));
  try {
    reader.next(s);
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: column 4 is not a number: 'x'"), std::string::npos)
        << e.what();
  }
}

TEST(EurocCsv, SkipModeCountsBadLines) {
  TempDir dir;
  EurocCsvReader reader(dir.write("skip.csv", "0,1,2,3,4,5,6\n1,2,3\nnot,a,line,,,,\n2,1,2,3,4,5,6\n"),
                        CsvReadOptions{.skip_bad_lines = true});
  fusion::ImuSample s;
  int good = 0;
  while (reader.next(s)) ++good;
  EXPECT_EQ(good, 2);
  EXPECT_EQ(reader.skipped_lines(), 2u);
  EXPECT_NE(reader.first_skip_reason().find("line 2"), std::string::npos);
}

TEST(EurocCsv, MissingFileIsAClearError) {
  EXPECT_THROW(EurocCsvReader("/nonexistent/imu.csv"), FormatError);
}

TEST(EurocCsv, WriterOutputReadsBackExactly) {
  TempDir dir;
  const std::string path = dir.file("out.csv");
  fusion::ImuSample a;
  a.timestamp_ns = 123456789012345;
  a.gyro_rad_s = {0.1, -0.2, 1.0 / 3.0};
  a.accel_m_s2 = Eigen::Vector3d(9.80665, 1e-300, -0.0);
  a.mag_uT = Eigen::Vector3d(20.5, -3, 44);
  fusion::ImuSample b = a;
  b.timestamp_ns += 2500000;
  b.mag_uT.reset();  // written as nan
  {
    EurocCsvWriter w(path, true);
    w.write(a);
    w.write(b);
  }
  EurocCsvReader r(path);
  fusion::ImuSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.timestamp_ns, a.timestamp_ns);
  EXPECT_EQ(s.gyro_rad_s, a.gyro_rad_s);
  EXPECT_EQ(*s.accel_m_s2, *a.accel_m_s2);
  EXPECT_EQ(*s.mag_uT, *a.mag_uT);
  ASSERT_TRUE(r.next(s));
  EXPECT_TRUE(std::isnan(s.mag_uT->x()));
  EXPECT_EQ(imud::testing::read_file(path).substr(0, 16), "#timestamp [ns],");
}

}  // namespace
}  // namespace imud::formats
