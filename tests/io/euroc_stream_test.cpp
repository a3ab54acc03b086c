// EurocOpenOptions::stream: a dataset opened for streaming gives a run what the whole-file one
// does (frames, IMU samples, the ground truth the ATE association uses) and the same errors.
#include <gtest/gtest.h>

#include "eval/associate.hpp"
#include "fixture.hpp"
#include "io/euroc_dataset.hpp"

namespace dsvio::io {
namespace {

using test::FixtureSpec;
using test::writeFixtureDataset;

Expected<EurocDataset> openAs(const std::filesystem::path& root, bool stream,
                              bool lenient = false) {
  EurocOpenOptions o;
  o.stream = stream;
  o.lenient = lenient;
  return EurocDataset::open(root, o);
}

std::vector<ImuSample> pullAll(const StereoSequence& s) {
  std::vector<ImuSample> out;
  auto stream = s.openImu();
  EXPECT_TRUE(stream.isOk()) << stream.message();
  if (!stream) return out;
  for (;;) {
    ImuSample x;
    bool done = false;
    EXPECT_TRUE((*stream)->next(&x, &done).isOk());
    if (done) return out;
    out.push_back(x);
  }
}

void expectSameSamples(const std::vector<ImuSample>& a, const std::vector<ImuSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);
    EXPECT_EQ(a[i].w_radps, b[i].w_radps);
    EXPECT_EQ(a[i].a_mps2, b[i].a_mps2);
  }
}

TEST(EurocStream, GivesARunWhatTheWholeDatasetGives) {
  FixtureSpec spec;
  const auto root = writeFixtureDataset("stream_same", spec);
  auto whole = openAs(root, false);
  auto streamed = openAs(root, true);
  ASSERT_TRUE(whole.isOk()) << whole.message();
  ASSERT_TRUE(streamed.isOk()) << streamed.message();
  // Nothing held: the index is compact, IMU and ground truth are read again when pulled.
  EXPECT_TRUE(streamed->imu().empty());
  EXPECT_TRUE(streamed->groundTruth().empty());
  EXPECT_TRUE(streamed->frames().empty());
  ASSERT_EQ(streamed->size(), whole->size());
  for (size_t k = 0; k < whole->size(); ++k) {
    EXPECT_EQ(streamed->frameTime(k), whole->frameTime(k));
    auto a = whole->loadStereo(k);
    auto b = streamed->loadStereo(k);
    ASSERT_TRUE(a.isOk() && b.isOk());
    EXPECT_EQ(a->left.pixels, b->left.pixels);
    EXPECT_EQ(a->right.pixels, b->right.pixels);
  }
  EXPECT_FALSE(streamed->loadStereo(whole->size()).isOk());
  ASSERT_EQ(whole->imu().size(), static_cast<size_t>((250 + 200) / 5 + 1));
  expectSameSamples(pullAll(*streamed), whole->imu());
  expectSameSamples(pullAll(*whole), whole->imu());  // the default stream walks imu()
  EXPECT_TRUE(streamed->hasGroundTruth());
  EXPECT_EQ(streamed->groundTruthRows(), whole->groundTruth().size());
  EXPECT_EQ(streamed->groundTruthForm(), whole->groundTruthForm());
  EXPECT_EQ(streamed->warnings(), whole->warnings());
}

TEST(EurocStream, GroundTruthPosesAssociateAsAllOfThem) {
  FixtureSpec spec;
  spec.imu_period_ns = 5'000'000;
  const auto root = writeFixtureDataset("stream_gt", spec);
  auto whole = openAs(root, false);
  auto streamed = openAs(root, true);
  ASSERT_TRUE(whole.isOk() && streamed.isOk());
  const std::vector<GroundTruthState>& gt = whole->groundTruth();
  ASSERT_GT(gt.size(), 20u);
  // Estimate stamps: before the span, on rows, between rows, after the span.
  std::vector<StampedPose> estimate;
  for (TimeNs t = gt.front().t_ns - 7'000'000; t < gt.back().t_ns + 9'000'000; t += 13'000'000) {
    estimate.push_back({t, Pose{}});
  }
  estimate.push_back({gt.back().t_ns + 20'000'000, Pose{}});
  std::vector<TimeNs> stamps;
  for (const StampedPose& p : estimate) stamps.push_back(p.t_ns);
  auto all = whole->groundTruthPoses(stamps);
  auto picked = streamed->groundTruthPoses(stamps);
  ASSERT_TRUE(all.isOk() && picked.isOk());
  EXPECT_EQ(all->size(), gt.size());
  EXPECT_LT(picked->size(), 2 * estimate.size() + 2);
  EXPECT_LT(picked->size(), gt.size());
  EXPECT_EQ(picked->front().t_ns, gt.front().t_ns);
  EXPECT_EQ(picked->back().t_ns, gt.back().t_ns);
  for (TimeNs tol : {TimeNs{0}, TimeNs{3'000'000}, TimeNs{5'000'000}}) {
    eval::AssociationOptions opt;
    opt.tolerance_ns = tol;
    auto a = eval::associate(estimate, *all, opt);
    auto b = eval::associate(estimate, *picked, opt);
    ASSERT_EQ(a.isOk(), b.isOk());
    if (!a) continue;
    ASSERT_EQ(a->size(), b->size()) << "tolerance " << tol;
    for (size_t i = 0; i < a->size(); ++i) {
      EXPECT_EQ((*a)[i].t_ns, (*b)[i].t_ns);
      EXPECT_EQ((*a)[i].groundtruth.p_IinG, (*b)[i].groundtruth.p_IinG);
      EXPECT_EQ((*a)[i].groundtruth.q_ItoG.coeffs(), (*b)[i].groundtruth.q_ItoG.coeffs());
    }
  }
}

