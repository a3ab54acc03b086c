// The IMU's effective white-noise densities measured from its own stream: on a
// flying MAV the airframe's vibration makes the real gyro and accelerometer many times noisier at
// high frequency than the datasheet (Kalibr) densities, so a filter propagating with the datasheet
// Q trusts the IMU too much between frames. The meter gives the propagation the density the data
// shows, over a sliding window, never below the datasheet's.
//
// Why second differences: for samples y_k = s(t_k) + n_k at spacing h with white n_k of variance
// σ_d² = σ_c²/h (σ_c the continuous density, per √Hz), the second difference
//   d_k = y_{k+1} - 2 y_k + y_{k-1} = s''(t_k) h² + (n_{k+1} - 2 n_k + n_{k-1})
// has E[d_k²] = s''² h⁴ + 6 σ_c²/h, so σ_c² ≈ h d_k² / 6. A first difference leaks the motion in
// at s' h (angular acceleration × 5 ms: tens of times the gyro noise on EuRoC's V1 flights); the
// second leaks s'' h², e.g. 20 rad/s³ × (5 ms)² = 5e-4 rad/s against √6 σ_c/√h = 6e-3 rad/s at the
// datasheet density, i.e. under 1 % of the variance; higher orders buy nothing at 200 Hz.
// Triples with unequal spacing (a dropped sample) are skipped, so a gap is not read as noise.
//
// The window: a mean of N terms d_k² has a relative spread of √(35/(9 N)) (neighbouring d_k share
// samples): over 2 s at 200 Hz σ_c is within ±5 % per axis, while the vibration level changes with
// the motors' state (take-off) within about a second; on the real-IMU replays windows from under a
// second to several give the same trajectory, so 2 s. Per axis, because the vibration is not
// isotropic (a flying MAV's axes differ several-fold, docs/imu_noise.md): an RMS would inflate the
// quiet axes. What the white model cannot say: part of this
// spread sits near the Nyquist rate and cancels over a frame's integration (the gyro against the
// ground truth's rate reads less), so the measured density bounds the effective one from above;
// on the replays it is still much the better model (docs/imu_noise.md).
// Deterministic: plain sums over a ring of the window's terms, recomputed when the ring turns over.
#pragma once

#include <deque>

#include "core/types.hpp"

namespace dsvio::estimator {

struct ImuNoiseMeterConfig {
  bool enabled = false;     // off: the propagation uses the configured densities
  double window_s = 2.0;    // sliding window of the measurement
  double min_span_s = 0.5;  // less data than this: the configured densities
  bool per_axis = true;     // densities per IMU axis (the vibration is not isotropic), else RMS
};

class ImuNoiseMeter {
 public:
  explicit ImuNoiseMeter(const ImuNoiseMeterConfig& config = {});

  // Samples in time order (older or equal stamps and non-finite samples are ignored).
  void add(const ImuSample& sample);
  // The measured continuous-time densities per IMU axis, or false before min_span_s of usable data.
  bool measuredPerAxis(Eigen::Vector3d* gyro_density, Eigen::Vector3d* accel_density) const;
  // The same as the RMS over the three axes.
  bool measured(double* gyro_density, double* accel_density) const;
  // `datasheet` with its white-noise densities raised to the measured RMS ones (random walks kept).
  ImuNoise effective(const ImuNoise& datasheet) const;
  // Per axis: max(datasheet density, measured density on that axis); the datasheet's before
  // min_span_s or when disabled.
  void effectivePerAxis(const ImuNoise& datasheet, Eigen::Vector3d* gyro_density,
                        Eigen::Vector3d* accel_density) const;
  double spanS() const;

 private:
  struct Term {
    TimeNs t_ns;
    Eigen::Vector3d gyro;   // h d_ω² / 6 per axis: estimates σ_c,g² on that axis
    Eigen::Vector3d accel;  // the same for the accelerometer
  };
  void recomputeSums();

  ImuNoiseMeterConfig config_;
  ImuSample prev2_, prev1_;
  int have_ = 0;  // samples in prev2_/prev1_
  std::deque<Term> terms_;
  Eigen::Vector3d sum_gyro_ = Eigen::Vector3d::Zero(), sum_accel_ = Eigen::Vector3d::Zero();
  int since_recompute_ = 0;
};

}  // namespace dsvio::estimator
