// The dataset filter on a 4 s rendered sequence (80 stereo frames, 200 Hz IMU): each fault changes
// exactly the files and rows it names (read back with the io layer), the input stays untouched
// (untouched files are hard links), the report's counts match closed forms, and the same seed
// gives the same bytes.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "faults/faults_filter.hpp"
#include "io/csv.hpp"
#include "io/euroc_dataset.hpp"
#include "io/image_file.hpp"
#include "robustness/robustness_shared.hpp"

namespace dsvio::test {
namespace {

constexpr TimeNs kFramePeriodNs = 50'000'000;  // 20 Hz

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class FaultFilter : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string failure;
    input_ = smallSequence(&failure);
    ASSERT_TRUE(failure.empty()) << failure;
    auto ds = io::EurocDataset::open(input_);
    ASSERT_TRUE(ds.isOk()) << ds.message();
    frames_in_ = ds->size();
    imu_in_ = ds->imu().size();
    t0_ = ds->frames().front().t_ns;
    ASSERT_EQ(frames_in_, 80u);
  }

  // Corrupts the small sequence into a fresh folder and returns the report.
  faults::CorruptionReport corrupt(const std::string& name, const std::string& spec,
                                   std::uint64_t seed = 0) {
    out_ = scratchDir("faults_" + name) / "out";
    auto specs = faults::parseFaultSpec(spec);
    EXPECT_TRUE(specs.isOk()) << specs.message();
    faults::CorruptOptions o;
    o.input = input_;
    o.output = out_;
    o.faults = *specs;
    o.seed = seed;
    auto r = faults::corruptDataset(o);
    EXPECT_TRUE(r.isOk()) << r.message();
    EXPECT_FALSE(fs::exists(out_.string() + ".partial"));
    return r.isOk() ? *r : faults::CorruptionReport{};
  }

  io::EurocDataset openOut() {
    auto ds = io::EurocDataset::open(out_);
    EXPECT_TRUE(ds.isOk()) << ds.message();
    return std::move(*ds);
  }

  fs::path input_, out_;
  std::size_t frames_in_ = 0, imu_in_ = 0;
  TimeNs t0_ = 0;
};

TEST_F(FaultFilter, DroppedFramesSingleAndOneSecondBurst) {
  const auto r = corrupt("drop", "drop_frames@0.5,drop_frames@1:1");
  ASSERT_EQ(r.faults.size(), 2u);
  EXPECT_EQ(r.faults[0].count, 1u);
  EXPECT_EQ(r.faults[0].stamps_ns.front(), t0_ + 10 * kFramePeriodNs);
  EXPECT_EQ(r.faults[1].count, 20u);  // 1 s at 20 Hz
  EXPECT_EQ(r.expected.frames_removed, 21u);
  const auto ds = openOut();
  EXPECT_EQ(ds.size(), frames_in_ - 21);
  EXPECT_EQ(ds.cam0Count(), frames_in_ - 21);
  EXPECT_EQ(ds.cam1Count(), frames_in_ - 21);
  EXPECT_EQ(ds.imu().size(), imu_in_);
  for (const io::StereoFrame& f : ds.frames()) {
    EXPECT_FALSE(f.t_ns >= t0_ + 20 * kFramePeriodNs && f.t_ns < t0_ + 40 * kFramePeriodNs);
  }
  // The input is unchanged (hard links are never written through).
  const auto in = io::EurocDataset::open(input_);
  ASSERT_TRUE(in.isOk());
  EXPECT_EQ(in->size(), frames_in_);
  EXPECT_TRUE(in->loadStereo(10).isOk());
}

TEST_F(FaultFilter, MissingRightImageRowOrFile) {
  const auto r = corrupt("right", "drop_right@1:0.1");
  EXPECT_EQ(r.faults[0].count, 2u);
  EXPECT_EQ(r.expected.cam0_only, 2u);
  const auto ds = openOut();
  EXPECT_EQ(ds.size(), frames_in_);  // the left-only frames are kept, cam1 absent
  EXPECT_EQ(ds.cam0OnlyCount(), 2u);
  EXPECT_FALSE(ds.warnings().empty());

  const auto f = corrupt("right_file", "drop_right@1=file");
  EXPECT_EQ(f.expected.missing_image_files, 1u);
  const auto file =
      out_ / "mav0" / "cam1" / "data" / (std::to_string(t0_ + 20 * kFramePeriodNs) + ".png");
  EXPECT_FALSE(fs::exists(file)) << file;
  const auto table = io::readCsv(out_ / "mav0" / "cam1" / "data.csv");
  ASSERT_TRUE(table.isOk());
  EXPECT_EQ(table->rows.size(), frames_in_);  // the row stays
}

