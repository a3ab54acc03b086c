#include "run_mcap_output.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "ros2bag/ros2_messages.hpp"
#include "ros2bag/ros2_output_messages.hpp"

namespace dsvio::app {

RunMcapOutput::RunMcapOutput(const McapOutputOptions& options, const StereoRigCalibration& rig)
    : options_(options), drawer_(rig) {}

Expected<std::unique_ptr<RunMcapOutput>> RunMcapOutput::open(const McapOutputOptions& options,
                                                             const StereoRigCalibration& rig) {
  std::unique_ptr<RunMcapOutput> out(new RunMcapOutput(options, rig));
  ros2::McapWriterOptions writer_options;
  writer_options.library = "dsvio run --mcap";
  auto writer = ros2::McapWriter::open(options.path, writer_options);
  if (!writer) return writer.error();
  out->writer_ = std::move(*writer);
  const auto channel = [&](const std::string& topic, const char* type,
                           std::uint16_t* id) -> Status {
    auto schema = out->writer_->addSchema(type, "ros2msg", ros2::ros2MessageDefinition(type));
    if (!schema) return schema.error();
    auto c = out->writer_->addChannel(
        topic, *schema, "cdr", {{"offered_qos_profiles", ros2::kOfferedQosReliableVolatile}});
    if (!c) return c.error();
    *id = *c;
    return Status::ok();
  };
  DSVIO_RETURN_IF_ERROR(channel("/dsvio/odometry", ros2::kOdometryType, &out->odometry_));
  DSVIO_RETURN_IF_ERROR(channel("/tf", ros2::kTfMessageType, &out->tf_));
  DSVIO_RETURN_IF_ERROR(channel("/dsvio/path", ros2::kPathType, &out->path_));
  if (options.image_every_poses > 0) {
    DSVIO_RETURN_IF_ERROR(channel("/dsvio/track_image", ros2::kImageType, &out->image_));
  }
  return out;
}

Status RunMcapOutput::add(const pipeline::OdometryOutput& out) {
  if (!out.initialized) return Status::ok();
  const TimeNs t_ns = out.t_ns;
  ros2::OdometryMsg odom;
  odom.t_ns = t_ns;
  odom.frame_id = options_.world_frame;
  odom.child_frame_id = options_.body_frame;
  odom.pose = out.pose;
  odom.pose_covariance = ros2::rosPoseCovariance(out.pose.q_ItoG, out.pose_covariance);
  odom.v_IinI = out.pose.q_ItoG.normalized().conjugate() * out.v_IinG;
  DSVIO_RETURN_IF_ERROR(writer_->addMessage(odometry_, t_ns, t_ns, ros2::encodeOdometry(odom)));
  DSVIO_RETURN_IF_ERROR(writer_->addMessage(
      tf_, t_ns, t_ns,
      ros2::encodeTransform(t_ns, options_.world_frame, options_.body_frame, out.pose)));
  if (options_.image_every_poses > 0 && out.tracked) {
    // Every frame is drawn (the trails need them); every image_every_poses-th is written.
    const cv::Mat both = drawer_.draw(out.tracked->images, out.tracked->measurements);
    if (poses_.size() % options_.image_every_poses == 0) {
      const int width = std::min(out.tracked->images.left.width, both.cols);
      cv::Mat rgb;
      cv::cvtColor(both(cv::Rect(0, 0, width, both.rows)), rgb, cv::COLOR_BGR2RGB);
      DSVIO_RETURN_IF_ERROR(
          writer_->addMessage(image_, t_ns, t_ns,
                              ros2::encodeImage(t_ns, options_.camera_frame, rgb.cols, rgb.rows, 3,
                                                rgb.data, rgb.step)));
    }
  }
  poses_.push_back({t_ns, out.pose});
  if (poses_.size() - poses_at_last_path_ >= options_.path_every_poses) return writePath();
  return Status::ok();
}

Status RunMcapOutput::writePath() {
  if (poses_.empty()) return Status::ok();
  poses_at_last_path_ = poses_.size();
  const TimeNs t_ns = poses_.back().t_ns;
  const std::size_t n = poses_.size(),
                    max_poses = std::max<std::size_t>(options_.path_max_poses, 2);
  if (n <= max_poses) {
    return writer_->addMessage(path_, t_ns, t_ns, ros2::encodePath(options_.world_frame, poses_));
  }
  std::vector<StampedPose> thinned;
  thinned.reserve(max_poses);
  for (std::size_t k = 0; k + 1 < max_poses; ++k)
    thinned.push_back(poses_[k * (n - 1) / (max_poses - 1)]);
  thinned.push_back(poses_.back());
  return writer_->addMessage(path_, t_ns, t_ns, ros2::encodePath(options_.world_frame, thinned));
}

Status RunMcapOutput::close() {
  if (poses_.size() != poses_at_last_path_) DSVIO_RETURN_IF_ERROR(writePath());
  return writer_->close();
}

}  // namespace dsvio::app
