#include "sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/rotation.hpp"
#include "euroc_rig.hpp"

namespace dsvio::estimator::test {
namespace {

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

// IMU x -> G up, IMU z -> G x (horizontal), IMU y = z × x -> G -y.
Eigen::Matrix3d baseRotationItoE() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  return R;
}

// a sin(w t + phi) and its first two derivatives.
struct Sine {
  double a, w, phi;
  double f(double t) const { return a * std::sin(w * t + phi); }
  double d(double t) const { return a * w * std::cos(w * t + phi); }
  double dd(double t) const { return -a * w * w * std::sin(w * t + phi); }
};

}  // namespace

TruthState lissajousTruth(double t_s, double speed_scale) {
  const double s = speed_scale;
  const Sine px{2.5, 0.3 * s, 0.0}, py{1.5, 0.6 * s, 0.4}, pz{0.3, 0.5 * s, 1.0};
  const Sine yaw_s{0.8, 0.4 * s, 0.0}, pitch{0.12, 0.7 * s, 0.3}, roll{0.1, 0.9 * s, 0.5};
  const double yaw_rate = 0.25 * s;
  const double t = t_s;
  TruthState x;
  x.p_IinG = Eigen::Vector3d(px.f(t), py.f(t), 1.5 + pz.f(t));
  x.v_IinG = Eigen::Vector3d(px.d(t), py.d(t), pz.d(t));
  x.a_IinG = Eigen::Vector3d(px.dd(t), py.dd(t), pz.dd(t));
  const double psi = yaw_s.f(t) + yaw_rate * t, dpsi = yaw_s.d(t) + yaw_rate;
  const double th = pitch.f(t), dth = pitch.d(t);
  const double ph = roll.f(t), dph = roll.d(t);
  const Eigen::Matrix3d R_base = baseRotationItoE();
  x.R_ItoG = Rz(psi) * Ry(th) * Rx(ph) * R_base;
  // ZYX Euler kinematics: body rate of E (in E) for R_EtoG = Rz Ry Rx.
  const Eigen::Vector3d w_E(dph - dpsi * std::sin(th),
                            dth * std::cos(ph) + dpsi * std::sin(ph) * std::cos(th),
                            -dth * std::sin(ph) + dpsi * std::cos(ph) * std::cos(th));
  x.w_IinI = R_base.transpose() * w_E;
  return x;
}

