#include "estimator/init/static_initializer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include "common/test_data.hpp"
#include "core/rotation.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The up axis of G seen in I.
Eigen::Vector3d upInI(const QuatJpl& q_GtoI) { return jplToRot(q_GtoI).col(2); }

double tiltErrorRad(const QuatJpl& a, const QuatJpl& b) {
  return std::acos(std::clamp(upInI(a).dot(upInI(b)), -1.0, 1.0));
}

// A still IMU at orientation R_ItoG with EuRoC white noise, constant biases.
std::vector<ImuSample> stillSamples(double seconds, const Eigen::Matrix3d& R_ItoG,
                                    const Eigen::Vector3d& b_g, TimeNs t0_ns, std::uint64_t seed,
                                    double vibration = 0.0) {
  const ImuNoise n;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const double dt = 0.005;
  std::vector<ImuSample> out;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    ImuSample s;
    s.t_ns = t0_ns + static_cast<TimeNs>(k) * 5'000'000;
    const double t = k * dt;
    // Vibration at 40 Hz: two whole cycles per 0.05 s block.
    const double vib = vibration * std::sin(2 * M_PI * 40.0 * t);
    s.w_radps = b_g +
                n.gyro_noise_density / std::sqrt(dt) * Eigen::Vector3d(g(rng), g(rng), g(rng)) +
                0.2 * vib * Eigen::Vector3d(1, -1, 0.5);
    s.a_mps2 = R_ItoG.transpose() * Eigen::Vector3d(0, 0, 9.81) +
               n.accel_noise_density / std::sqrt(dt) * Eigen::Vector3d(g(rng), g(rng), g(rng)) +
               vib * Eigen::Vector3d(0.5, 1, -0.3);
    out.push_back(s);
  }
  return out;
}

Eigen::Matrix3d eurocLikeAttitude() {
  // IMU x up (as EuRoC's MAV), tilted by a few degrees, arbitrary yaw.
  Eigen::Matrix3d base;
  base << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  return Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ()).matrix() *
         Eigen::AngleAxisd(0.06, Eigen::Vector3d::UnitY()).matrix() *
         Eigen::AngleAxisd(-0.04, Eigen::Vector3d::UnitX()).matrix() * base;
}