TEST_F(FaultFilter, ImuGapRemovesTheRowsInsideSoSamplesEndUpDurationApart) {
  const auto r = corrupt("gap", "imu_gap@1:0.05,imu_gap@2:0.5");
  EXPECT_EQ(r.faults[0].count, 9u);   // 0.05 s / 5 ms - 1
  EXPECT_EQ(r.faults[1].count, 99u);  // 0.5 s / 5 ms - 1
  const auto ds = openOut();
  ASSERT_EQ(ds.imu().size(), imu_in_ - 108);
  TimeNs max_gap = 0, at = 0;
  for (std::size_t i = 1; i < ds.imu().size(); ++i) {
    const TimeNs gap = ds.imu()[i].t_ns - ds.imu()[i - 1].t_ns;
    if (gap > max_gap) max_gap = gap, at = ds.imu()[i - 1].t_ns;
  }
  EXPECT_EQ(max_gap, 500'000'000);
  EXPECT_EQ(at, t0_ + 2'000'000'000);
  EXPECT_EQ(ds.size(), frames_in_);
}

TEST_F(FaultFilter, NanInfDuplicateAndSwappedImuRows) {
  const auto r = corrupt("imu_rows", "nan_imu@1:0.02,inf_imu@1.5,imu_dup@2:0.01,imu_swap@3:0.02");
  EXPECT_EQ(r.faults[0].count, 4u);
  EXPECT_EQ(r.faults[1].count, 1u);
  EXPECT_EQ(r.faults[2].count, 2u);
  EXPECT_EQ(r.faults[3].count, 2u);  // pairs (3.000, 3.005), (3.010, 3.015)
  EXPECT_EQ(r.expected.imu_non_finite, 5u);
  EXPECT_EQ(r.expected.imu_out_of_order, 4u);
  EXPECT_EQ(r.expected.imu_rows, imu_in_ + 2);
  // Read the raw rows: the io reader itself refuses such a file.
  const auto table = io::readCsv(out_ / "mav0" / "imu0" / "data.csv");
  ASSERT_TRUE(table.isOk());
  ASSERT_EQ(table->rows.size(), imu_in_ + 2);
  std::size_t non_finite = 0, not_after = 0;
  long long previous = 0;
  for (const io::CsvRow& row : table->rows) {
    long long t = 0;
    ASSERT_TRUE(io::parseInt64(row.fields[0], &t));
    const auto bad = std::count_if(row.fields.begin() + 1, row.fields.end(), [](const auto& s) {
      return s == "nan" || s == "inf" || s == "-inf";
    });
    EXPECT_LE(bad, 1);
    non_finite += static_cast<std::size_t>(bad);
    if (bad == 0 && t <= previous) ++not_after;
    if (bad == 0 && t > previous) previous = t;
  }
  EXPECT_EQ(non_finite, 5u);
  EXPECT_EQ(not_after, 4u);
}

TEST_F(FaultFilter, BlackSaturatedAndBrightnessImages) {
  const auto r = corrupt("pixels", "black@1,saturate@1.5:0.1,brightness@3=0.5");
  EXPECT_EQ(r.expected.frames_black, 1u);
  EXPECT_EQ(r.expected.frames_saturated, 2u);
  EXPECT_EQ(r.expected.frames_brightness, 20u);  // 3 s to the end (4 s)
  const auto ds = openOut();
  const auto in = io::EurocDataset::open(input_);
  ASSERT_TRUE(in.isOk());
  const auto all = [](const ImageU8& im, int v) {
    return std::all_of(im.pixels.begin(), im.pixels.end(), [v](std::uint8_t p) { return p == v; });
  };
  const auto black = ds.loadStereo(20);
  ASSERT_TRUE(black.isOk()) << black.message();
  EXPECT_TRUE(all(black->left, 0) && all(black->right, 0));
  const auto sat = ds.loadStereo(31);
  ASSERT_TRUE(sat.isOk());
  EXPECT_TRUE(all(sat->left, 255) && all(sat->right, 255));
  const auto dim = ds.loadStereo(70), orig = in->loadStereo(70);
  ASSERT_TRUE(dim.isOk() && orig.isOk());
  for (std::size_t i = 0; i < dim->left.pixels.size(); i += 97) {
    EXPECT_NEAR(dim->left.pixels[i], orig->left.pixels[i] * 0.5, 0.5 + 1e-9);
  }
  const auto before = ds.loadStereo(59), before_orig = in->loadStereo(59);
  EXPECT_EQ(before->left.pixels, before_orig->left.pixels);
}

TEST_F(FaultFilter, TruncatedAndCorruptPngFailToDecodeNamingTheFile) {
  const auto r = corrupt("png", "truncate_png@1,corrupt_png@2:0.1", 7);
  EXPECT_EQ(r.expected.frames_undecodable, 3u);
  const auto ds = openOut();
  ASSERT_EQ(ds.size(), frames_in_);
  std::size_t failed = 0;
  for (std::size_t k = 0; k < ds.size(); ++k) {
    const auto images = ds.loadStereo(k);
    if (images.isOk()) continue;
    ++failed;
    EXPECT_NE(images.message().find(".png"), std::string::npos) << images.message();
    EXPECT_TRUE(k == 20 || k == 40 || k == 41) << k;
  }
  EXPECT_EQ(failed, 3u);
}

TEST_F(FaultFilter, JitterMovesBothStampsWithinTheAmplitude) {
  const auto r = corrupt("jitter", "jitter@0:4=2", 3);
  EXPECT_EQ(r.expected.frames_jittered, frames_in_);
  const auto ds = openOut();
  const auto in = io::EurocDataset::open(input_);
  ASSERT_EQ(ds.size(), frames_in_);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < ds.size(); ++k) {
    const TimeNs d = ds.frames()[k].t_ns - in->frames()[k].t_ns;
    EXPECT_LE(std::abs(d), 2'000'000);
    moved += d != 0;
  }
  EXPECT_GT(moved, frames_in_ - 2);
}

