// Analytic trajectories and rigid/similarity transforms for the eval tests.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

#include "core/time.hpp"
#include "core/types.hpp"
#include "eval/associate.hpp"

namespace dsvio::eval::test {

constexpr TimeNs kEpoch_ns = 1403636580000000000;  // EuRoC-like epoch stamps

using PoseFn = std::function<Pose(double t_s)>;

// Poses fn(k·dt) at stamps t0 + k·dt_ns, k = 0..n-1 (time argument in seconds since t0).
inline std::vector<StampedPose> sample(const PoseFn& fn, size_t n, TimeNs dt_ns,
                                       TimeNs t0_ns = kEpoch_ns, TimeNs offset_ns = 0) {
  std::vector<StampedPose> out(n);
  for (size_t k = 0; k < n; ++k) {
    const TimeNs rel = static_cast<TimeNs>(k) * dt_ns + offset_ns;
    out[k].t_ns = t0_ns + rel;
    out[k].pose = fn(nsToSec(rel));
  }
  return out;
}

inline Eigen::Quaterniond rotVec(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  if (a == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, theta / a));
}

// A smooth 3-D figure (not planar), orientation turning about a varying axis.
inline Pose wavyPose(double t) {
  Pose p;
  p.p_IinG = Eigen::Vector3d(3.0 * std::cos(0.31 * t), 2.0 * std::sin(0.43 * t),
                             1.0 + 0.6 * std::sin(0.71 * t));
  p.q_ItoG = rotVec(Eigen::Vector3d(0.2 * std::sin(0.5 * t), 0.15 * std::cos(0.3 * t), 0.4 * t));
  return p;
}

// Pairs with ground truth = estimate = poses.
inline std::vector<PosePair> selfPairs(const std::vector<StampedPose>& poses) {
  std::vector<PosePair> pairs;
  for (const StampedPose& s : poses) pairs.push_back({s.t_ns, s.pose, s.pose});
  return pairs;
}

// p -> s·R·p + t applied to a pose (orientation rotated by R only).
inline Pose transformPose(const Pose& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                          double s = 1.0) {
  Pose out;
  out.p_IinG = s * R * p.p_IinG + t;
  out.q_ItoG = Eigen::Quaterniond(R * p.q_ItoG.toRotationMatrix());
  return out;
}

inline Eigen::Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
inline Eigen::Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

}  // namespace dsvio::eval::test
