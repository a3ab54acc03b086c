#include "odometry_node.hpp"

#include <nav_msgs/Path.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <utility>

#include "frontend/stereo_tracker.hpp"
#include "io/calibration_yaml.hpp"
#include "pipeline/run_config.hpp"
#include "rosbag/bag_messages.hpp"

namespace dsvio::ros1 {

Expected<std::unique_ptr<OdometryNode>> OdometryNode::create(ros::NodeHandle& nh,
                                                             ros::NodeHandle& private_nh) {
  std::string calib, imu_calib, config_file;
  Frames frames;
  int image_queue = 200, imu_queue = 2000, max_unpaired = 20, path_max_poses = 20000;
  private_nh.param<std::string>("calib", calib, "");
  private_nh.param<std::string>("imu_calib", imu_calib, "");
  private_nh.param<std::string>("config", config_file, "");
  private_nh.param<std::string>("world_frame", frames.world, frames.world);
  private_nh.param<std::string>("imu_frame", frames.imu, frames.imu);
  private_nh.param("image_queue", image_queue, image_queue);
  private_nh.param("imu_queue", imu_queue, imu_queue);
  private_nh.param("max_unpaired", max_unpaired, max_unpaired);
  private_nh.param("path_max_poses", path_max_poses, path_max_poses);
  bool imu_rate = true;
  private_nh.param("imu_rate", imu_rate, imu_rate);
  const std::string ns = private_nh.getNamespace();
  if (calib.empty()) {
    return makeError(ns + "/calib", "parameter missing: a Kalibr camchain-imucam.yaml is required");
  }
  if (image_queue < 1 || imu_queue < 1 || max_unpaired < 1 || path_max_poses < 1) {
    return makeError(ns,
                     "image_queue, imu_queue, max_unpaired and path_max_poses must be positive");
  }
  io::CalibrationFiles files;
  files.camchain = calib;
  files.imu_yaml = imu_calib;
  auto rig = io::loadCalibration(std::filesystem::path(), files);
  if (!rig) return rig.error();
  // The estimator choices as `dsvio run`'s flags (mode, init, attitude, clone_policy, ...), over
  // the config file in the same order (pipeline/run_config.hpp).
  pipeline::EstimatorChoice choice;
  for (const std::string& flag : pipeline::estimatorChoiceNames()) {
    std::string param = flag, value;
    std::replace(param.begin(), param.end(), '-', '_');
    if (!private_nh.getParam(param, value) || value.empty()) continue;  // empty: launch default
    const Status st = pipeline::setEstimatorChoice(&choice, flag, value);
    if (!st) return makeError(ns + "/" + param, st.message());
  }
  auto resolved = pipeline::resolveRunConfig(config_file, choice);
  if (!resolved) return resolved.error();
  const pipeline::OdometryConfig config = std::move(resolved->config);
  // groundtruth needs a ground truth the node does not have.
  if (config.init == pipeline::InitMode::kGroundTruth) {
    return makeError(ns + "/init",
                     "groundtruth is not available in the node (static, dynamic, auto)");
  }
  // One OpenCV thread, as `dsvio run`: the same input gives the same trajectory.
  frontend::setOpenCvThreads(1);
  auto odometry = pipeline::Odometry::create(rig->rig, config);
  if (!odometry) return odometry.error();
  std::unique_ptr<OdometryNode> node(new OdometryNode(std::move(*odometry), frames));
  node->timeshift_ns_ = rig->rig.timeshift_cam_imu_ns;
  node->max_unpaired_ = static_cast<std::size_t>(max_unpaired);
  node->path_max_poses_ = static_cast<std::size_t>(path_max_poses);
  node->path_.header.frame_id = frames.world;
  node->odometry_pub_ = private_nh.advertise<nav_msgs::Odometry>("odometry", 100);
  node->imu_rate_ = imu_rate;
  if (imu_rate) {
    node->imu_rate_pub_ = private_nh.advertise<nav_msgs::Odometry>("odometry_imu", 1000);
    node->odometry_.enableImuRatePoses(true);
  }
  node->path_pub_ = private_nh.advertise<nav_msgs::Path>("path", 10);
  node->tracks_pub_ = private_nh.advertise<sensor_msgs::Image>("tracks", 10);
  node->tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  node->subscribe(nh, private_nh, image_queue, imu_queue);
  ROS_INFO("dsvio: calibration %s; subscribed to %s, %s, %s", rig->source.c_str(),
           node->image_sub_[0].getTopic().c_str(), node->image_sub_[1].getTopic().c_str(),
           node->imu_sub_.getTopic().c_str());
  return node;
}

OdometryNode::OdometryNode(pipeline::Odometry odometry, Frames frames)
    : odometry_(std::move(odometry)), frames_(std::move(frames)) {}

void OdometryNode::subscribe(ros::NodeHandle& nh, ros::NodeHandle&, int image_queue,
                             int imu_queue) {
  // TCP_NODELAY: IMU messages are small and come at 200 Hz.
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  imu_sub_ = nh.subscribe("imu0", static_cast<std::uint32_t>(imu_queue), &OdometryNode::onImu, this,
                          hints);
  image_sub_[0] = nh.subscribe<sensor_msgs::Image>(
      "cam0/image_raw", static_cast<std::uint32_t>(image_queue),
      [this](const sensor_msgs::ImageConstPtr& m) { onImage(m, 0); }, ros::VoidConstPtr(), hints);
  image_sub_[1] = nh.subscribe<sensor_msgs::Image>(
      "cam1/image_raw", static_cast<std::uint32_t>(image_queue),
      [this](const sensor_msgs::ImageConstPtr& m) { onImage(m, 1); }, ros::VoidConstPtr(), hints);
}

void OdometryNode::onImu(const sensor_msgs::ImuConstPtr& msg) {
  ++stats_.imu;
  const Status s = odometry_.pushImu(bag::imuFromMsg(*msg));
  if (!s.isOk()) {
    ++stats_.refused;
    ROS_WARN_THROTTLE(5.0, "dsvio: IMU sample refused: %s", s.message().c_str());
  }
  publishOutputs();
}

void OdometryNode::onImage(const sensor_msgs::ImageConstPtr& msg, int camera) {
  ++stats_.images;
  const std::string topic = image_sub_[camera].getTopic();
  auto image = bag::imageFromMsg(*msg, topic);
  if (!image) {
    ++stats_.refused;
    ROS_ERROR_THROTTLE(5.0, "dsvio: %s", image.message().c_str());
    return;
  }
  pending_[camera][bag::fromRosTime(msg->header.stamp)] = std::move(*image);
  pairAndPush();
}

void OdometryNode::pairAndPush() {
  // Pair on identical stamps; an image older than a paired stamp never gets its partner.
  for (auto it = pending_[0].begin(); it != pending_[0].end();) {
    auto right = pending_[1].find(it->first);
    if (right == pending_[1].end()) {
      ++it;
      continue;
    }
    const TimeNs t_ns = it->first;
    StereoImages frame;
    frame.t_ns = t_ns;
    frame.left = std::move(it->second);
    frame.right = std::move(right->second);
    for (auto& p : pending_) {
      const auto end = p.upper_bound(t_ns);
      stats_.unpaired_dropped += static_cast<std::uint64_t>(std::distance(p.begin(), end)) - 1;
      p.erase(p.begin(), end);
    }
    ++stats_.frames;
    if (tracks_pub_.getNumSubscribers() > 0 && track_left_.size() < max_unpaired_) {
      track_left_[t_ns + timeshift_ns_] = frame.left;  // outputs are stamped on the IMU clock
    }
    const Status s = odometry_.pushFrame(std::move(frame));
    if (!s.isOk()) {
      ++stats_.refused;
      ROS_WARN_THROTTLE(5.0, "dsvio: frame refused: %s", s.message().c_str());
    }
    it = pending_[0].begin();
  }
  for (auto& p : pending_) {
    while (p.size() > max_unpaired_) {
      p.erase(p.begin());
      ++stats_.unpaired_dropped;
    }
  }
  publishOutputs();
}

void OdometryNode::publishOutputs() {
  if (imu_rate_) {
    for (const pipeline::ImuRatePose& p : odometry_.takeImuRatePoses()) {
      ++stats_.imu_rate_outputs;
      imu_rate_pub_.publish(toOdometryMsg(p, frames_));
    }
  }
  for (const pipeline::OdometryOutput& out : odometry_.takeOutputs()) {
    if (!out.initialized) {
      track_left_.erase(out.t_ns);
      continue;
    }
    ++stats_.outputs;
    odometry_pub_.publish(toOdometryMsg(out, frames_));
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(toTransform(out, frames_));
    tf_pub_.publish(tf);
    path_.header.stamp = bag::toRosTime(out.t_ns);
    path_.poses.push_back(toPoseStamped(out, frames_));
    if (path_.poses.size() > path_max_poses_) {  // bounded memory and message size on long runs
      path_.poses.erase(path_.poses.begin(),
                        path_.poses.begin() + static_cast<long>(path_.poses.size() / 10));
    }
    if (path_pub_.getNumSubscribers() > 0) path_pub_.publish(path_);
    auto left = track_left_.find(out.t_ns);
    if (left != track_left_.end()) {
      tracks_pub_.publish(trackImage(left->second, out, "cam0"));
      track_left_.erase(left);
    }
  }
  // Images whose frame gave no output (before initialization, skipped frames) are not kept.
  if (!track_left_.empty() && odometry_.pendingFrames() == 0) track_left_.clear();
}

}  // namespace dsvio::ros1
