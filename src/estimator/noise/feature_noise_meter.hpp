// The image noise measured from the tracks themselves: every visual update weighs its
// rows with one feature σ, by default a guess (1 px). Real EuRoC tracks scatter by about half of
// that about their triangulated points, rendered ones by less, and the scatter changes with blur
// and texture. The meter gives the updates the σ the data shows, over a sliding window of frames,
// within bounds around the configured σ (as imu_noise_meter.hpp does for the IMU).
//
// What it measures: a feature's residual after the left-nullspace projection is r = H x̃ + n with
// n ~ N(0, σ² I) over its 4M - 3 rows (an orthonormal projection keeps white noise white), so
//   E[rᵀr] = tr(H P Hᵀ) + (4M - 3) σ²   and   σ_m² = Σ rᵀr / Σ rows  >=  σ²,
// an upper bound that also holds the clones' own error (as the IMU meter's density holds the
// motion it cannot cancel). Two choices, each measured (docs/feature_noise.md):
// - The bound, not the difference Σ (rᵀr - tr(H P Hᵀ)) / Σ rows: that one subtracts the filter's
//   covariance, which is conservative with the IMU noise measured from the data, and came out at
//   the lower bound on the replays, where it made the trajectory worse.
// - The sample passes a χ² gate at the configured σ, not at the meter's own value: gated by its own
//   estimate, the meter keeps only the residuals that agree with it and shrinks to its lower bound
//   (on the real clip and the replays alike).
// Deterministic: per-frame sums in a ring, summed afresh at each frame.
#pragma once

#include <deque>

namespace dsvio::estimator {

struct FeatureNoiseMeterConfig {
  bool enabled = false;    // off: the configured σ throughout
  int window_frames = 40;  // frames with features in the window (2 s at EuRoC's 20 Hz)
  int min_rows = 300;      // fewer residual rows in the window: the configured σ
  // The measured σ is kept within [min_ratio, max_ratio] × the configured one.
  double min_ratio = 0.25, max_ratio = 2.0;
};

class FeatureNoiseMeter {
 public:
  // configured_sigma: the σ per coordinate the updates use without the meter, in the residuals'
  // unit (the estimator's: normalized image coordinates).
  FeatureNoiseMeter(const FeatureNoiseMeterConfig& config, double configured_sigma);

  // One feature of the current frame that passed the gate at the configured σ: rᵀr of its rows.
  void addFeature(double r_squared, int rows);
  // Closes the current frame's sums into the window (frames without features leave it as it is).
  void endFrame();

  double sigma2() const { return sigma2_; }  // what the next updates use
  double sigma() const;
  bool measuring() const { return measuring_; }  // false while the configured σ is in use

 private:
  struct FrameSums {
    double r_squared = 0.0;
    long rows = 0;
  };
  FeatureNoiseMeterConfig config_;
  double configured_sigma2_;
  double sigma2_;
  bool measuring_ = false;
  FrameSums current_;
  std::deque<FrameSums> window_;
};

}  // namespace dsvio::estimator
