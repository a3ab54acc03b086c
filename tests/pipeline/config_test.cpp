// The pipeline's config schema: config/euroc.yaml sets every key to the built-in default, the
// tracker's every field has a key, unknown keys fail by name, and the rig fills the estimator's
// noise, extrinsics and pixel conversions.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/test_data.hpp"
#include "pipeline/odometry.hpp"
#include "pipeline/odometry_config.hpp"
#include "pipeline/run_config.hpp"
#include "sim/simulate.hpp"

namespace dsvio::pipeline {
namespace {

const std::string kEurocYaml = std::string(DSVIO_TEST_SOURCE_DIR) + "/config/euroc.yaml";

// Changes every value the schema reaches (so that a file must set each key to restore it).
struct Perturb {
  void operator()(double* v) const { *v = *v * 2.0 + 1.0; }
  void operator()(int* v) const { *v += 1; }
  void operator()(std::uint64_t* v) const { *v += 1; }
  void operator()(bool* v) const { *v = !*v; }
  void operator()(std::string* v) const { *v += "x"; }
  void operator()(std::vector<double>* v) const { v->push_back(7.0); }
  void operator()(std::optional<double>* v) const {
    *v = v->has_value() ? std::optional<double>() : std::optional<double>(1.0);
  }
  void operator()(const io::ConfigSchema::Choice& c) const {
    c.set((c.get() + 1) % static_cast<int>(c.names.size()));
  }
};

// The first line where two YAML dumps differ ("" when equal), for a readable failure.
std::string firstDifference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (;;) {
    const bool ra = static_cast<bool>(std::getline(sa, la));
    const bool rb = static_cast<bool>(std::getline(sb, lb));
    if (!ra && !rb) return "";
    if (!ra || !rb || la != lb) return "'" + la + "' vs '" + lb + "'";
  }
}

TEST(PipelineConfig, EurocYamlSetsEveryKeyToTheBuiltInDefault) {
  OdometryConfig defaults;
  const std::string want = configSchema(&defaults).toYaml();
  OdometryConfig perturbed;
  const io::ConfigSchema schema = configSchema(&perturbed);
  for (const auto& e : schema.entries()) std::visit(Perturb{}, e.target);
  ASSERT_NE(schema.toYaml(), want);
  const Status st = io::readConfigFile(kEurocYaml, schema);
  ASSERT_TRUE(st.isOk()) << st.message();
  EXPECT_EQ(firstDifference(schema.toYaml(), want), "") << "config/euroc.yaml vs defaults";
  const auto loaded = loadOdometryConfig(kEurocYaml);
  ASSERT_TRUE(loaded.isOk()) << loaded.message();
  OdometryConfig copy = *loaded;
  EXPECT_EQ(firstDifference(configSchema(&copy).toYaml(), want), "");
  EXPECT_EQ(loaded->msckf.max_clones, 20);
  EXPECT_TRUE(loaded->tracker == frontend::TrackerConfig());
}

TEST(PipelineConfig, EveryTrackerFieldHasAKey) {
  OdometryConfig c;
  const io::ConfigSchema schema = configSchema(&c);
  std::ostringstream listing;
  listing << c.tracker;  // "key: value" per field
  std::string line;
  std::istringstream lines(listing.str());
  int fields = 0;
  while (std::getline(lines, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    key.erase(0, key.find_first_not_of(' '));
    EXPECT_NE(schema.find("tracker." + key), nullptr)
        << "tracker field without a config key: " << key;
    ++fields;
  }
  EXPECT_GT(fields, 20);
}

TEST(PipelineConfig, UnknownKeysAndBadValuesFailByName) {
  const auto dir = dsvio::test::scratchDir("pipeline_config_bad");
  std::ofstream(dir / "typo.yaml") << "estimator:\n  window: 10\n  chi2_probabilty: 0.9\n";
  const auto typo = loadOdometryConfig((dir / "typo.yaml").string());
  ASSERT_FALSE(typo.isOk());
  EXPECT_NE(typo.message().find("typo.yaml:3: unknown key 'estimator.chi2_probabilty' (did you "
                                "mean 'estimator.chi2_probability'?)"),
            std::string::npos)
      << typo.message();
  std::ofstream(dir / "neg.yaml") << "estimator:\n  feature_sigma_px: -1\n";
  EXPECT_FALSE(loadOdometryConfig((dir / "neg.yaml").string()).isOk());
  std::ofstream(dir / "never.yaml") << "health:\n  definiteness_every_frames: 0\n";
  const auto never = loadOdometryConfig((dir / "never.yaml").string());
  ASSERT_FALSE(never.isOk());
  EXPECT_NE(never.message().find("definiteness_every_frames"), std::string::npos)
      << never.message();
  std::ofstream(dir / "partial.yaml") << "tracker:\n  grid_rows: 6\n";
  const auto partial = loadOdometryConfig((dir / "partial.yaml").string());
  ASSERT_TRUE(partial.isOk()) << partial.message();
  EXPECT_EQ(partial->tracker.grid_rows, 6);
  EXPECT_EQ(partial->tracker.grid_cols, frontend::TrackerConfig().grid_cols);
}

TEST(PipelineConfig, RigModelComesFromTheRigUnlessOverridden) {
  StereoRigCalibration rig = sim::eurocDefaultRig();
  rig.imu_noise.gyro_noise_density = 1e-3;
  rig.timeshift_cam_imu_ns = 2'500'000;
  OdometryConfig c;
  c.imu_noise.accel_random_walk = 0.5;
  c.buffer.max_imu_buffer_s = 0.7;
  const estimator::RigModel m = rigModelFor(rig, c);
  EXPECT_EQ(m.imu_noise.gyro_noise_density, 1e-3);
  EXPECT_EQ(m.imu_noise.gyro_random_walk, rig.imu_noise.gyro_random_walk);
  EXPECT_EQ(m.imu_noise.accel_noise_density, rig.imu_noise.accel_noise_density);
  EXPECT_EQ(m.imu_noise.accel_random_walk, 0.5);
  EXPECT_EQ(m.focal_px, 0.5 * (rig.cam0.fx + rig.cam0.fy));
  EXPECT_TRUE(m.T_C0toI.isApprox(rig.T_C0toI));
  EXPECT_TRUE(m.T_C0toC1.isApprox(rig.T_C1toI.inverse() * rig.T_C0toI));
  EXPECT_EQ(m.prior_timeshift_s, 0.0025);
  EXPECT_EQ(m.max_abs_timeshift_s, 0.7);
  EXPECT_TRUE(m.validate().isOk());
}

// The estimator's settings are config.msckf's alone: a library user who sets one there gets it (the
// rig no longer overwrites them), and the pixel settings are converted with the rig's focal length.
TEST(PipelineConfig, SettingsInConfigMsckfReachTheEstimator) {
  const StereoRigCalibration rig = sim::eurocDefaultRig();
  OdometryConfig c;
  c.msckf.calib.mode = estimator::OnlineCalib::kAll;
  c.msckf.calib.sigma_rotation_deg = 0.5;
  c.msckf.feature_sigma_px = 2.0;
  auto odometry = Odometry::create(rig, c);
  ASSERT_TRUE(odometry.isOk()) << odometry.message();
  // Before initialization the calibration report is the prior: the setting and the rig.
  const estimator::CalibEstimate prior = odometry->calibration();
  EXPECT_EQ(prior.sigma_rotation_rad.x(), 0.5 * 0.017453292519943295);
  EXPECT_EQ(prior.sigma_dt_s, c.msckf.calib.sigma_timeshift_s);
  EXPECT_TRUE(prior.T_C0toI.isApprox(rig.T_C0toI, 1e-12));
  EXPECT_EQ(prior.timeshift_cam_imu_s, nsToSec(rig.timeshift_cam_imu_ns));

  c.msckf.feature_sigma_px = -1.0;  // checked where it is used
  EXPECT_FALSE(Odometry::create(rig, c).isOk());
}

}  // namespace
}  // namespace dsvio::pipeline