TEST(EurocStream, BadRowsFailAtOpenNamingFileAndLine) {
  const TimeNs t3 = FixtureSpec{}.t0_ns - FixtureSpec{}.imu_lead_ns + 3 * 5'000'000;
  const std::string rows[] = {std::to_string(t3 - 10'000'000) + ",0,0,0,0,0,0",
                              std::to_string(t3) + ",0,0,0,nan,0,0",
                              std::to_string(t3) + ",0,0,0,0,0"};
  int k = 0;
  for (const std::string& row : rows) {
    const auto root = writeFixtureDataset("stream_bad_imu" + std::to_string(k++));
    const auto csv = root / "mav0" / "imu0" / "data.csv";
    test::replaceLine(csv, 5, row);
    auto whole = openAs(root, false);
    auto streamed = openAs(root, true);
    ASSERT_FALSE(whole.isOk());
    ASSERT_FALSE(streamed.isOk());
    EXPECT_EQ(streamed.message(), whole.message());
    EXPECT_EQ(streamed.message().rfind(csv.string() + ":5: ", 0), 0u) << streamed.message();
    EXPECT_TRUE(test::isOneLine(streamed.message()));
  }
  // Ground truth: a non-unit quaternion on line 4.
  const auto root = writeFixtureDataset("stream_bad_gt");
  const auto gt_csv = root / "mav0" / "state_groundtruth_estimate0" / "data.csv";
  test::replaceLine(gt_csv, 4, std::to_string(t3) + ",0,0,0,2,0,0,0");
  auto streamed = openAs(root, true);
  ASSERT_FALSE(streamed.isOk());
  EXPECT_EQ(streamed.message(), openAs(root, false).message());
  EXPECT_EQ(streamed.message().rfind(gt_csv.string() + ":4: ", 0), 0u) << streamed.message();
}

TEST(EurocStream, LenientKeepsTheSameRowsAndWarnings) {
  const TimeNs t3 = FixtureSpec{}.t0_ns - FixtureSpec{}.imu_lead_ns + 3 * 5'000'000;
  const auto root = writeFixtureDataset("stream_lenient");
  const auto csv = root / "mav0" / "imu0" / "data.csv";
  test::replaceLine(csv, 5, std::to_string(t3) + ",0,0,0,nan,0,0");
  test::replaceLine(csv, 8, std::to_string(t3) + ",0,0,0,0,0,0");  // not after the previous
  std::string text = test::readText(csv);
  text.resize(text.size() - 25);  // cut inside the last row (3 of its 7 columns left)
  test::writeText(csv, text);
  auto whole = openAs(root, false, true);
  auto streamed = openAs(root, true, true);
  ASSERT_TRUE(whole.isOk()) << whole.message();
  ASSERT_TRUE(streamed.isOk()) << streamed.message();
  EXPECT_EQ(streamed->warnings(), whole->warnings());
  ASSERT_EQ(whole->warnings().size(), 2u);  // truncated last row; rows kept
  const std::vector<ImuSample> pulled = pullAll(*streamed);
  ASSERT_EQ(pulled.size(), whole->imu().size());
  for (size_t i = 0; i < pulled.size(); ++i) EXPECT_EQ(pulled[i].t_ns, whole->imu()[i].t_ns);
}

}  // namespace
}  // namespace dsvio::io
