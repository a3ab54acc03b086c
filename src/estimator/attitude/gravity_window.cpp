#include "estimator/attitude/gravity_window.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::estimator {

void GravityWindow::clear() {
  n_ = 0;
  sum_G_.setZero();
  sum_b_G_.setZero();
  history_.clear();
}

std::optional<WindowedGravity> GravityWindow::add(const ImuSample& sample,
                                                  const Eigen::Matrix3d& R_GtoI,
                                                  const Eigen::Vector3d& b_a) {
  if (!sample.a_mps2.allFinite() || !R_GtoI.allFinite() || !b_a.allFinite()) return std::nullopt;
  if (n_ == 0) first_ns_ = sample.t_ns;
  last_ns_ = sample.t_ns;
  sum_G_ += R_GtoI.transpose() * sample.a_mps2;
  sum_b_G_ += R_GtoI.transpose() * b_a;
  ++n_;
  const double span_s = nsToSec(last_ns_ - first_ns_);
  if (span_s + 1e-9 < config_.window_s) return std::nullopt;

  const int n = n_;
  const Eigen::Vector3d mean_G = sum_G_ / n;
  const Eigen::Vector3d d_G = (sum_G_ - sum_b_G_) / n - Eigen::Vector3d(0, 0, gravity_mps2_);
  n_ = 0;
  sum_G_.setZero();
  sum_b_G_.setZero();

  // Second moment of the previous windows' deviations (this window's own is left out, so that
  // the noise does not depend on the error it is to describe).
  const TimeNs keep_from = sample.t_ns - secToNs(config_.history_s);
  while (!history_.empty() && history_.front().t_ns < keep_from) history_.pop_front();
  const bool history_ready =
      !history_.empty() && nsToSec(sample.t_ns - history_.front().t_ns) >= 0.5 * config_.history_s;
  Eigen::Vector3d mean_d = Eigen::Vector3d::Zero();
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const Deviation& h : history_) {
    mean_d += h.d_G;
    M += h.d_G * h.d_G.transpose();
  }
  if (!history_.empty()) {
    mean_d /= static_cast<double>(history_.size());
    M /= static_cast<double>(history_.size());
  }
  // M = C + m mᵀ: the part that varies (correlated over correlation_s) and the part that
  // persisted over the whole history (a bias error, a slow acceleration: correlated over at least
  // history_s).
  const Eigen::Matrix3d persistent = mean_d * mean_d.transpose();
  const Eigen::Matrix3d varying = M - persistent;
  history_.push_back({sample.t_ns, d_G});
  if (!history_ready) return std::nullopt;

  WindowedGravity w;
  w.t_ns = sample.t_ns;
  w.samples = n;
  w.z_mps2 = R_GtoI * mean_G;
  if (std::abs(w.z_mps2.norm() - gravity_mps2_) > config_.gate_mps2) {
    ++gated_;
    return std::nullopt;
  }
  // The window's duration: N samples of the mean interval (one sample: the nominal 200 Hz).
  const double duration_s = n > 1 ? span_s * n / (n - 1) : 0.005;
  const double window_s = std::max(config_.window_s, duration_s);
  const double K_varying = std::max(1.0, config_.correlation_s / window_s);
  const double K_persistent = std::max(1.0, config_.history_s / window_s);
  w.R = R_GtoI * (K_varying * varying + K_persistent * persistent) * R_GtoI.transpose() +
        accel_noise_density_ * accel_noise_density_ / duration_s * Eigen::Matrix3d::Identity();
  w.R = 0.5 * (w.R + w.R.transpose());
  return w;
}

}  // namespace dsvio::estimator