SimData simulate(const SimConfig& cfg) {
  SimData sim;
  sim.config = cfg;
  sim.T_C0toI = eurocT_C0toI();
  sim.T_C1toI = eurocT_C1toI();
  sim.T_C0toC1 = sim.T_C1toI.inverse() * sim.T_C0toI;
  sim.T_C0toI_true = sim.T_C0toI;
  if (!cfg.extrinsic_dtheta.isZero())
    sim.T_C0toI_true.linear() =
        (expSO3(-cfg.extrinsic_dtheta) * sim.T_C0toI.linear().transpose()).transpose();
  sim.T_C0toI_true.translation() += cfg.extrinsic_dp;
  sim.T_C0toC1_true = sim.T_C0toC1;
  sim.T_C0toC1_true.linear() = expSO3(-cfg.stereo_dtheta) * sim.T_C0toC1.linear();
  sim.T_C0toC1_true.translation() += cfg.stereo_dp;
  const bool perturbed = !cfg.extrinsic_dtheta.isZero() || !cfg.extrinsic_dp.isZero() ||
                         !cfg.stereo_dtheta.isZero() || !cfg.stereo_dp.isZero();
  const Eigen::Isometry3d T_C1toI_true =
      perturbed ? sim.T_C0toI_true * sim.T_C0toC1_true.inverse() : sim.T_C1toI;
  // The true lens's pixel read through the written one: xy (1 + δf/f) + δc/f per axis.
  const auto throughLens = [&cfg](const Eigen::Vector2d& xy, const Eigen::Vector4d& dk) {
    return Eigen::Vector2d(xy.x() * (1.0 + dk(0) / cfg.focal_px) + dk(2) / cfg.focal_px,
                           xy.y() * (1.0 + dk(1) / cfg.focal_px) + dk(3) / cfg.focal_px);
  };
  const bool lens_errors = !cfg.cam0_dk.isZero() || !cfg.cam1_dk.isZero();
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto randn3 = [&]() { return Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)); };
  const Eigen::Vector3d g_G(0, 0, -cfg.gravity_mps2);

  // IMU.
  const TimeNs dt_ns = kNsPerSec / cfg.imu_rate_hz;
  const double dt = nsToSec(dt_ns);
  const int n_imu = static_cast<int>(std::llround(cfg.duration_s * cfg.imu_rate_hz)) + 1;
  Eigen::Vector3d b_g = cfg.b_g0, b_a = cfg.b_a0;
  const ImuNoise& nz = cfg.imu_noise;
  for (int k = 0; k < n_imu; ++k) {
    const TimeNs t_ns = cfg.t0_ns + k * dt_ns;
    TruthState x = lissajousTruth(nsToSec(t_ns - cfg.t0_ns), cfg.speed_scale);
    x.t_ns = t_ns;
    ImuSample u;
    u.t_ns = t_ns;
    u.w_radps = x.w_IinI + b_g;
    u.a_mps2 = x.R_ItoG.transpose() * (x.a_IinG - g_G) + b_a;
    if (cfg.imu_noise_on) {
      u.w_radps += nz.gyro_noise_density / std::sqrt(dt) * randn3();
      u.a_mps2 += nz.accel_noise_density / std::sqrt(dt) * randn3();
    }
    sim.imu.push_back(u);
    sim.imu_truth.push_back(x);
    sim.b_g.push_back(b_g);
    sim.b_a.push_back(b_a);
    if (cfg.imu_noise_on) {
      b_g += nz.gyro_random_walk * std::sqrt(dt) * randn3();
      b_a += nz.accel_random_walk * std::sqrt(dt) * randn3();
    }
  }

  // Landmarks on a 14 × 12 × 4 m room.
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double X = 7.0, Y = 6.0, Z = 4.0;
  const double wall_x = 2 * Y * Z, wall_y = 2 * X * Z, floor = 2 * X * 2 * Y;
  const double total = 2 * wall_x + 2 * wall_y + 2 * floor;
  for (int i = 0; i < cfg.num_landmarks; ++i) {
    const double pick = uni(rng) * total;
    const double a = uni(rng), b = uni(rng);
    Eigen::Vector3d p;
    if (pick < 2 * wall_x) {
      p = Eigen::Vector3d(pick < wall_x ? X : -X, -Y + 2 * Y * a, Z * b);
    } else if (pick < 2 * wall_x + 2 * wall_y) {
      p = Eigen::Vector3d(-X + 2 * X * a, pick < 2 * wall_x + wall_y ? Y : -Y, Z * b);
    } else {
      p = Eigen::Vector3d(-X + 2 * X * a, -Y + 2 * Y * b,
                          pick < 2 * wall_x + 2 * wall_y + floor ? 0.0 : Z);
    }
    sim.landmarks_G.push_back(p);
  }

  // Frames.
  const int imu_per_frame = cfg.imu_rate_hz / cfg.camera_rate_hz;
  const double sigma_n = cfg.pixel_sigma_px / cfg.focal_px;
  const double half_w = 0.5 * cfg.width_px / cfg.focal_px,
               half_h = 0.5 * cfg.height_px / cfg.focal_px;
  struct Track {
    std::uint64_t id = 0;
    int age = 0, life = 0;
    bool active = false;
    int cooldown = 0;
  };
  std::vector<Track> tracks(sim.landmarks_G.size());
  std::uint64_t next_id = 1;
  std::uniform_int_distribution<int> life_dist(cfg.min_track_frames, cfg.max_track_frames);
  for (int k = 0; k < n_imu; k += imu_per_frame) {
    const TimeNs t_cam_ns = sim.imu_truth[k].t_ns;
    const TimeNs t_true_ns = t_cam_ns + static_cast<TimeNs>(std::llround(cfg.timeshift_s * 1e9));
    const TruthState x = cfg.timeshift_s == 0.0
                             ? sim.imu_truth[k]
                             : lissajousTruth(nsToSec(t_true_ns - cfg.t0_ns), cfg.speed_scale);
    const Eigen::Matrix3d R_GtoI = x.R_ItoG.transpose();
    Eigen::Isometry3d T_GtoI = Eigen::Isometry3d::Identity();
    T_GtoI.linear() = R_GtoI;
    T_GtoI.translation() = -R_GtoI * x.p_IinG;
    const Eigen::Isometry3d T_GtoC0 = sim.T_C0toI_true.inverse() * T_GtoI;
    const Eigen::Isometry3d T_GtoC1 = T_C1toI_true.inverse() * T_GtoI;
    FeatureMeasurements fm;
    fm.t_ns = t_cam_ns;
    std::vector<size_t> candidates;
    std::vector<Eigen::Vector4d> xy(sim.landmarks_G.size());
    std::vector<bool> visible(sim.landmarks_G.size(), false);
    for (size_t j = 0; j < sim.landmarks_G.size(); ++j) {
      const Eigen::Vector3d p0 = T_GtoC0 * sim.landmarks_G[j];
      const Eigen::Vector3d p1 = T_GtoC1 * sim.landmarks_G[j];
      if (p0.z() < 0.3 || p1.z() < 0.3) continue;
      const Eigen::Vector4d z(p0.x() / p0.z(), p0.y() / p0.z(), p1.x() / p1.z(), p1.y() / p1.z());
      if (std::abs(z(0)) > half_w || std::abs(z(1)) > half_h || std::abs(z(2)) > half_w ||
          std::abs(z(3)) > half_h) {
        continue;
      }
      visible[j] = true;
      xy[j] = z;
    }
    int active = 0;
    for (size_t j = 0; j < tracks.size(); ++j) {
      Track& t = tracks[j];
      if (t.cooldown > 0) --t.cooldown;
      if (!t.active) continue;
      if (!visible[j] || t.age >= t.life) {
        t.active = false;
        t.cooldown = 10;  // a re-detection comes later, as a new track
        continue;
      }
      ++active;
    }
    for (size_t j = 0; j < tracks.size(); ++j) {
      if (visible[j] && !tracks[j].active && tracks[j].cooldown == 0) candidates.push_back(j);
    }
    std::shuffle(candidates.begin(), candidates.end(), rng);
    for (size_t j : candidates) {
      if (active >= cfg.max_features) break;
      tracks[j] = Track{next_id++, 0, life_dist(rng), true, 0};
      ++active;
    }
    for (size_t j = 0; j < tracks.size(); ++j) {
      Track& t = tracks[j];
      if (!t.active) continue;
      ++t.age;
      FeatureObservation o;
      o.id = t.id;
      Eigen::Vector2d xy0 = xy[j].head<2>() + sigma_n * Eigen::Vector2d(gauss(rng), gauss(rng));
      Eigen::Vector2d xy1 = xy[j].tail<2>() + sigma_n * Eigen::Vector2d(gauss(rng), gauss(rng));
      if (lens_errors) {
        xy0 = throughLens(xy[j].head<2>(), cfg.cam0_dk) + (xy0 - xy[j].head<2>());
        xy1 = throughLens(xy[j].tail<2>(), cfg.cam1_dk) + (xy1 - xy[j].tail<2>());
      }
      o.ray0 = xy0.homogeneous();
      o.ray1 = xy1.homogeneous();
      fm.features.push_back(o);
    }
    sim.frames.push_back(std::move(fm));
  }
  return sim;
}

ImuState truthImuState(const SimData& sim, size_t k) {
  const TruthState& x = sim.imu_truth[k];
  ImuState s;
  s.t_ns = x.t_ns;
  s.q_GtoI = rotToJpl(x.R_ItoG.transpose());
  s.p_IinG = x.p_IinG;
  s.v_IinG = x.v_IinG;
  s.b_g = sim.b_g[k];
  s.b_a = sim.b_a[k];
  return s;
}

}  // namespace dsvio::estimator::test
