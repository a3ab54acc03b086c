#include "sim/imu_synth.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace dsvio::sim {
namespace {

constexpr const char* kWhere = "synthesizeImu";

Status checkConfig(const ImuSynthConfig& c) {
  const ImuNoise& n = c.noise;
  const double values[] = {c.rate_hz,
                           c.noise_scale,
                           n.gyro_noise_density,
                           n.gyro_random_walk,
                           n.accel_noise_density,
                           n.accel_random_walk,
                           c.initial_b_g_std,
                           c.initial_b_a_std,
                           c.vibration.accel_rms_mps2,
                           c.vibration.gyro_rms_radps};
  for (double v : values) {
    if (!std::isfinite(v) || v < 0.0) {
      return makeError(kWhere, "IMU configuration has a negative or non-finite value (" +
                                   std::to_string(v) + ")");
    }
  }
  if (c.rate_hz < 1.0 || c.rate_hz > 1e6) {
    return makeError(kWhere, "IMU rate " + std::to_string(c.rate_hz) + " Hz is outside [1, 1e6]");
  }
  if (!c.gravity_G.allFinite() || !c.initial_b_g.allFinite() || !c.initial_b_a.allFinite()) {
    return makeError(kWhere, "IMU configuration has a non-finite gravity or initial bias");
  }
  return Status::ok();
}

Eigen::Vector3d normal3(std::mt19937_64& rng, std::normal_distribution<double>& n01) {
  // Explicit order x, y, z (no unsequenced evaluation in an initializer).
  const double x = n01(rng);
  const double y = n01(rng);
  const double z = n01(rng);
  return Eigen::Vector3d(x, y, z);
}

GroundTruthState groundTruthRow(const Trajectory& traj, TimeNs t_ns, const Eigen::Vector3d& b_g,
                                const Eigen::Vector3d& b_a) {
  const KinematicState s = traj.evaluate(t_ns);
  GroundTruthState gt;
  gt.t_ns = t_ns;
  gt.pose = s.pose;
  gt.v_IinG = s.v_IinG;
  gt.b_g = b_g;
  gt.b_a = b_a;
  return gt;
}

// Three sinusoids per axis and sensor; a sinusoid of amplitude A has RMS A/√2, three independent
// ones of equal amplitude A·√(3/2): A = rms·√(2/3).
class Vibration {
 public:
  Vibration(const ImuVibration& v, std::uint64_t seed)
      : on_(v.accel_rms_mps2 > 0 || v.gyro_rms_radps > 0) {
    std::mt19937_64 rng(seed ^ 0x5EED0F7A1B2C3D4Eull);
    std::uniform_real_distribution<double> freq(40.0, 95.0), phase(0.0, 6.283185307179586);
    const double a = v.accel_rms_mps2 * std::sqrt(2.0 / 3.0),
                 g = v.gyro_rms_radps * std::sqrt(2.0 / 3.0);
    for (int s = 0; s < 2; ++s) {
      for (int axis = 0; axis < 3; ++axis) {
        for (int k = 0; k < 3; ++k) {
          const double f = freq(rng);
          const double ph = phase(rng);
          waves_[s][axis][k] = {s == 0 ? g : a, 6.283185307179586 * f, ph};
        }
      }
    }
  }
  bool on() const { return on_; }
  void add(double t_s, ImuSample* m) const {
    for (int axis = 0; axis < 3; ++axis) {
      for (const Wave& w : waves_[0][axis])
        m->w_radps(axis) += w.amp * std::sin(w.omega * t_s + w.phase);
      for (const Wave& w : waves_[1][axis])
        m->a_mps2(axis) += w.amp * std::sin(w.omega * t_s + w.phase);
    }
  }

 private:
  struct Wave {
    double amp = 0.0, omega = 0.0, phase = 0.0;
  };
  bool on_;
  Wave waves_[2][3][3];  // [gyro, accel][axis][wave]
};

}  // namespace

ImuSample idealImu(const KinematicState& state, const Eigen::Vector3d& gravity_G) {
  ImuSample m;
  m.t_ns = state.t_ns;
  m.w_radps = state.w_IinI;
  m.a_mps2 = state.pose.q_ItoG.toRotationMatrix().transpose() * (state.a_IinG - gravity_G);
  return m;
}

