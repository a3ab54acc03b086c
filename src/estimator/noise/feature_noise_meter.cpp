#include "estimator/noise/feature_noise_meter.hpp"

#include <algorithm>
#include <cmath>

namespace dsvio::estimator {

FeatureNoiseMeter::FeatureNoiseMeter(const FeatureNoiseMeterConfig& config, double configured_sigma)
    : config_(config),
      configured_sigma2_(configured_sigma * configured_sigma),
      sigma2_(configured_sigma2_) {}

void FeatureNoiseMeter::addFeature(double r_squared, int rows) {
  if (!config_.enabled || rows <= 0 || !std::isfinite(r_squared) || r_squared < 0.0) return;
  current_.r_squared += r_squared;
  current_.rows += rows;
}

void FeatureNoiseMeter::endFrame() {
  if (!config_.enabled || current_.rows == 0) return;
  window_.push_back(current_);
  current_ = FrameSums{};
  while (static_cast<int>(window_.size()) > std::max(1, config_.window_frames)) {
    window_.pop_front();
  }
  double r_squared = 0.0;
  long rows = 0;
  for (const FrameSums& f : window_) {
    r_squared += f.r_squared;
    rows += f.rows;
  }
  measuring_ = rows >= std::max(1, config_.min_rows);
  if (!measuring_) return;
  const double lo = config_.min_ratio * config_.min_ratio * configured_sigma2_;
  const double hi = config_.max_ratio * config_.max_ratio * configured_sigma2_;
  sigma2_ = std::clamp(r_squared / static_cast<double>(rows), lo, hi);
}

double FeatureNoiseMeter::sigma() const { return std::sqrt(sigma2_); }

}  // namespace dsvio::estimator
