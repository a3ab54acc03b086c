#include "frontend/right_camera_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

namespace dsvio::frontend {
namespace {

// A textured image whose pattern shifts with `phase` (a new frame of a live camera).
ImageU8 texture(int phase) {
  ImageU8 image;
  image.width = 64;
  image.height = 48;
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      image.pixels[static_cast<std::size_t>(y) * image.width + x] =
          static_cast<std::uint8_t>((x * 37 + y * 11 + phase * 5) % 251);
    }
  }
  return image;
}

TEST(RightCameraCheck, FrozenOnlyWhileTheLeftImageMoves) {
  RightCameraCheck check;
  const ImageU8 right = texture(100);
  EXPECT_EQ(check.check(texture(0), right), RightImageState::kUsable);
  EXPECT_EQ(check.check(texture(1), right), RightImageState::kFrozen);
  EXPECT_EQ(check.check(texture(2), right), RightImageState::kFrozen);
  // Both images repeated (a paused stream, a replayed frame): not the right camera's fault.
  EXPECT_EQ(check.check(texture(2), right), RightImageState::kUsable);
  EXPECT_EQ(check.check(texture(3), texture(101)), RightImageState::kUsable);
}

TEST(RightCameraCheck, ALastPixelChangeIsAChange) {
  RightCameraCheck check;
  ImageU8 right = texture(7);
  EXPECT_EQ(check.check(texture(0), right), RightImageState::kUsable);
  right.pixels.back() ^= 1;
  EXPECT_EQ(check.check(texture(1), right), RightImageState::kUsable);
}

TEST(RightCameraCheck, AbsentAndUniformImages) {
  RightCameraCheck check;
  EXPECT_EQ(check.check(texture(0), ImageU8{}), RightImageState::kAbsent);
  ImageU8 black = texture(0);
  std::fill(black.pixels.begin(), black.pixels.end(), std::uint8_t{3});
  EXPECT_EQ(check.check(texture(1), black), RightImageState::kUniform);
  // The same black image again while the left moves is frozen too: frozen is checked first.
  EXPECT_EQ(check.check(texture(2), black), RightImageState::kFrozen);
  // After an absent frame there is no previous pair to compare with.
  EXPECT_EQ(check.check(texture(3), ImageU8{}), RightImageState::kAbsent);
  EXPECT_EQ(check.check(texture(4), texture(50)), RightImageState::kUsable);
}

}  // namespace
}  // namespace dsvio::frontend