TEST(StaticInitializer, RecoversTiltAndGyroBiasWhenStill) {
  const Eigen::Matrix3d R_ItoG = eurocLikeAttitude();
  const Eigen::Vector3d b_g(0.003, -0.002, 0.0015);
  StaticInitializer init({});
  // 20 s still (the gyro-bias mean needs it: σ = 1.7e-4/√20 ≈ 4e-5 rad/s per axis).
  for (const ImuSample& s : stillSamples(20.0, R_ItoG, b_g, 5'000'000'000, 1)) {
    ASSERT_TRUE(init.addImu(s).isOk());
  }
  const Expected<StaticInitResult> r = init.tryInitialize();
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_LT(tiltErrorRad(r->q_GtoI, rotToJpl(R_ItoG.transpose())), 0.1 * kDeg);
  EXPECT_LT((r->b_g - b_g).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT(r->still_s, 19.0);
  EXPECT_EQ(r->v_IinG, Eigen::Vector3d::Zero());
  // The suggested covariance is PD and has a small yaw variance.
  EXPECT_EQ(Eigen::LLT<Mat15>(r->P0).info(), Eigen::Success);
  const Eigen::Vector3d up = upInI(r->q_GtoI);
  EXPECT_NEAR(up.dot(r->P0.topLeftCorner<3, 3>() * up), 1e-6, 1e-9);
}

TEST(StaticInitializer, RefusesAMovingSegment) {
  test::SimConfig sc;
  sc.duration_s = 3.0;
  sc.num_landmarks = 1;
  const test::SimData sim = test::simulate(sc);
  StaticInitializer init({});
  for (const ImuSample& s : sim.imu) ASSERT_TRUE(init.addImu(s).isOk());
  const auto r = init.tryInitialize();
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("not still"), std::string::npos) << r.message();
  // Still first, then moving: the newest window decides.
  StaticInitializer init2({});
  for (const ImuSample& s : stillSamples(5.0, eurocLikeAttitude(), Eigen::Vector3d::Zero(), 0, 2)) {
    ASSERT_TRUE(init2.addImu(s).isOk());
  }
  for (const ImuSample& s : sim.imu) {
    ImuSample m = s;
    m.t_ns = 5'000'000'000 + (s.t_ns - sim.imu.front().t_ns);
    if (m.t_ns > 5'600'000'000) break;
    ASSERT_TRUE(init2.addImu(m).isOk());
  }
  EXPECT_FALSE(init2.tryInitialize().isOk());
}

TEST(StaticInitializer, UsesOnlyTheStillStretchAfterMotion) {
  test::SimConfig sc;
  sc.duration_s = 3.0;
  sc.num_landmarks = 1;
  const test::SimData sim = test::simulate(sc);
  std::vector<ImuSample> all = sim.imu;
  const Eigen::Vector3d b_g(0.001, 0.002, -0.003);
  for (const ImuSample& s :
       stillSamples(3.0, eurocLikeAttitude(), b_g, sim.imu.back().t_ns + 5'000'000, 3)) {
    all.push_back(s);
  }
  const auto r = staticInitialize(all, {});
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_GT(r->still_s, 1.9);
  EXPECT_LT(r->still_s, 3.1);
  EXPECT_LT((r->b_g - b_g).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(StaticInitializer, ToleratesVibrationButNotTooLittleData) {
  const auto vib = stillSamples(2.0, eurocLikeAttitude(), Eigen::Vector3d::Zero(), 0, 4, 1.0);
  const auto r = staticInitialize(vib, {});
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_LT(tiltErrorRad(r->q_GtoI, rotToJpl(eurocLikeAttitude().transpose())), 0.2 * kDeg);
  const std::vector<ImuSample> short_run(vib.begin(), vib.begin() + 100);  // 0.5 s
  EXPECT_FALSE(staticInitialize(short_run, {}).isOk());
}

TEST(StaticInitializer, RejectsBadSamples) {
  StaticInitializer init({});
  ImuSample s;
  s.t_ns = 10;
  s.a_mps2 = Eigen::Vector3d(0, 0, 9.81);
  ASSERT_TRUE(init.addImu(s).isOk());
  EXPECT_FALSE(init.addImu(s).isOk());  // same time
  s.t_ns = 20;
  s.w_radps.x() = std::nan("");
  EXPECT_FALSE(init.addImu(s).isOk());
  EXPECT_EQ(init.size(), 1u);
  EXPECT_FALSE(init.tryInitialize().isOk());
}

// A hand holding the IMU "still" at R0: position sway of a few mm (speeds ~5-10 mm/s) and a
// ~0.3° wobble, as sums of sinusoids with seeded phases; exact specific force, body rate to first
// order in the (small) wobble, EuRoC white noise. *v_end and *R_end: the truth at the last sample.
std::vector<ImuSample> jitterSamples(double seconds, const Eigen::Matrix3d& R0, std::uint64_t seed,
                                     Eigen::Vector3d* v_end, Eigen::Matrix3d* R_end) {
  const ImuNoise n;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2 * M_PI);
  struct Wave {
    double amp, omega, phase;
  };
  std::vector<Wave> pos[3], ang[3];
  for (int a = 0; a < 3; ++a) {
    pos[a] = {{0.002, 1.3, phase(rng)}, {0.0006, 4.9, phase(rng)}, {0.0002, 14.0, phase(rng)}};
    ang[a] = {{0.004, 1.1, phase(rng)}, {0.0012, 6.0, phase(rng)}};
  }
  const auto eval = [](const std::vector<Wave>& ws, double t, int d) {
    double s = 0.0;
    for (const Wave& w : ws) {
      const double x = w.omega * t + w.phase;
      s += d == 0   ? w.amp * std::sin(x)
           : d == 1 ? w.amp * w.omega * std::cos(x)
                    : -w.amp * w.omega * w.omega * std::sin(x);
    }
    return s;
  };
  const double dt = 0.005;
  std::vector<ImuSample> out;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double t = k * dt;
    Eigen::Vector3d th, dth, acc, vel;
    for (int a = 0; a < 3; ++a) {
      th(a) = eval(ang[a], t, 0);
      dth(a) = eval(ang[a], t, 1);
      vel(a) = eval(pos[a], t, 1);
      acc(a) = eval(pos[a], t, 2);
    }
    const Eigen::Matrix3d R_ItoG = expSO3(th) * R0;
    ImuSample s;
    s.t_ns = static_cast<TimeNs>(k) * 5'000'000;
    s.w_radps = R_ItoG.transpose() * dth +
                n.gyro_noise_density / std::sqrt(dt) * Eigen::Vector3d(g(rng), g(rng), g(rng));
    s.a_mps2 = R_ItoG.transpose() * (acc + Eigen::Vector3d(0, 0, 9.81)) +
               n.accel_noise_density / std::sqrt(dt) * Eigen::Vector3d(g(rng), g(rng), g(rng));
    out.push_back(s);
    *v_end = vel;
    *R_end = R_ItoG;
  }
  return out;
}

// Nearly still is not still. A hand-held start passes the IMU stillness test; the
// zero velocity and the mean-force tilt are then wrong by the jitter, and P0 must say so: the
// tilt at the newest sample (the wobble turned out by the gyro) and the velocity inside P0 over
// seeds (mean NEES of the velocity, 3 dof, inside its band; no tilt error beyond 3σ).
TEST(StaticInitializer, HandJitterIsCoveredByTheSuggestedCovariance) {
  const Eigen::Matrix3d R0 = eurocLikeAttitude();
  const int runs = 16;
  double nees_v = 0.0, worst_tilt_ratio = 0.0, worst_tilt_deg = 0.0;
  for (int i = 0; i < runs; ++i) {
    Eigen::Vector3d v_true;
    Eigen::Matrix3d R_true;
    const auto samples = jitterSamples(1.5, R0, 70 + i, &v_true, &R_true);
    const auto r = staticInitialize(samples, {});
    ASSERT_TRUE(r.isOk()) << r.message();
    const double tilt = tiltErrorRad(r->q_GtoI, rotToJpl(R_true.transpose()));
    const Eigen::Vector3d up = upInI(r->q_GtoI);
    const Eigen::Matrix3d Ptt = r->P0.topLeftCorner<3, 3>();
    const double tilt_sigma = std::sqrt((Ptt.trace() - up.dot(Ptt * up)) / 2.0);  // per axis
    worst_tilt_ratio = std::max(worst_tilt_ratio, tilt / tilt_sigma);
    worst_tilt_deg = std::max(worst_tilt_deg, tilt / kDeg);
    const Eigen::Matrix3d Pv = r->P0.block<3, 3>(kOffV, kOffV);
    nees_v += v_true.dot(Pv.inverse() * v_true) / runs;  // the estimate is zero
    EXPECT_GT(r->velocity_jitter_mps, 0.002);
  }
  std::printf(
      "hand jitter, %d seeds: worst tilt %.3f deg (%.2f σ), mean velocity NEES %.2f (3 dof)\n",
      runs, worst_tilt_deg, worst_tilt_ratio, nees_v);
  EXPECT_LT(worst_tilt_ratio, 3.0);
  EXPECT_LT(worst_tilt_deg, 0.5);
  // Upper end of the 95 % band of the mean of 16 χ²(3) samples (χ²(48)/16).
  EXPECT_LT(nees_v, 4.26);
}

// The real EuRoC clips: V1_01 starts still (with propeller vibration), MH_01 moves from the start.
std::vector<ImuSample> readEurocImu(const std::filesystem::path& dir) {
  std::vector<ImuSample> out;
  std::ifstream in(dir / "mav0" / "imu0" / "data.csv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    ImuSample s;
    ss >> s.t_ns >> s.w_radps.x() >> s.w_radps.y() >> s.w_radps.z() >> s.a_mps2.x() >>
        s.a_mps2.y() >> s.a_mps2.z();
    out.push_back(s);
  }
  return out;
}

TEST(StaticInitializer, RealEurocStillAndMovingStarts) {
  DSVIO_REQUIRE_EUROC(v1, "V1_01_easy_2s5");
  DSVIO_REQUIRE_EUROC(mh, "MH_01_easy_0to10s");
  const auto v1_imu = readEurocImu(v1);
  ASSERT_GT(v1_imu.size(), 400u);
  const auto r = staticInitialize(v1_imu, {});
  ASSERT_TRUE(r.isOk()) << r.message();
  // Ground truth at the start (the clip is still): q_RS (w x y z) is the IMU orientation in G.
  std::ifstream gt(v1 / "mav0" / "state_groundtruth_estimate0" / "data.csv");
  std::string line;
  std::getline(gt, line);
  std::getline(gt, line);
  std::replace(line.begin(), line.end(), ',', ' ');
  std::istringstream ss(line);
  double t, px, py, pz, qw, qx, qy, qz;
  ss >> t >> px >> py >> pz >> qw >> qx >> qy >> qz;
  const Eigen::Matrix3d R_ItoG = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  // The accelerometer bias (unknown at rest) limits the tilt to about b_a/g.
  EXPECT_LT(tiltErrorRad(r->q_GtoI, rotToJpl(R_ItoG.transpose())), 1.0 * kDeg);
  const auto mh_imu = readEurocImu(mh);
  const std::vector<ImuSample> first2s(mh_imu.begin(), mh_imu.begin() + 400);
  EXPECT_FALSE(staticInitialize(first2s, {}).isOk());
  StaticInitializer init({});
  for (const ImuSample& s : mh_imu) {
    ASSERT_TRUE(init.addImu(s).isOk());
    EXPECT_FALSE(init.tryInitialize().isOk()) << "at " << formatNsAsSeconds(s.t_ns);
    if (init.tryInitialize().isOk()) break;
  }
}

// The real IMU streams of whole EuRoC sequences (../shared/data/euroc_sensors) start
// on the ground: V2_01 with the motors running (accelerometer vibration ~0.2 m/s² per sample),
// V1_03 quiet, then spinning up at ~3 s. The static initializer starts within 1 s of data in both
// phases, with the ground truth's tilt (it starts 1.3-1.8 s into the IMU; the MAV is still until
// take-off) inside 3σ of the tilt it claims (the accelerometer bias, 0.1-0.2 m/s² perpendicular
// to gravity on these units, dominates).
TEST(StaticInitializer, RealImuGroundStartsOfWholeEurocSequences) {
  const auto shared = dsvio::test::sharedDataDir();
  if (!shared || !std::filesystem::exists(*shared / "euroc_sensors")) {
    GTEST_SKIP() << "../shared/data/euroc_sensors not available";
  }
  struct Case {
    const char* seq;
    double from_s;  // into the IMU stream
  };
  for (const Case c :
       {Case{"V2_01_easy", 0.0}, Case{"V1_03_difficult", 0.0}, Case{"V1_03_difficult", 4.0}}) {
    SCOPED_TRACE(std::string(c.seq) + " from " + std::to_string(c.from_s) + " s");
    const std::filesystem::path dir = *shared / "euroc_sensors" / c.seq;
    const auto imu = readEurocImu(dir);
    ASSERT_GT(imu.size(), 2000u);
    std::ifstream gt(dir / "mav0" / "state_groundtruth_estimate0" / "data.csv");
    std::string line;
    std::getline(gt, line);
    std::getline(gt, line);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    double t, px, py, pz, qw, qx, qy, qz, vx, vy, vz;
    ss >> t >> px >> py >> pz >> qw >> qx >> qy >> qz >> vx >> vy >> vz;
    ASSERT_LT(Eigen::Vector3d(vx, vy, vz).norm(), 0.05);  // on the ground
    const Eigen::Matrix3d R_ItoG =
        Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    StaticInitializer init({});
    const TimeNs t0 = imu.front().t_ns + static_cast<TimeNs>(c.from_s * 1e9);
    std::optional<StaticInitResult> r;
    for (const ImuSample& s : imu) {
      if (s.t_ns < t0) continue;
      ASSERT_TRUE(init.addImu(s).isOk());
      const auto got = init.tryInitialize();
      if (got.isOk()) {
        r = *got;
        break;
      }
      ASSERT_LT(nsToSec(s.t_ns - t0), 1.5) << got.message();
    }
    ASSERT_TRUE(r.has_value());
    const double t_init = nsToSec(r->t_ns - t0);
    const double tilt = tiltErrorRad(r->q_GtoI, rotToJpl(R_ItoG.transpose()));
    const Eigen::Vector3d up = upInI(r->q_GtoI);
    const Eigen::Matrix3d Ptt = r->P0.topLeftCorner<3, 3>();
    const double tilt_sigma = std::sqrt((Ptt.trace() - up.dot(Ptt * up)) / 2.0);
    std::printf(
        "%s from %.1f s: static after %.2f s, tilt error %.3f deg (σ %.3f deg per axis), "
        "velocity jitter %.4f m/s\n",
        c.seq, c.from_s, t_init, tilt / kDeg, tilt_sigma / kDeg, r->velocity_jitter_mps);
    EXPECT_LE(t_init, 1.0 + 1e-6);
    EXPECT_LT(tilt, 3.0 * tilt_sigma);
  }
}

}  // namespace
}  // namespace dsvio::estimator
