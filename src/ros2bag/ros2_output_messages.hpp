// The ROS 2 messages dsvio writes (`dsvio run --mcap`), encoded as CDR (ros2bag/cdr_writer.hpp)
// without any ROS library: nav_msgs/msg/Odometry, tf2_msgs/msg/TFMessage, nav_msgs/msg/Path and
// sensor_msgs/msg/Image; and their schemas as rosbag2 stores them (encoding "ros2msg": the type's
// .msg definition, then each type it depends on once, after a line of 80 '=' and "MSG: pkg/msg/T").
//
// Poses are of the body frame (IMU, child frame) in the world frame: p_IinG and Hamilton q_ItoG.
// Covariances are in ROS order [x y z rotX rotY rotZ], rotations about the world's axes
// (rosPoseCovariance converts the estimator's). Stamps are int64 ns, written as sec + nanosec.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace dsvio::ros2 {

constexpr const char* kOdometryType = "nav_msgs/msg/Odometry";
constexpr const char* kTfMessageType = "tf2_msgs/msg/TFMessage";
constexpr const char* kPathType = "nav_msgs/msg/Path";
// kImageType ("sensor_msgs/msg/Image") is in ros2bag/ros2_messages.hpp.

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// A channel's `offered_qos_profiles` (the ros2 profile requires it), as rosbag2 in Humble records
// a reliable, volatile publisher; `ros2 bag play` offers its topics with it.
extern const char* const kOfferedQosReliableVolatile;

// The schema text of one of the four types above (empty for another name).
std::string ros2MessageDefinition(const std::string& type);

struct OdometryMsg {
  TimeNs t_ns = 0;
  std::string frame_id, child_frame_id;              // world, body
  Pose pose;                                         // body in world
  Matrix6d pose_covariance = Matrix6d::Zero();       // ROS order, world axes
  Eigen::Vector3d v_IinI = Eigen::Vector3d::Zero();  // twist: in the child frame
  Eigen::Vector3d w_IinI = Eigen::Vector3d::Zero();
  Matrix6d twist_covariance = Matrix6d::Zero();
};

// The estimator's pose covariance, [δθ_I (rotation error in the body frame), p_IinG], in ROS's
// order [p, θ_G] with θ_G = R_ItoG δθ_I.
Matrix6d rosPoseCovariance(const Eigen::Quaterniond& q_ItoG, const Matrix6d& P_thetaI_p);

std::vector<std::uint8_t> encodeOdometry(const OdometryMsg& msg);
// A TFMessage holding one transform: frame_id -> child_frame_id, the pose of child in frame.
std::vector<std::uint8_t> encodeTransform(TimeNs t_ns, const std::string& frame_id,
                                          const std::string& child_frame_id, const Pose& pose);
// A Path stamped with its last pose's time (or 0 when empty).
std::vector<std::uint8_t> encodePath(const std::string& frame_id,
                                     const std::vector<StampedPose>& poses);
// An 8-bit image: `channels` 1 (mono8) or 3 (rgb8), rows of `step` bytes.
std::vector<std::uint8_t> encodeImage(TimeNs t_ns, const std::string& frame_id, int width,
                                      int height, int channels, const std::uint8_t* pixels,
                                      std::size_t step);

}  // namespace dsvio::ros2
