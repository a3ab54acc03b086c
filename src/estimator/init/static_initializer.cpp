#include "estimator/init/static_initializer.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/rotation.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/static_initializer";

struct Stillness {
  bool still = false;
  double gyro_std = 0.0, accel_norm_std = 0.0, accel_norm_mean = 0.0;
};

// Samples [begin, end) of `s`, in blocks of block_s.
template <typename Container>
Stillness stillness(const Container& s, size_t begin, size_t end, const StaticInitConfig& cfg,
                    double gravity_mps2) {
  Stillness out;
  std::vector<Eigen::Vector3d> gyro_means;
  std::vector<double> norm_means;
  size_t i = begin;
  while (i < end) {
    const TimeNs block_end = s[i].t_ns + static_cast<TimeNs>(std::llround(cfg.block_s * 1e9));
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double a = 0.0;
    int n = 0;
    for (; i < end && s[i].t_ns < block_end; ++i, ++n) {
      g += s[i].w_radps;
      a += s[i].a_mps2.norm();
    }
    // A trailing block cut short by the window end averages less of the vibration: skip it.
    const TimeNs dt_ns = (s[end - 1].t_ns - s[begin].t_ns) / static_cast<TimeNs>(end - begin);
    if (i == end && s[end - 1].t_ns + dt_ns < block_end && !gyro_means.empty()) break;
    gyro_means.push_back(g / n);
    norm_means.push_back(a / n);
  }
  const double nb = static_cast<double>(gyro_means.size());
  if (nb < 4) return out;  // too few blocks to judge
  Eigen::Vector3d gm = Eigen::Vector3d::Zero();
  double am = 0.0;
  for (size_t b = 0; b < gyro_means.size(); ++b) {
    gm += gyro_means[b] / nb;
    am += norm_means[b] / nb;
  }
  Eigen::Vector3d gv = Eigen::Vector3d::Zero();
  double av = 0.0;
  for (size_t b = 0; b < gyro_means.size(); ++b) {
    gv += (gyro_means[b] - gm).cwiseAbs2() / nb;
    av += (norm_means[b] - am) * (norm_means[b] - am) / nb;
  }
  out.gyro_std = std::sqrt(gv.maxCoeff());
  out.accel_norm_std = std::sqrt(av);
  out.accel_norm_mean = am;
  out.still = out.gyro_std <= cfg.max_gyro_std_radps &&
              out.accel_norm_std <= cfg.max_accel_norm_std_mps2 &&
              std::abs(am - gravity_mps2) <= cfg.max_gravity_error_mps2;
  return out;
}

