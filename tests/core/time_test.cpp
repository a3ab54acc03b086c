#include "core/time.hpp"

#include <gtest/gtest.h>

namespace dsvio {
namespace {

TEST(Time, ParsesEpochSecondsWithoutLosingNanoseconds) {
  EXPECT_EQ(parseSecondsToNs("1403636580.838555392"), 1403636580838555392LL);
  EXPECT_EQ(parseSecondsToNs("1403636580.83856"), 1403636580838560000LL);
  EXPECT_EQ(parseSecondsToNs("1521753105.031429052352905"), 1521753105031429052LL);
  EXPECT_EQ(parseSecondsToNs("1.0000000005"), 1000000001LL);  // rounds half up
  EXPECT_EQ(parseSecondsToNs("-2.5"), -2500000000LL);
  EXPECT_EQ(parseSecondsToNs("42"), 42000000000LL);
  EXPECT_EQ(parseSecondsToNs(".5"), 500000000LL);
  EXPECT_EQ(parseSecondsToNs("1.5e-3"), 1500000LL);
}

TEST(Time, RejectsMalformedText) {
  for (const char* bad : {"", "abc", "1.2.3", "nan", "inf", "1e30", ".", "-", "12a"}) {
    EXPECT_FALSE(parseSecondsToNs(bad).has_value()) << bad;
  }
}

TEST(Time, FormatIsExactAndRoundTrips) {
  EXPECT_EQ(formatNsAsSeconds(1403636580838555392LL), "1403636580.838555392");
  EXPECT_EQ(formatNsAsSeconds(5), "0.000000005");
  EXPECT_EQ(formatNsAsSeconds(-1500000000LL), "-1.500000000");
  for (TimeNs t : {0LL, 1LL, 999999999LL, 1413393213480760000LL}) {
    EXPECT_EQ(parseSecondsToNs(formatNsAsSeconds(t)), t);
  }
}

}  // namespace
}  // namespace dsvio
