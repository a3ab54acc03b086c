#include "sim/profiles.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace dsvio::sim {
namespace {

constexpr const char* kWhere = "makeProfile";
constexpr double kTwoPi = 6.283185307179586;

// One sinusoid A·sin(ω t + φ) and sums of them, with the bounds the generators rely on.
struct Wave {
  double amp, omega, phase;
};
using Waves = std::vector<Wave>;

double value(const Waves& ws, double t) {
  double s = 0.0;
  for (const Wave& w : ws) s += w.amp * std::sin(w.omega * t + w.phase);
  return s;
}
double rateBound(const Waves& ws) {
  double s = 0.0;
  for (const Wave& w : ws) s += std::abs(w.amp * w.omega);
  return s;
}
double accelBound(const Waves& ws) {
  double s = 0.0;
  for (const Wave& w : ws) s += std::abs(w.amp * w.omega * w.omega);
  return s;
}
double ampBound(const Waves& ws) {
  double s = 0.0;
  for (const Wave& w : ws) s += std::abs(w.amp);
  return s;
}
void scale(Waves* ws, double k) {
  for (Wave& w : *ws) w.amp *= k;
}

// Seeded waves: phase uniform in [0, 2π), frequency jittered by ±10 % so that seeds differ in
// more than phase yet stay within the designed band.
class WaveMaker {
 public:
  explicit WaveMaker(std::uint64_t seed) : rng_(seed) {}
  Waves make(std::initializer_list<std::pair<double, double>> amp_omega) {
    Waves ws;
    for (const auto& [amp, omega] : amp_omega) {
      const double jitter = 1.0 + 0.1 * (2.0 * unit_(rng_) - 1.0);
      ws.push_back({amp, omega * jitter, kTwoPi * unit_(rng_)});
    }
    return ws;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit_(rng_); }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
};

// Orientation from vehicle yaw/pitch/roll (x forward, y left, z up) and the EuRoC-like mount
// (I: x up, y right, z forward).
Eigen::Quaterniond orientation(double yaw, double pitch, double roll) {
  Eigen::Matrix3d R_ItoV;
  R_ItoV << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  const Eigen::Matrix3d R_VtoG = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  return Eigen::Quaterniond(R_VtoG * R_ItoV).normalized();
}

// |ω| bound for ZYX Euler angles: |ω|² = ψ̇² + θ̇² + φ̇² - 2 φ̇ ψ̇ sin θ.
double eulerRateBound(const Waves& yaw, const Waves& pitch, const Waves& roll) {
  const double Y = rateBound(yaw), P = rateBound(pitch), R = rateBound(roll);
  const double sin_pitch = std::sin(std::min(ampBound(pitch), 1.5));
  return std::sqrt(Y * Y + P * P + R * R + 2.0 * R * Y * sin_pitch);
}

// Time warp that eases from standstill into real time over ramp_s: τ' = smootherstep(x), so
// τ' and τ'' vanish at the start (C² with the hold) and τ' = 1 after the ramp.
double easeInTime(double t, double t_start, double ramp_s) {
  const double x = (t - t_start) / ramp_s;
  if (x <= 0.0) return t_start;
  if (x >= 1.0) return t_start + 0.5 * ramp_s + (t - t_start - ramp_s);
  return t_start + ramp_s * x * x * x * x * (x * (x - 3.0) + 2.5);  // ∫ smootherstep
}

struct Motion {
  Waves x, y, z, yaw, pitch, roll;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double yaw0 = 0.0;
  Pose at(double t) const {
    Pose p;
    p.p_IinG = centre + Eigen::Vector3d(value(x, t), value(y, t), value(z, t));
    p.q_ItoG = orientation(yaw0 + value(yaw, t), value(pitch, t), value(roll, t));
    return p;
  }
};

// EuRoC-like flight in an 8×6×3 m room: path within ±2.8 × ±1.9 × 1.5±0.55 m.
Motion mavMotion(std::uint64_t seed) {
  WaveMaker wm(seed);
  Motion m;
  m.centre = Eigen::Vector3d(0.0, 0.0, 1.5);
  m.x = wm.make({{2.0, 0.30}, {0.8, 0.71}});
  m.y = wm.make({{1.4, 0.37}, {0.5, 0.83}});
  m.z = wm.make({{0.4, 0.45}, {0.15, 1.1}});
  m.yaw0 = wm.uniform(-3.14159, 3.14159);
  m.yaw = wm.make({{0.9, 0.16}, {0.35, 0.43}});
  m.pitch = wm.make({{0.06, 0.5}, {0.03, 1.3}});
  m.roll = wm.make({{0.06, 0.55}, {0.03, 1.2}});
  return m;
}

// Up to 3 rad/s and 10 m/s²: waves scaled so that the analytic bounds stay just below.
Motion aggressiveMotion(std::uint64_t seed) {
  WaveMaker wm(seed);
  Motion m;
  m.centre = Eigen::Vector3d(0.0, 0.0, 1.5);
  m.x = wm.make({{2.2, 1.1}, {0.5, 2.9}});
  m.y = wm.make({{1.5, 1.3}, {0.35, 3.4}});
  m.z = wm.make({{0.4, 1.6}, {0.2, 4.1}});
  m.yaw0 = wm.uniform(-3.14159, 3.14159);
  m.yaw = wm.make({{1.35, 1.2}, {0.3, 2.7}});
  m.pitch = wm.make({{0.25, 1.7}, {0.07, 3.9}});
  m.roll = wm.make({{0.25, 1.9}, {0.06, 4.3}});
  const double a_bound = std::sqrt(std::pow(accelBound(m.x), 2) + std::pow(accelBound(m.y), 2) +
                                   std::pow(accelBound(m.z), 2));
  const double ka = std::min(1.0, 9.7 / a_bound);
  scale(&m.x, ka);
  scale(&m.y, ka);
  scale(&m.z, ka);
  // Scaling all angles by k <= 1 scales the Euler bound by at most k (sin(kθ) <= sin θ).
  const double kw = std::min(1.0, 2.9 / eulerRateBound(m.yaw, m.pitch, m.roll));
  scale(&m.yaw, kw);
  scale(&m.pitch, kw);
  scale(&m.roll, kw);
  return m;
}

// Walking with a hand-held rig around a 5.6 × 3.8 m ellipse at ~1 m/s: 1.8 Hz step bobbing and
// sway, looking around while walking.
std::function<Pose(double)> handheldMotion(std::uint64_t seed) {
  WaveMaker wm(seed);
  const double a = 2.8, b = 1.9, omega_walk = 0.38, omega_step = kTwoPi * 1.8;
  const Waves pace = wm.make({{0.25, 0.3}});
  const Waves bob = wm.make({{0.02, omega_step}});
  const Waves sway = wm.make({{0.015, 0.5 * omega_step}});
  const Waves look = wm.make({{0.5, 0.7}, {0.2, 1.9}});
  const Waves pitch = wm.make({{0.12, 0.9}, {0.03, omega_step}});
  const Waves roll = wm.make({{0.06, 0.6}, {0.04, 0.5 * omega_step}});
  const double theta0 = wm.uniform(0.0, kTwoPi);
  return [=](double t) {
    const double th = theta0 + omega_walk * t + value(pace, t);
    const Eigen::Vector3d radial(std::cos(th), std::sin(th), 0.0);
    Pose p;
    p.p_IinG = Eigen::Vector3d(a * std::cos(th), b * std::sin(th), 1.4 + value(bob, t)) +
               value(sway, t) * radial;
    const double heading = std::atan2(b * std::cos(th), -a * std::sin(th));  // path tangent
    p.q_ItoG = orientation(heading + value(look, t), value(pitch, t), value(roll, t));
    return p;
  };
}

// Exactly still for kStaticStartHoldS, then the mav flight with its clock eased in over 4 s
// (velocity = f'(τ)·τ', so speed and rate never exceed the mav's).
std::function<Pose(double)> staticStartMotion(std::uint64_t seed) {
  const Motion m = mavMotion(seed);
  const double t_hold = kStaticStartHoldS, ramp_s = 4.0;
  const Pose hold = m.at(t_hold);
  return [=](double t) {
    if (t <= t_hold) return hold;
    return m.at(easeInTime(t, t_hold, ramp_s));
  };
}

// A hand holding a rig "still": slow drift and physiological sway of a few mm (speeds 5-10 mm/s)
// and small rotations (~0.3°, rates ~0.01-0.02 rad/s), below 2.5 Hz (the simulator's 0.1 s
// spline knots keep up to there; faster tremor is sub-millimetre and left out).
Motion handJitter(WaveMaker& wm) {
  Motion j;
  for (Waves* axis : {&j.x, &j.y, &j.z})
    *axis = wm.make({{0.0020, 1.3}, {0.0006, 4.9}, {0.0002, 14.0}});
  for (Waves* axis : {&j.yaw, &j.pitch, &j.roll}) *axis = wm.make({{0.004, 1.1}, {0.0012, 6.0}});
  return j;
}

// Pose `b` moved by the small motion `j` at time t (translation and a rotation about G's axes).
Pose perturbed(const Pose& b, const Motion& j, double t) {
  const Eigen::Quaterniond dq(Eigen::AngleAxisd(value(j.yaw, t), Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(value(j.pitch, t), Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(value(j.roll, t), Eigen::Vector3d::UnitX()));
  Pose out;
  out.p_IinG = b.p_IinG + Eigen::Vector3d(value(j.x, t), value(j.y, t), value(j.z, t));
  out.q_ItoG = (dq * b.q_ItoG).normalized();
  return out;
}

// Held still by hand for kHandheldStillHoldS, then walking (handheld) with its clock eased in
// over 2 s; the hand's jitter stays on throughout.
std::function<Pose(double)> handheldStillMotion(std::uint64_t seed) {
  WaveMaker wm(seed ^ 0xA5A5A5A5ull);
  const Motion jitter = handJitter(wm);
  const auto walk = handheldMotion(seed);
  const double t_hold = kHandheldStillHoldS, ramp_s = 2.0;
  return [=](double t) { return perturbed(walk(easeInTime(t, t_hold, ramp_s)), jitter, t); };
}

// A MAV holding position at 1.5 m: slow position wander of ±2-3 cm (0.2-1 Hz, up to ~5 cm/s),
// attitude corrections of ±1° (0.5-2 Hz) and a slow yaw hold; the propellers shake the IMU.
Motion hoverMotion(std::uint64_t seed) {
  WaveMaker wm(seed);
  Motion m;
  m.centre = Eigen::Vector3d(0.0, 0.0, 1.5);
  m.x = wm.make({{0.020, 1.3}, {0.006, 4.5}});
  m.y = wm.make({{0.020, 1.6}, {0.006, 5.0}});
  m.z = wm.make({{0.010, 2.1}, {0.003, 6.3}});
  m.yaw0 = wm.uniform(-3.14159, 3.14159);
  m.yaw = wm.make({{0.02, 0.6}});
  m.pitch = wm.make({{0.012, 3.1}, {0.005, 9.0}});
  m.roll = wm.make({{0.012, 3.5}, {0.005, 10.0}});
  return m;
}

// Turning in place (a hand-held rig swept around, a robot spinning on the spot): yaw at 1.2-2
// rad/s from the first sample, small nods, and the hand's few-centimetre wander.
Motion rotateMotion(std::uint64_t seed) {
  WaveMaker wm(seed);
  Motion m;
  m.centre = Eigen::Vector3d(0.0, 0.0, 1.4);
  m.x = wm.make({{0.015, 1.7}, {0.005, 5.0}});
  m.y = wm.make({{0.015, 1.9}, {0.005, 5.5}});
  m.z = wm.make({{0.010, 2.3}});
  m.yaw0 = wm.uniform(-3.14159, 3.14159);
  m.yaw = wm.make({{0.25, 1.2}});  // plus the steady turn below
  m.pitch = wm.make({{0.10, 1.4}, {0.02, 5.0}});
  m.roll = wm.make({{0.05, 1.1}});
  return m;
}

std::vector<StampedPose> sample(double duration_s, const std::function<Pose(double)>& motion) {
  const TimeNs step_ns = static_cast<TimeNs>(std::llround(1e9 / kProfileRateHz));
  const long n = std::lround(duration_s * kProfileRateHz) + 1;
  std::vector<StampedPose> poses(static_cast<size_t>(n));
  for (long k = 0; k < n; ++k) {
    poses[k].t_ns = k * step_ns;
    poses[k].pose = motion(nsToSec(poses[k].t_ns));
  }
  return poses;
}

}  // namespace

const std::vector<ProfileInfo>& profileInfos() {
  static const std::vector<ProfileInfo> kInfos = {
      {"static-start", "2.5 s perfectly still hover, then eases into mav-like flight", 2.0, 1.5,
       0.6},
      {"mav", "EuRoC-like flight in an 8x6x3 m room: ~0.5-1 m/s, gentle yaw, small tilt", 2.0, 1.5,
       0.6},
      {"handheld", "walking ~1 m/s around a 5.6x3.8 m ellipse, step bobbing, looking around", 1.6,
       4.0, 2.0},
      {"aggressive", "fast flight up to 3 rad/s and 10 m/s^2 in an 8x6x3 m room", 6.0, 10.0, 3.0},
      {"handheld-still",
       "held still by hand for 5 s (5-10 mm/s jitter, ~0.3 deg wobble), then walks like handheld",
       1.6, 4.0, 2.0},
      {"hover",
       "a MAV holding position: +-2-3 cm wander, +-1 deg attitude corrections, propeller "
       "vibration on the IMU (0.3 m/s^2, 0.015 rad/s RMS per axis)",
       0.15, 0.5, 0.3, 0.3, 0.015},
      {"rotate", "turning in place at 1.2-2 rad/s with small nods and a few cm of wander", 0.15,
       0.5, 2.3},
  };
  return kInfos;
}

std::vector<std::string> profileNames() {
  std::vector<std::string> names;
  for (const ProfileInfo& info : profileInfos()) names.push_back(info.name);
  return names;
}

Expected<std::vector<StampedPose>> makeProfile(const std::string& name, double duration_s,
                                               std::uint64_t seed) {
  if (!std::isfinite(duration_s) || duration_s < 1.0 || duration_s > 86400.0) {
    return makeError(kWhere,
                     "duration " + std::to_string(duration_s) + " s is outside [1 s, 86400 s]");
  }
  if (name == "static-start") return sample(duration_s, staticStartMotion(seed));
  if (name == "mav") {
    const Motion m = mavMotion(seed);
    return sample(duration_s, [&m](double t) { return m.at(t); });
  }
  if (name == "handheld") return sample(duration_s, handheldMotion(seed));
  if (name == "handheld-still") return sample(duration_s, handheldStillMotion(seed));
  if (name == "hover") {
    const Motion m = hoverMotion(seed);
    return sample(duration_s, [&m](double t) { return m.at(t); });
  }
  if (name == "rotate") {
    const Motion m = rotateMotion(seed);
    constexpr double kTurnRadps = 1.6;
    return sample(duration_s, [&m](double t) {
      Motion turned = m;
      turned.yaw0 += kTurnRadps * t;
      return turned.at(t);
    });
  }
  if (name == "aggressive") {
    const Motion m = aggressiveMotion(seed);
    return sample(duration_s, [&m](double t) { return m.at(t); });
  }
  std::string known;
  for (const std::string& n : profileNames()) known += (known.empty() ? "" : ", ") + n;
  return makeError(kWhere, "unknown profile '" + name + "' (known: " + known + ")");
}

}  // namespace dsvio::sim
