#include "estimator/init/dynamic_initializer.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "core/rotation.hpp"
#include "estimator/init/dynamic_init_alignment.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/dynamic_initializer";

// Orientation and velocity in G from gravity in V: G is V turned by the least rotation that maps
// the gravity direction onto -z (yaw is unobservable; this fixes it).
struct GlobalState {
  Eigen::Matrix3d R_VtoG;
  Eigen::Matrix3d R_GtoI;
  Eigen::Vector3d v_IinG;
};

GlobalState toGlobal(const Eigen::Vector3d& g_V, const Eigen::Matrix3d& R_ItoV,
                     const Eigen::Vector3d& v_IinV) {
  GlobalState s;
  s.R_VtoG = Eigen::Quaterniond::FromTwoVectors(g_V.normalized(), -Eigen::Vector3d::UnitZ())
                 .toRotationMatrix();
  s.R_GtoI = (s.R_VtoG * R_ItoV).transpose();
  s.v_IinG = s.R_VtoG * v_IinV;
  return s;
}

}  // namespace

DynamicInitializer::DynamicInitializer(const DynamicInitConfig& config, const DynamicInitRig& rig)
    : config_(config), rig_(rig) {
  vision_.min_depth_m = config.min_depth_m;
  vision_.max_depth_m = config.max_depth_m;
  vision_.max_stereo_error = config.max_stereo_error_px / rig.focal_px;
  vision_.inlier_threshold = config.inlier_threshold_px / rig.focal_px;
  vision_.ransac_iterations = config.ransac_iterations;
  vision_.min_inliers = config.min_inliers;
}

Status DynamicInitializer::addImu(const ImuSample& sample) {
  if (!sample.w_radps.allFinite() || !sample.a_mps2.allFinite()) {
    return makeError(kWhere, "non-finite IMU sample at " + formatNsAsSeconds(sample.t_ns));
  }
  if (!imu_.empty() && sample.t_ns <= imu_.back().t_ns) {
    return makeError(kWhere, "IMU sample at " + formatNsAsSeconds(sample.t_ns) +
                                 " is not after the previous one");
  }
  imu_.push_back(sample);
  // Keep what the frames need (and a bounded amount without frames).
  const TimeNs keep_ns = secToNs(config_.window_s + 2.0 * config_.max_frame_gap_s + 1.0);
  const TimeNs oldest_needed = frames_.empty()
                                   ? sample.t_ns - keep_ns
                                   : std::min(frames_.front().frame.t_ns, sample.t_ns - keep_ns);
  while (imu_.size() > 2 && imu_[1].t_ns <= oldest_needed) imu_.pop_front();
  return Status::ok();
}

void DynamicInitializer::addFrame(const FeatureMeasurements& frame) {
  Entry e;
  e.frame = triangulateStereo(frame, rig_.T_C0toC1, vision_);
  ++frames_added_;
  if (!frames_.empty() && frame.t_ns <= frames_.back().frame.t_ns) {
    return;  // out of order: ignored
  }
  if (frames_.empty()) {
    e.why_broken = "first frame";
  } else if (nsToSec(frame.t_ns - frames_.back().frame.t_ns) > config_.max_frame_gap_s) {
    e.why_broken = fmt::format("a {:.3f} s gap between frames",
                               nsToSec(frame.t_ns - frames_.back().frame.t_ns));
  } else {
    auto rel = relativePose(frames_.back().frame, e.frame, rig_.T_C0toC1, vision_,
                            config_.seed * 0x9E3779B97F4A7C15ULL + frames_added_);
    if (rel) {
      e.from_previous = *rel;
    } else {
      e.why_broken = rel.message();
    }
  }
  frames_.push_back(std::move(e));
  const TimeNs keep_ns = secToNs(config_.window_s + config_.max_frame_gap_s);
  while (frames_.size() > 2 && frame.t_ns - frames_[1].frame.t_ns >= keep_ns) frames_.pop_front();
}

void DynamicInitializer::clear() {
  imu_.clear();
  frames_.clear();
}