Expected<SynthesizedImu> synthesizeImu(const Trajectory& traj, TimeNs t0_ns, TimeNs t1_ns,
                                       const ImuSynthConfig& config) {
  DSVIO_RETURN_IF_ERROR(checkConfig(config));
  if (t0_ns < traj.startNs() || t1_ns > traj.endNs() || t1_ns < t0_ns) {
    return makeError(kWhere, "IMU interval [" + formatNsAsSeconds(t0_ns) + ", " +
                                 formatNsAsSeconds(t1_ns) + "] s is not inside the trajectory [" +
                                 formatNsAsSeconds(traj.startNs()) + ", " +
                                 formatNsAsSeconds(traj.endNs()) + "] s");
  }
  const TimeNs period_ns = static_cast<TimeNs>(std::llround(1e9 / config.rate_hz));
  const double dt_s = nsToSec(period_ns);
  const double scale = config.noise_scale;
  const double sigma_g = scale * config.noise.gyro_noise_density / std::sqrt(dt_s);
  const double sigma_a = scale * config.noise.accel_noise_density / std::sqrt(dt_s);
  const double walk_g = scale * config.noise.gyro_random_walk * std::sqrt(dt_s);
  const double walk_a = scale * config.noise.accel_random_walk * std::sqrt(dt_s);

  std::mt19937_64 rng(config.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Draws happen whatever the scale, so noisy and noise-free runs of one seed share biases.
  Eigen::Vector3d b_g = config.initial_b_g + config.initial_b_g_std * normal3(rng, n01);
  Eigen::Vector3d b_a = config.initial_b_a + config.initial_b_a_std * normal3(rng, n01);

  const Vibration vib(config.vibration, config.seed);
  const size_t n = static_cast<size_t>((t1_ns - t0_ns) / period_ns) + 1;
  SynthesizedImu out;
  out.imu.reserve(n);
  out.b_g.reserve(n);
  out.b_a.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    const TimeNs t_ns = t0_ns + static_cast<TimeNs>(k) * period_ns;
    ImuSample m = idealImu(traj.evaluate(t_ns), config.gravity_G);
    const Eigen::Vector3d n_g = normal3(rng, n01);
    const Eigen::Vector3d n_a = normal3(rng, n01);
    m.w_radps += b_g + sigma_g * n_g;
    m.a_mps2 += b_a + sigma_a * n_a;
    if (vib.on()) vib.add(nsToSec(t_ns - t0_ns), &m);
    out.imu.push_back(m);
    out.b_g.push_back(b_g);
    out.b_a.push_back(b_a);
    const Eigen::Vector3d w_g = normal3(rng, n01);
    const Eigen::Vector3d w_a = normal3(rng, n01);
    b_g += walk_g * w_g;
    b_a += walk_a * w_a;
  }
  return out;
}

std::vector<GroundTruthState> groundTruthAtImu(const Trajectory& traj, const SynthesizedImu& imu) {
  std::vector<GroundTruthState> rows;
  rows.reserve(imu.imu.size());
  for (size_t k = 0; k < imu.imu.size(); ++k) {
    rows.push_back(groundTruthRow(traj, imu.imu[k].t_ns, imu.b_g[k], imu.b_a[k]));
  }
  return rows;
}

Expected<std::vector<GroundTruthState>> groundTruthAt(const Trajectory& traj,
                                                      const SynthesizedImu& imu,
                                                      const std::vector<TimeNs>& times_ns) {
  std::vector<GroundTruthState> rows;
  rows.reserve(times_ns.size());
  auto before = [](const ImuSample& s, TimeNs t) { return s.t_ns < t; };
  for (TimeNs t : times_ns) {
    if (imu.imu.empty() || t < imu.imu.front().t_ns || t > imu.imu.back().t_ns) {
      return makeError("groundTruthAt",
                       "time " + formatNsAsSeconds(t) + " s is outside the synthesized IMU span");
    }
    const size_t hi = static_cast<size_t>(
        std::lower_bound(imu.imu.begin(), imu.imu.end(), t, before) - imu.imu.begin());
    if (imu.imu[hi].t_ns == t) {
      rows.push_back(groundTruthRow(traj, t, imu.b_g[hi], imu.b_a[hi]));
      continue;
    }
    const size_t lo = hi - 1;
    const double s = static_cast<double>(t - imu.imu[lo].t_ns) /
                     static_cast<double>(imu.imu[hi].t_ns - imu.imu[lo].t_ns);
    rows.push_back(groundTruthRow(traj, t, (1 - s) * imu.b_g[lo] + s * imu.b_g[hi],
                                  (1 - s) * imu.b_a[lo] + s * imu.b_a[hi]));
  }
  return rows;
}

}  // namespace dsvio::sim
