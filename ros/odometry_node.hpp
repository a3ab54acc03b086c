// The dsvio ROS1 node: stereo images (sensor_msgs/Image mono8, paired by identical header stamps)
// and IMU (sensor_msgs/Imu) in, pipeline::Odometry in the middle, and out:
//   ~odometry  nav_msgs/Odometry, IMU pose in the world frame with covariance
//   ~odometry_imu  nav_msgs/Odometry at IMU rate: the filter's mean propagated from the last
//              frame to every IMU message (pipeline/imu_rate_pose.hpp), for control loops; no
//              covariance. Parameter imu_rate (true) turns it off.
//   ~path      nav_msgs/Path of the poses so far (bounded, see path_max_poses)
//   /tf        world -> imu (tf2_msgs/TFMessage, published directly: no tf2_ros needed)
//   ~tracks    the left image with the frame's feature counts drawn (the pipeline does not expose
//              the feature positions; see ros/README.md)
// Every stamp comes from the data (the frame's IMU-clock time), never from the wall clock.
//
// Parameters (private): calib (Kalibr camchain-imucam.yaml, required), imu_calib (Kalibr imu.yaml,
// default beside calib), config (the CLI's YAML config; optional), the estimator choices of
// `dsvio run` with the same values and precedence (pipeline/run_config.hpp): mode (smsckf | dsvio
// | paper), init (static | dynamic | auto; default: the mode's, static without one), attitude,
// clone_policy, online_calib, imu_noise, feature_noise; world_frame ("world"),
// imu_frame ("imu"), image_queue (200), imu_queue (2000), max_unpaired (20: images kept waiting for
// their partner per camera), path_max_poses (20000: beyond it the oldest tenth of ~path is
// dropped). Subscribed names (remap them): cam0/image_raw, cam1/image_raw, imu0.
#pragma once

#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>

#include "core/status.hpp"
#include "pipeline/odometry.hpp"
#include "ros_outputs.hpp"

namespace dsvio::ros1 {

struct NodeStats {
  std::uint64_t imu = 0, images = 0, frames = 0, outputs = 0, imu_rate_outputs = 0;
  std::uint64_t unpaired_dropped = 0, refused = 0;
};

class OdometryNode {
 public:
  // Reads the parameters and creates the odometry; errors name the parameter or file.
  static Expected<std::unique_ptr<OdometryNode>> create(ros::NodeHandle& nh,
                                                        ros::NodeHandle& private_nh);

  const NodeStats& stats() const { return stats_; }

 private:
  OdometryNode(pipeline::Odometry odometry, Frames frames);
  void subscribe(ros::NodeHandle& nh, ros::NodeHandle& private_nh, int image_queue, int imu_queue);
  void onImu(const sensor_msgs::ImuConstPtr& msg);
  void onImage(const sensor_msgs::ImageConstPtr& msg, int camera);
  void pairAndPush();
  void publishOutputs();

  pipeline::Odometry odometry_;
  Frames frames_;
  std::size_t max_unpaired_ = 20;
  std::size_t path_max_poses_ = 20000;
  TimeNs timeshift_ns_ = 0;               // calibration's t_imu = t_cam + shift
  std::map<TimeNs, ImageU8> pending_[2];  // left, right, by stamp
  std::map<TimeNs, ImageU8> track_left_;  // left images of frames pushed, until their output
  ros::Subscriber imu_sub_, image_sub_[2];
  ros::Publisher odometry_pub_, path_pub_, tf_pub_, tracks_pub_, imu_rate_pub_;
  bool imu_rate_ = true;
  nav_msgs::Path path_;
  NodeStats stats_;
};

}  // namespace dsvio::ros1
