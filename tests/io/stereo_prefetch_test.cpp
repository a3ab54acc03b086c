// io::StereoPrefetcher: frames come out in order with exactly what loadStereo gives (errors
// included), for every read-ahead depth, and the prefetcher can be dropped before the end.
#include "io/stereo_prefetch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <string>

namespace dsvio::io {
namespace {

// Frame k is a 16x8 image whose pixels depend on k; every 5th frame fails to "decode".
class FakeSequence : public StereoSequence {
 public:
  explicit FakeSequence(std::size_t n) : n_(n) {}
  std::string sourceName() const override { return "fake"; }
  const StereoRigCalibration& calibration() const override { return rig_; }
  const std::string& calibrationSource() const override { return source_; }
  std::size_t size() const override { return n_; }
  TimeNs frameTime(std::size_t k) const override { return static_cast<TimeNs>(k) * 50'000'000; }
  Expected<StereoImages> loadStereo(std::size_t k) const override {
    loads_.fetch_add(1);
    if (k % 5 == 3) return makeError("frame" + std::to_string(k) + ".png", "cannot decode image");
    StereoImages s;
    s.t_ns = frameTime(k);
    for (ImageU8* im : {&s.left, &s.right}) {
      im->width = 16;
      im->height = 8;
      im->pixels.resize(128);
      for (std::size_t i = 0; i < im->pixels.size(); ++i) {
        im->pixels[i] = static_cast<std::uint8_t>(k * 31 + i * (im == &s.left ? 7 : 3));
      }
    }
    return s;
  }
  const std::vector<ImuSample>& imu() const override { return imu_; }
  const std::vector<GroundTruthState>& groundTruth() const override { return gt_; }
  int loads() const { return loads_.load(); }

 private:
  std::size_t n_;
  StereoRigCalibration rig_;
  std::string source_ = "none";
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthState> gt_;
  mutable std::atomic<int> loads_{0};
};

TEST(StereoPrefetch, EveryDepthGivesWhatLoadStereoGivesInOrder) {
  const FakeSequence seq(23);
  for (std::size_t depth : {0u, 1u, 2u, 7u, 40u}) {
    StereoPrefetcher prefetcher(seq, depth);
    for (std::size_t k = 0; k < seq.size(); ++k) {
      const PrefetchedFrame f = prefetcher.take();
      const auto direct = seq.loadStereo(k);
      ASSERT_EQ(f.images.isOk(), direct.isOk()) << "depth " << depth << " frame " << k;
      if (!direct) {
        EXPECT_EQ(f.images.message(), direct.message());
        continue;
      }
      EXPECT_EQ(f.images->t_ns, direct->t_ns);
      EXPECT_EQ(f.images->left.pixels, direct->left.pixels) << "depth " << depth << " frame " << k;
      EXPECT_EQ(f.images->right.pixels, direct->right.pixels);
      EXPECT_GE(f.decode_ms, 0.0);
      EXPECT_GE(f.wait_ms, 0.0);
    }
    EXPECT_FALSE(prefetcher.take().images.isOk());  // past the end: an error, not a hang
  }
}

TEST(StereoPrefetch, ReadAheadIsBoundedAndStopsWhenDropped) {
  const FakeSequence seq(1000);
  {
    StereoPrefetcher prefetcher(seq, 3);
    ASSERT_TRUE(prefetcher.take().images.isOk());
  }  // destroyed with frames pending: joins without decoding the rest
  // Frame 0 taken, at most 3 waiting and one being decoded when the worker saw the stop.
  EXPECT_LE(seq.loads(), 1 + 3 + 1);
  const FakeSequence empty(0);
  StereoPrefetcher none(empty, 2);
  EXPECT_FALSE(none.take().images.isOk());
}

}  // namespace
}  // namespace dsvio::io
