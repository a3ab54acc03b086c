// The pose at IMU rate, for control loops: between frames the filter's state is only updated at
// the next frame, so this propagates a copy of the filter's mean (no covariance) from its state
// after the last processed frame through every IMU sample that has arrived since. Each frame
// restarts the copy from the filter; the filter itself is never touched.
//
// Same integration as the filter's propagation (estimator::propagateMean, the RK4 of the mean),
// the input at the state's time interpolated between the samples around it as the estimator
// does, so a prediction at a frame time equals the filter's propagated mean there.
#pragma once

#include <optional>

#include "core/types.hpp"
#include "estimator/state/msckf_types.hpp"

namespace dsvio::pipeline {

struct ImuRatePose {
  TimeNs t_ns = 0;  // the IMU sample's time
  Pose pose;        // q_ItoG (Hamilton), p_IinG
  Eigen::Vector3d v_IinG = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();  // body rate, gyro bias removed [rad/s]
};

class ImuRatePredictor {
 public:
  explicit ImuRatePredictor(double gravity_mps2);

  // Continue from the filter's state x; `last` is the IMU sample the filter consumed last (at or
  // before x.t_ns).
  void restart(const estimator::ImuState& x, const ImuSample& last);
  void stop();  // no state (not initialized, reset)
  bool active() const { return active_; }
  TimeNs timeNs() const { return x_.t_ns; }

  // Propagates the copy to sample.t_ns when it is after the copy's time (else nothing); true when
  // the copy is now at sample.t_ns.
  bool advance(const ImuSample& sample);
  ImuRatePose pose() const;  // the copy now (active() only)

 private:
  Eigen::Vector3d g_G_;
  bool active_ = false;
  estimator::ImuState x_;
  ImuSample last_;  // the sample the copy was last propagated with
};

}  // namespace dsvio::pipeline