TEST_F(FaultFilter, TruncatedCsvEndsInsideTheRowAtStart) {
  const auto r = corrupt("csv", "truncate_csv@2");
  EXPECT_EQ(r.expected.truncated_csv, "imu0/data.csv");
  const std::string text = slurp(out_ / "mav0" / "imu0" / "data.csv");
  ASSERT_FALSE(text.empty());
  EXPECT_NE(text.back(), '\n');
  const auto last_line = text.substr(text.rfind('\n') + 1);
  EXPECT_EQ(last_line.rfind(std::to_string(t0_ + 2'000'000'000).substr(0, 5), 0), 0u) << last_line;
  const auto in = io::EurocDataset::open(input_);
  ASSERT_TRUE(in.isOk());
  const auto kept = std::count_if(in->imu().begin(), in->imu().end(),
                                  [&](const ImuSample& s) { return s.t_ns < t0_ + 2'000'000'000; });
  EXPECT_EQ(r.expected.imu_rows, static_cast<std::size_t>(kept));
  EXPECT_EQ(r.faults[0].count, imu_in_ - static_cast<std::size_t>(kept));
}

TEST_F(FaultFilter, SameSeedSameBytesOtherSeedOtherColumns) {
  const std::string spec = "nan_imu@1:0.2,corrupt_png@2,jitter@0:1";
  corrupt("seed_a", spec, 11);
  const fs::path a = out_;
  corrupt("seed_b", spec, 11);
  const fs::path b = out_;
  corrupt("seed_c", spec, 12);
  const fs::path c = out_;
  for (const char* rel : {"mav0/imu0/data.csv", "mav0/cam0/data.csv"}) {
    EXPECT_EQ(slurp(a / rel), slurp(b / rel)) << rel;
    EXPECT_NE(slurp(a / rel), slurp(c / rel)) << rel;
  }
}

TEST_F(FaultFilter, ExistingOutputFaultHittingNothingAndOutputInsideInputAreErrors) {
  corrupt("exists", "black@1");
  faults::CorruptOptions o;
  o.input = input_;
  o.output = out_;
  o.faults = *faults::parseFaultSpec("black@1");
  auto r = faults::corruptDataset(o);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("already exists"), std::string::npos) << r.message();
  o.overwrite = true;
  EXPECT_TRUE(faults::corruptDataset(o).isOk());
  o.faults = *faults::parseFaultSpec("drop_frames@100");
  r = faults::corruptDataset(o);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("fault 'drop_frames@100': hits no stereo frame"), std::string::npos)
      << r.message();
  o.output = input_ / "nested";
  o.faults = *faults::parseFaultSpec("black@1");
  r = faults::corruptDataset(o);
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("inside the input"), std::string::npos) << r.message();
  EXPECT_FALSE(fs::exists(input_ / "nested"));
}

}  // namespace
}  // namespace dsvio::test
