// Where the two stages meet: stage 1's gravity measurement applied inside stage 2 (the `joint`
// coupling, and the windowed form the cascade uses after each frame), and the cascade's write-back
// of stage 2's attitude into stage 1. These need both filters, so they live above both.
#pragma once

#include "core/status.hpp"
#include "core/types.hpp"
#include "estimator/attitude/attitude_filter.hpp"
#include "estimator/attitude/gravity_update.hpp"
#include "estimator/attitude/gravity_window.hpp"
#include "estimator/msckf/msckf_estimator.hpp"

namespace dsvio::estimator {

// Joint mode: after estimator.propagate(sample), applies the gated measurement of sample.a_mps2
// through MsckfEstimator::applyUpdate. Returns true when applied, false when gated out; an error
// when the estimator is not initialized, its time is not the sample's, or the update fails.
// sensor_sigma2 = accel_noise_density² / dt (see sensorVarianceFor).
Expected<bool> applyJointGravityUpdate(MsckfEstimator& estimator, const ImuSample& sample,
                                       double sensor_sigma2, const GravityUpdateConfig& config);

// The windowed measurement (gravity_window.hpp) inside stage 2: r = z̄ - (R̂ g_up + b̂_a), H over
// δθ and b̃_a as jointGravityMeasurement's, covariance m.R. The estimator's time must be m.t_ns.
Status applyWindowedGravityUpdate(MsckfEstimator& estimator, const WindowedGravity& m);

// Cascade write-back (DESIGN.md §4): stage 2's orientation, gyro bias and their 6×6 covariance
// block ([δθ, b̃_g] are the first six IMU error components) into stage 1, at stage 2's time;
// refused when stage 2 is behind stage 1 (write back after the frame's update, before the next IMU
// sample). Stage 2 may have extrapolated past the last IMU sample to the frame's time (real
// cameras are not on the IMU's clock grid: up to max_frame_extrapolation_s): stage 1 then moves
// to that time, so that its next step does not integrate that stretch a second time (keeping
// stage 1's time would add ω·(t_frame - t_imu) to the attitude at every frame).
Status writeBackFromStage2(const MsckfEstimator& stage2, AttitudeFilter* stage1);

}  // namespace dsvio::estimator
