#include "ros_outputs.hpp"

#include <opencv2/imgproc.hpp>

#include "rosbag/bag_messages.hpp"

namespace dsvio::ros1 {

namespace {

void fillPose(const Pose& p, geometry_msgs::Pose* msg) {
  msg->position.x = p.p_IinG.x();
  msg->position.y = p.p_IinG.y();
  msg->position.z = p.p_IinG.z();
  const Eigen::Quaterniond q = p.q_ItoG.normalized();
  msg->orientation.x = q.x();
  msg->orientation.y = q.y();
  msg->orientation.z = q.z();
  msg->orientation.w = q.w();
}

}  // namespace

nav_msgs::Odometry toOdometryMsg(const pipeline::OdometryOutput& out, const Frames& frames) {
  nav_msgs::Odometry msg;
  msg.header.stamp = bag::toRosTime(out.t_ns);
  msg.header.frame_id = frames.world;
  msg.child_frame_id = frames.imu;
  fillPose(out.pose, &msg.pose.pose);
  // Estimator order [δθ_I, p]; ROS order [p, θ_G] with θ_G = R_ItoG δθ_I.
  const Eigen::Matrix3d R = out.pose.q_ItoG.normalized().toRotationMatrix();
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  J.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(3, 0) = R;
  const Eigen::Matrix<double, 6, 6> C = J * out.pose_covariance * J.transpose();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) msg.pose.covariance[static_cast<size_t>(6 * r + c)] = C(r, c);
  }
  const Eigen::Vector3d v_inI = R.transpose() * out.v_IinG;
  msg.twist.twist.linear.x = v_inI.x();
  msg.twist.twist.linear.y = v_inI.y();
  msg.twist.twist.linear.z = v_inI.z();
  return msg;
}

nav_msgs::Odometry toOdometryMsg(const pipeline::ImuRatePose& pose, const Frames& frames) {
  nav_msgs::Odometry msg;
  msg.header.stamp = bag::toRosTime(pose.t_ns);
  msg.header.frame_id = frames.world;
  msg.child_frame_id = frames.imu;
  fillPose(pose.pose, &msg.pose.pose);
  const Eigen::Vector3d v_inI = pose.pose.q_ItoG.normalized().conjugate() * pose.v_IinG;
  msg.twist.twist.linear.x = v_inI.x();
  msg.twist.twist.linear.y = v_inI.y();
  msg.twist.twist.linear.z = v_inI.z();
  msg.twist.twist.angular.x = pose.w_IinI.x();
  msg.twist.twist.angular.y = pose.w_IinI.y();
  msg.twist.twist.angular.z = pose.w_IinI.z();
  return msg;
}

geometry_msgs::PoseStamped toPoseStamped(const pipeline::OdometryOutput& out,
                                         const Frames& frames) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = bag::toRosTime(out.t_ns);
  msg.header.frame_id = frames.world;
  fillPose(out.pose, &msg.pose);
  return msg;
}

geometry_msgs::TransformStamped toTransform(const pipeline::OdometryOutput& out,
                                            const Frames& frames) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = bag::toRosTime(out.t_ns);
  msg.header.frame_id = frames.world;
  msg.child_frame_id = frames.imu;
  msg.transform.translation.x = out.pose.p_IinG.x();
  msg.transform.translation.y = out.pose.p_IinG.y();
  msg.transform.translation.z = out.pose.p_IinG.z();
  const Eigen::Quaterniond q = out.pose.q_ItoG.normalized();
  msg.transform.rotation.x = q.x();
  msg.transform.rotation.y = q.y();
  msg.transform.rotation.z = q.z();
  msg.transform.rotation.w = q.w();
  return msg;
}

sensor_msgs::Image trackImage(const ImageU8& left, const pipeline::OdometryOutput& out,
                              const std::string& frame_id) {
  sensor_msgs::Image msg = bag::imageToMsg(left, out.t_ns, frame_id);
  cv::Mat mat(left.height, left.width, CV_8UC1, msg.data.data());
  const std::string text = (out.initialized ? "tracking" : "initializing") +
                           std::string("  features ") + std::to_string(out.features_tracked) +
                           "  used " + std::to_string(out.features_used);
  const double scale = std::max(0.3, left.width / 1500.0);
  const cv::Point origin(4, std::max(12, static_cast<int>(24 * scale)));
  cv::putText(mat, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0), 3);
  cv::putText(mat, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255), 1);
  return msg;
}

}  // namespace dsvio::ros1
