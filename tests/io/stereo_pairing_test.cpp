#include "io/stereo_pairing.hpp"

#include <gtest/gtest.h>

namespace dsvio::io {
namespace {

TEST(StereoPairing, PairsEqualStampsKeepsLeftOnlyFramesAndDropsRightOnlyImages) {
  // left: 10 20 30 50; right: 10 25 30 40 50 -> frames 10 (0,0), 20 (1,-), 30 (2,2), 50 (3,4)
  const StereoPairing p = pairByStamp({10, 20, 30, 50}, {10, 25, 30, 40, 50});
  ASSERT_EQ(p.frames.size(), 4u);
  const std::size_t kAbsent = StereoPairing::kAbsent;
  const std::size_t expected[4][3] = {{10, 0, 0}, {20, 1, kAbsent}, {30, 2, 2}, {50, 3, 4}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(p.frames[k].t_ns, static_cast<TimeNs>(expected[k][0])) << k;
    EXPECT_EQ(p.frames[k].left, expected[k][1]) << k;
    EXPECT_EQ(p.frames[k].right, expected[k][2]) << k;
  }
  EXPECT_EQ(p.left_only, (std::vector<std::size_t>{1}));
  EXPECT_EQ(p.right_only, (std::vector<std::size_t>{1, 3}));
}

TEST(StereoPairing, EitherStreamEmpty) {
  const StereoPairing no_right = pairByStamp({5, 6}, {});
  ASSERT_EQ(no_right.frames.size(), 2u);
  EXPECT_EQ(no_right.frames[1].right, StereoPairing::kAbsent);
  EXPECT_EQ(no_right.left_only.size(), 2u);
  const StereoPairing no_left = pairByStamp({}, {5, 6});
  EXPECT_TRUE(no_left.frames.empty());
  EXPECT_EQ(no_left.right_only.size(), 2u);
}

TEST(StereoPairing, WarningNamesPlaceCountAndFirstStamp) {
  EXPECT_EQ(unpairedImagesWarning("bag.mcap: /cam0", 3, 1500000000, "cam1", "run on cam0 alone"),
            "bag.mcap: /cam0: 3 image(s) have no cam1 image with the same stamp and are run on "
            "cam0 alone (first at 1.500000000 s)");
}

}  // namespace
}  // namespace dsvio::io
