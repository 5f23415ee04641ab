#include "imud/formats/time_ranges.hpp"

#include "imud/formats/format_error.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

namespace imud::formats {
namespace {

using imud::testing::TempDir;

TEST(TimeRanges, ReadsBroadMovementRanges) {
  TempDir dir;
  // BROAD's header line, a range, a comment, a blank line and a one-instant range.
  const auto ranges = read_time_ranges(
      dir.write("m.csv", "#start [ns],end [ns]\n26505500000,144161500000\n# pause\n\n5,5\n"));
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].start_ns, 26'505'500'000);
  EXPECT_EQ(ranges[0].end_ns, 144'161'500'000);
  EXPECT_EQ(ranges[1].start_ns, 5);
  EXPECT_EQ(ranges[1].end_ns, 5);
}

TEST(TimeRanges, AnEndBeforeItsStartOrAMissingFieldNamesTheLine) {
  TempDir dir;
  for (const char* text : {"1,2\n3,2\n", "1,2\n3\n", "1,2\n3,x\n"}) {
    try {
      read_time_ranges(dir.write("bad.csv", text));
      FAIL() << text;
    } catch (const FormatError& e) {
      EXPECT_EQ(e.line(), 2u) << text;
      EXPECT_NE(std::string(e.what()).find("expected 'start_ns,end_ns' with start <= end"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace imud::formats
