// `dsvio run --mcap OUT.mcap`: the run's outputs as a ROS 2 bag (MCAP, profile ros2, CDR) that
// Foxglove and `ros2 bag play` open: /dsvio/odometry (nav_msgs/msg/Odometry, one per pose, at the
// frame's stamp: the pose with its covariance in ROS order, the velocity in the body frame as the
// twist; angular velocity and the twist's covariance are not estimated and left zero), /tf
// (tf2_msgs/msg/TFMessage, world -> body), /dsvio/path (nav_msgs/msg/Path, the trajectory so far
// every `path_every_poses` poses and once at the end, thinned to at most `path_max_poses` evenly
// spaced poses and the last, so a long run's file stays bounded) and /dsvio/track_image
// (sensor_msgs/msg/Image rgb8: the left image with the tracked features and their trails drawn,
// frontend/track_drawing; every `image_every_poses` poses, 0: none). Messages are built by
// ros2bag/ros2_output_messages and written by ros2bag/mcap_writer, atomically (no file unless the
// run succeeds).
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "frontend/track_drawing.hpp"
#include "pipeline/odometry.hpp"
#include "ros2bag/mcap_writer.hpp"

namespace dsvio::app {

struct McapOutputOptions {
  std::filesystem::path path;
  std::size_t path_every_poses = 20;
  std::size_t path_max_poses = 1000;
  std::size_t image_every_poses = 1;  // 0: no track images (needs Odometry::enableTrackedFrames)
  std::string world_frame = "world";
  std::string body_frame = "imu";
  std::string camera_frame = "cam0";
};

class RunMcapOutput {
 public:
  static Expected<std::unique_ptr<RunMcapOutput>> open(const McapOutputOptions& options,
                                                       const StereoRigCalibration& rig);
  // One output with a pose (initialized).
  Status add(const pipeline::OdometryOutput& out);
  // The final path, the summary; renames the file into place.
  Status close();
  std::uint64_t messages() const { return writer_->messages(); }

 private:
  RunMcapOutput(const McapOutputOptions& options, const StereoRigCalibration& rig);
  Status writePath();

  McapOutputOptions options_;
  frontend::TrackDrawer drawer_;
  std::unique_ptr<ros2::McapWriter> writer_;
  std::uint16_t odometry_ = 0, tf_ = 0, path_ = 0, image_ = 0;
  std::vector<StampedPose> poses_;
  std::size_t poses_at_last_path_ = 0;
};

}  // namespace dsvio::app
