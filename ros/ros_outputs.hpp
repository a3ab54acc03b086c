// OdometryOutput as ROS messages: nav_msgs/Odometry (IMU pose in the world frame, with
// covariance in ROS order and axes), a pose for nav_msgs/Path, the TF world -> imu, and the
// track image (the left image with the frame's feature counts and state drawn on it).
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Image.h>

#include <string>

#include "pipeline/odometry.hpp"

namespace dsvio::ros1 {

struct Frames {
  std::string world = "world";
  std::string imu = "imu";
};

// pose.covariance: [x y z, rot_x rot_y rot_z] with rotations about the world axes (the estimator's
// [δθ_I, p] is rotated: θ_G = R_ItoG δθ_I). twist: velocity in the imu frame (child_frame_id),
// covariance unknown (all zero; angular velocity not estimated, left zero).
nav_msgs::Odometry toOdometryMsg(const pipeline::OdometryOutput& out, const Frames& frames);
// The pose at IMU rate: pose, velocity and bias-corrected body rate in the IMU frame; no
// covariance (the prediction propagates the mean only; all zeros).
nav_msgs::Odometry toOdometryMsg(const pipeline::ImuRatePose& pose, const Frames& frames);
geometry_msgs::PoseStamped toPoseStamped(const pipeline::OdometryOutput& out, const Frames& frames);
geometry_msgs::TransformStamped toTransform(const pipeline::OdometryOutput& out,
                                            const Frames& frames);

// mono8 left image with a text line: features tracked/used and whether the filter is running.
sensor_msgs::Image trackImage(const ImageU8& left, const pipeline::OdometryOutput& out,
                              const std::string& frame_id);

}  // namespace dsvio::ros1