// Index of the first sample at or after t.
template <typename Container>
size_t firstAtOrAfter(const Container& s, TimeNs t) {
  size_t lo = 0, hi = s.size();
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (s[mid].t_ns < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

template <typename Container>
Expected<StaticInitResult> initializeFrom(const Container& s, const StaticInitConfig& cfg,
                                          double gravity_mps2) {
  if (s.size() < 2) return makeError(kWhere, "not enough IMU data");
  const TimeNs t_end = s.back().t_ns;
  const TimeNs win_ns = static_cast<TimeNs>(std::llround(cfg.window_s * 1e9));
  if (t_end - s.front().t_ns < win_ns) {
    return makeError(kWhere, fmt::format("need {:.2f} s of IMU data, have {:.2f} s", cfg.window_s,
                                         nsToSec(t_end - s.front().t_ns)));
  }
  size_t begin = firstAtOrAfter(s, t_end - win_ns);
  const Stillness newest = stillness(s, begin, s.size(), cfg, gravity_mps2);
  if (!newest.still) {
    return makeError(kWhere, fmt::format("not still over the last {:.2f} s: gyro std {:.4f} rad/s "
                                         "(max {:.4f}), accel-norm std {:.3f} m/s² (max {:.3f}), "
                                         "|a| {:.3f} m/s²",
                                         cfg.window_s, newest.gyro_std, cfg.max_gyro_std_radps,
                                         newest.accel_norm_std, cfg.max_accel_norm_std_mps2,
                                         newest.accel_norm_mean));
  }
  // Extend backwards while the previous window is still too.
  const TimeNs max_ns = static_cast<TimeNs>(std::llround(cfg.max_window_s * 1e9));
  while (begin > 0) {
    const TimeNs t_from = std::max(s.front().t_ns, s[begin].t_ns - win_ns);
    if (t_end - t_from > max_ns) break;
    const size_t prev = firstAtOrAfter(s, t_from);
    if (!stillness(s, prev, begin, cfg, gravity_mps2).still) break;
    begin = prev;
  }

  Eigen::Vector3d w_mean = Eigen::Vector3d::Zero();
  const size_t n_used = s.size() - begin;
  const double n = static_cast<double>(n_used);
  for (size_t i = begin; i < s.size(); ++i) w_mean += s[i].w_radps / n;
  // "Still" is nearly still (a hand, a hovering airframe): the specific force of each sample is
  // turned into the newest sample's frame with the bias-free gyro before averaging, so that small
  // rotations during the stretch do not blur the tilt at the state's time. C_k: I_k to I_end.
  std::vector<Eigen::Vector3d> a_end(n_used);
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  Eigen::Vector3d a_mean = Eigen::Vector3d::Zero();
  for (size_t k = s.size(); k-- > begin;) {
    if (k + 1 < s.size()) {
      C = C * expSO3((s[k].w_radps - w_mean) * nsToSec(s[k + 1].t_ns - s[k].t_ns)).transpose();
    }
    a_end[k - begin] = C * s[k].a_mps2;
    a_mean += a_end[k - begin] / n;
  }
  // Velocity relative to its mean over the newest window, integrated from the specific force
  // minus its mean: the jitter the zero-velocity guess is wrong by (plus a little integrated
  // noise, which errs on the safe side).
  const size_t win_begin = firstAtOrAfter(s, t_end - win_ns);
  Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dv_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d dv_sq = Eigen::Vector3d::Zero(), a_win = Eigen::Vector3d::Zero();
  for (size_t k = win_begin; k < s.size(); ++k) a_win += a_end[k - begin];
  a_win /= static_cast<double>(s.size() - win_begin);
  for (size_t k = win_begin; k + 1 < s.size(); ++k) {
    dv += (a_end[k - begin] - a_win) * nsToSec(s[k + 1].t_ns - s[k].t_ns);
    dv_sum += dv;
    dv_sq += dv.cwiseAbs2();
  }
  const double nw = std::max<double>(1.0, static_cast<double>(s.size() - win_begin - 1));
  const Eigen::Vector3d dv_var = (dv_sq / nw - (dv_sum / nw).cwiseAbs2()).cwiseMax(0.0);
  // Spread of the specific force (block means, as in the stillness test): the mean's error.
  Eigen::Vector3d a_var = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& a : a_end) a_var += (a - a_mean).cwiseAbs2() / n;
  const double dur_s = std::max(nsToSec(t_end - s[begin].t_ns), 1e-3);
  const double blocks = std::max(1.0, dur_s / cfg.block_s);

  StaticInitResult r;
  r.t_ns = t_end;
  r.still_s = nsToSec(t_end - s[begin].t_ns);
  r.gyro_std_radps = newest.gyro_std;
  r.accel_norm_std_mps2 = newest.accel_norm_std;
  r.velocity_jitter_mps = std::sqrt(dv_var.sum());
  r.b_g = w_mean;
  // At rest a_m = R_GtoI (0 - g_G) + b_a = R_GtoI e_z · g: the mean is G's up axis seen in I.
  const Eigen::Matrix3d R_ItoG =
      Eigen::Quaterniond::FromTwoVectors(a_mean.normalized(), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  r.q_GtoI = rotToJpl(R_ItoG.transpose());

  // Suggested covariance. Tilt: accel bias / g (the dominant, unobservable-at-rest term) plus
  // the mean's error from the measured spread (vibration and jitter, over independent blocks at
  // best); gyro bias: white noise averaged over the stretch plus its walk; velocity: the prior plus
  // the jitter measured in I (turned into G below).
  const double tilt =
      std::sqrt(std::pow(cfg.sigma_accel_bias_mps2, 2) + a_var.maxCoeff() / blocks) / gravity_mps2;
  const double dur = std::max(r.still_s, 1e-3);
  const double bg = 3.0 * newest.gyro_std * std::sqrt(cfg.block_s / dur) + 1e-4;
  Vec15 sd;
  sd << tilt, tilt, tilt, bg, bg, bg, cfg.sigma_velocity_mps, cfg.sigma_velocity_mps,
      cfg.sigma_velocity_mps, cfg.sigma_accel_bias_mps2, cfg.sigma_accel_bias_mps2,
      cfg.sigma_accel_bias_mps2, cfg.sigma_position_m, cfg.sigma_position_m, cfg.sigma_position_m;
  Mat15 P = sd.cwiseAbs2().asDiagonal();
  P.block<3, 3>(kOffV, kOffV) += R_ItoG * dv_var.asDiagonal() * R_ItoG.transpose();
  // Yaw (about G's z, i.e. about the I-frame up axis) gets its own, small, σ.
  const Eigen::Vector3d up_I = R_ItoG.transpose().col(2);
  P.topLeftCorner<3, 3>() +=
      (cfg.sigma_yaw_rad * cfg.sigma_yaw_rad - tilt * tilt) * up_I * up_I.transpose();
  r.P0 = P;
  return r;
}

}  // namespace

Expected<StaticInitResult> staticInitialize(const std::vector<ImuSample>& samples,
                                            const StaticInitConfig& config, double gravity_mps2) {
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].w_radps.allFinite() || !samples[i].a_mps2.allFinite() ||
        (i > 0 && samples[i].t_ns <= samples[i - 1].t_ns)) {
      return makeError(kWhere, "sample " + std::to_string(i) + " is non-finite or out of order");
    }
  }
  return initializeFrom(samples, config, gravity_mps2);
}

Status StaticInitializer::addImu(const ImuSample& sample) {
  if (!sample.w_radps.allFinite() || !sample.a_mps2.allFinite()) {
    return makeError(kWhere, "non-finite IMU sample at " + formatNsAsSeconds(sample.t_ns));
  }
  if (!buffer_.empty() && sample.t_ns <= buffer_.back().t_ns) {
    return makeError(kWhere, "IMU sample at " + formatNsAsSeconds(sample.t_ns) +
                                 " is not after the previous one");
  }
  buffer_.push_back(sample);
  const TimeNs keep_ns = static_cast<TimeNs>(std::llround(config_.max_window_s * 1e9));
  while (buffer_.size() > 2 && sample.t_ns - buffer_.front().t_ns > keep_ns) buffer_.pop_front();
  return Status::ok();
}

Expected<StaticInitResult> StaticInitializer::tryInitialize() const {
  return initializeFrom(buffer_, config_, gravity_mps2_);
}

}  // namespace dsvio::estimator