Expected<DynamicInitResult> DynamicInitializer::tryInitialize() {
  if (frames_.size() < 2) return makeError(kWhere, "no tracked frames yet");
  // The newest unbroken chain of relative poses, and its part spanning window_s.
  size_t chain = frames_.size() - 1;
  while (chain > 0 && frames_[chain].from_previous) --chain;
  const TimeNs t_new = frames_.back().frame.t_ns;
  const TimeNs window_ns = secToNs(config_.window_s) - 1'000'000;  // 1 ms slack for jitter
  if (t_new - frames_[chain].frame.t_ns < window_ns) {
    return makeError(kWhere,
                     fmt::format("need {:.2f} s of frames with relative poses, have {:.2f} s{}",
                                 config_.window_s, nsToSec(t_new - frames_[chain].frame.t_ns),
                                 chain > 0 ? " (broken: " + frames_[chain].why_broken + ")" : ""));
  }
  size_t first = chain;
  while (first + 1 < frames_.size() && t_new - frames_[first + 1].frame.t_ns >= window_ns) ++first;
  const int n = static_cast<int>(frames_.size() - first);
  if (n < config_.min_frames) {
    return makeError(kWhere, fmt::format("{} frames in {:.2f} s (need {})", n, config_.window_s,
                                         config_.min_frames));
  }

  AlignmentInput in;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double travel = 0.0;
  for (size_t k = first; k < frames_.size(); ++k) {
    if (k > first) {
      const RelativePose& rel = *frames_[k].from_previous;  // C_{k-1} to C_k
      p -= R * rel.R_AtoB.transpose() * rel.p_AinB;
      R = orthonormalize(R * rel.R_AtoB.transpose());
      in.relative.push_back(rel);
    }
    in.t_ns.push_back(frames_[k].frame.t_ns);
    in.R_C0toV.push_back(R);
    in.p_C0inV.push_back(p);
    travel = std::max(travel, p.norm());  // net: a sum of steps would grow with noise at rest
  }
  if (config_.min_travel_m > 0 && travel < config_.min_travel_m) {
    return makeError(kWhere,
                     fmt::format("too little motion: the camera moved {:.3f} m in {:.2f} s "
                                 "(need {:.3f} m)",
                                 travel, nsToSec(t_new - in.t_ns.front()), config_.min_travel_m));
  }
  in.imu.assign(imu_.begin(), imu_.end());

  AlignmentConfig acfg;
  acfg.T_C0toI = rig_.T_C0toI;
  acfg.noise = rig_.imu_noise;
  acfg.gravity_mps2 = rig_.gravity_mps2;
  acfg.sigma_accel_bias_prior_mps2 = config_.sigma_accel_bias_prior_mps2;
  acfg.sigma_gyro_bias_prior_radps = config_.sigma_gyro_bias_prior_radps;
  const auto a = alignVisualInertial(in, acfg);
  if (!a) return a.error();

  const double g_free = a->g_V_free.norm();
  if (std::abs(g_free - rig_.gravity_mps2) > config_.max_gravity_error_mps2) {
    return makeError(kWhere,
                     fmt::format("the fit's gravity is {:.2f} m/s² (expected {:.2f} ± "
                                 "{:.2f}): inconsistent vision and IMU",
                                 g_free, rig_.gravity_mps2, config_.max_gravity_error_mps2));
  }
  if (a->chi2_per_dof > config_.max_chi2_per_dof) {
    return makeError(kWhere, fmt::format("poor fit: χ²/dof {:.1f} (max {:.1f})", a->chi2_per_dof,
                                         config_.max_chi2_per_dof));
  }

  // State at the newest frame and its covariance, [δθ, v_G, b_a] by numeric differentiation of
  // the map from [v_newest, w, b_a] (the alignment's error parameters).
  const Eigen::Matrix3d& R_ItoV = a->R_ItoV.back();
  const Eigen::Vector3d& v_V = a->v_IinV.back();
  const GlobalState s = toGlobal(a->g_V, R_ItoV, v_V);
  Eigen::Matrix<double, 9, 8> J = Eigen::Matrix<double, 9, 8>::Zero();
  constexpr double kEps = 1e-6;
  for (int c = 0; c < 5; ++c) {
    Eigen::Vector3d v = v_V, g = a->g_V;
    if (c < 3) {
      v(c) += kEps;
    } else {
      g = rig_.gravity_mps2 * (a->g_V / rig_.gravity_mps2 + a->B.col(c - 3) * kEps).normalized();
    }
    const GlobalState sp = toGlobal(g, R_ItoV, v);
    J.block<3, 1>(0, c) = -logSO3(sp.R_GtoI * s.R_GtoI.transpose()) / kEps;
    J.block<3, 1>(3, c) = (sp.v_IinG - s.v_IinG) / kEps;
  }
  // A change of the gravity estimate also turns the least-angle yaw: take that out, so that the
  // yaw error is the fixed gauge alone (σ_yaw below), uncorrelated with the tilt. Turning G by α
  // about z adds α·up_I to δθ and α·(z × v_G) to the velocity.
  const Eigen::Vector3d up_I = s.R_GtoI.col(2);
  for (int c = 3; c < 5; ++c) {
    const double alpha = up_I.dot(J.block<3, 1>(0, c));
    J.block<3, 1>(0, c) -= alpha * up_I;
    J.block<3, 1>(3, c) -= alpha * Eigen::Vector3d::UnitZ().cross(s.v_IinG);
  }
  J.block<3, 3>(6, 5) = Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 9, 9> C = J * a->cov_v_w_ba * J.transpose();
  Mat15 P = Mat15::Zero();
  const int off[3] = {kOffTheta, kOffV, kOffBa};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) P.block<3, 3>(off[i], off[j]) = C.block<3, 3>(3 * i, 3 * j);
  }
  P.block<3, 3>(kOffBg, kOffBg) = a->cov_bg;
  P.block<3, 3>(kOffP, kOffP) =
      config_.sigma_position_m * config_.sigma_position_m * Eigen::Matrix3d::Identity();
  P.block<3, 3>(kOffTheta, kOffTheta) +=
      std::pow(config_.sigma_yaw_rad, 2) * up_I * up_I.transpose();
  P *= config_.covariance_inflation;
  P = 0.5 * (P + P.transpose()).eval();

  const double tilt_sigma =
      std::sqrt(std::max(0.0, P.block<3, 3>(kOffTheta, kOffTheta).trace() -
                                  up_I.dot(P.block<3, 3>(kOffTheta, kOffTheta) * up_I)));
  const double v_sigma = std::sqrt(P.block<3, 3>(kOffV, kOffV).trace());
  if (tilt_sigma > config_.max_tilt_sigma_rad || v_sigma > config_.max_velocity_sigma_mps) {
    return makeError(kWhere, fmt::format("too uncertain: tilt σ {:.4f} rad (max {:.4f}), velocity "
                                         "σ {:.3f} m/s (max {:.3f})",
                                         tilt_sigma, config_.max_tilt_sigma_rad, v_sigma,
                                         config_.max_velocity_sigma_mps));
  }

  DynamicInitResult r;
  r.t_ns = t_new;
  r.q_GtoI = rotToJpl(s.R_GtoI);
  r.b_g = a->b_g;
  r.b_a = a->b_a;
  r.v_IinG = s.v_IinG;
  r.p_IinG = s.R_VtoG * (a->p_IinV.back() - a->p_IinV.front());
  r.P0 = P;
  r.window_s = nsToSec(t_new - in.t_ns.front());
  r.frames = n;
  r.travel_m = travel;
  r.gravity_free_mps2 = g_free;
  r.chi2_per_dof = a->chi2_per_dof;
  r.summary = fmt::format(
      "{} frames over {:.2f} s, travel {:.2f} m, speed {:.2f} m/s, |g| fit {:.3f} m/s², χ²/dof "
      "{:.2f} (gyro {:.2f}), tilt σ {:.2f}°, b_g [{:.4f} {:.4f} {:.4f}] rad/s",
      n, r.window_s, travel, r.v_IinG.norm(), g_free, a->chi2_per_dof, a->gyro_chi2_per_dof,
      tilt_sigma * kRadToDeg, r.b_g.x(), r.b_g.y(), r.b_g.z());
  return r;
}

}  // namespace dsvio::estimator
