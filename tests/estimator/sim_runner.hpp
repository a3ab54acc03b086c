// Runs the MsckfEstimator on a SimData sequence (IMU and frames merged in time order) and records
// the true error and the filter's covariance after every frame.
#pragma once

#include <cstdlib>
#include <vector>

#include "estimator/msckf/msckf_estimator.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator::test {

// An integer from the environment (Monte-Carlo sizes), or the fallback.
inline int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

struct FrameError {
  TimeNs t_ns = 0;
  Eigen::Vector3d dtheta = Eigen::Vector3d::Zero();  // δθ with R_true = (I - [δθ]×) R̂
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();      // p_true - p̂
  Mat6 P = Mat6::Identity();                         // [δθ, p̃] covariance
  int landmarks = 0;                                 // SLAM landmarks in the state
  // With online calibration: the true error of the calibration states the filter holds, in the
  // state order [δt | δθ_ext, p̃_C0inI | cam0 δk, cam1 δk | δθ_s, p̃_C0inC1], and their covariance.
  Eigen::VectorXd calib_error;
  Eigen::MatrixXd calib_P;
  double neesOrientation() const;
  double neesPosition() const;
  double neesCalib() const;  // 0 without calibration states
  // NEES of the calibration block [start, start + n) alone.
  double neesCalibBlock(int start, int n) const;
};

struct RunResult {
  std::vector<FrameError> errors;
  EstimatorStats stats;
  CalibEstimate calib;  // the estimator's calibration report at the end
  int failed_frames = 0;
  double ate_rmse_m = 0.0;  // without alignment (the filter starts at the truth)
  double final_position_error_m = 0.0;
};

// Monte-Carlo ANEES over runs of equal length: each frame's NEES averaged over the runs, then
// over the frames.
class AneesAccumulator {
 public:
  explicit AneesAccumulator(int runs) : runs_(runs) {}
  void add(const RunResult& r);
  double orientation() const { return overFrames(orientation_); }
  double position() const { return overFrames(position_); }
  double calib() const { return overFrames(calib_); }

 private:
  double overFrames(const std::vector<double>& per_frame) const;
  int runs_;
  std::vector<double> orientation_, position_, calib_;
};

// The simulated rig: its IMU noise, extrinsics (the prior, with calibration errors simulated) and
// focal length.
RigModel rigFor(const SimData& sim);
// The default settings with the simulation's gravity and image noise.
MsckfConfig configFor(const SimData& sim);
// A small initial covariance (1 mrad, 1e-3 rad/s, 2 cm/s, 0.02 m/s², 1 cm; 1σ).
Mat15 smallInitialCovariance();

// init_seed != 0 draws the initial error from P0 (the filter then starts at truth ⊞ error).
RunResult runOnSim(const SimData& sim, const MsckfConfig& config, const RigModel& rig,
                   const Mat15& P0, std::uint64_t init_seed);
// On the simulated rig (rigFor(sim)).
inline RunResult runOnSim(const SimData& sim, const MsckfConfig& config, const Mat15& P0,
                          std::uint64_t init_seed) {
  return runOnSim(sim, config, rigFor(sim), P0, init_seed);
}

}  // namespace dsvio::estimator::test
