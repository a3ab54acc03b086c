// The node's message conversions against closed forms: pose, frames, stamps, and the covariance
// moved from the estimator's [δθ_I, p] to ROS's [p, θ_G] with θ_G = R_ItoG δθ_I.
#include <gtest/gtest.h>

#include <cmath>

#include "ros_outputs.hpp"
#include "rosbag/bag_messages.hpp"

namespace dsvio {
namespace {

pipeline::OdometryOutput output() {
  pipeline::OdometryOutput out;
  out.t_ns = 1403636580838555392;
  out.initialized = true;
  out.pose.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  out.pose.p_IinG = Eigen::Vector3d(1.0, 2.0, 3.0);
  out.v_IinG = Eigen::Vector3d(1.0, 0.0, 0.0);
  // δθ_I variances 1, 2, 3; position variances 10, 20, 30; one δθ_x-p_z cross term.
  out.pose_covariance.diagonal() << 1, 2, 3, 10, 20, 30;
  out.pose_covariance(0, 5) = out.pose_covariance(5, 0) = 0.5;
  return out;
}

TEST(RosOutputs, OdometryPoseFramesAndStamp) {
  const nav_msgs::Odometry m = ros1::toOdometryMsg(output(), ros1::Frames{});
  EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(m.child_frame_id, "imu");
  EXPECT_EQ(m.header.stamp.sec, 1403636580u);
  EXPECT_EQ(m.header.stamp.nsec, 838555392u);
  EXPECT_EQ(bag::fromRosTime(m.header.stamp), output().t_ns);
  EXPECT_DOUBLE_EQ(m.pose.pose.position.y, 2.0);
  EXPECT_NEAR(m.pose.pose.orientation.z, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(m.pose.pose.orientation.w, std::sqrt(0.5), 1e-15);
  // v_IinG = world x; the IMU is yawed +90 deg, so in the IMU frame it is -y.
  EXPECT_NEAR(m.twist.twist.linear.x, 0.0, 1e-15);
  EXPECT_NEAR(m.twist.twist.linear.y, -1.0, 1e-15);
}

TEST(RosOutputs, CovarianceInRosOrderAndWorldAxes) {
  const nav_msgs::Odometry m = ros1::toOdometryMsg(output(), ros1::Frames{});
  const auto C = [&](int r, int c) { return m.pose.covariance[static_cast<size_t>(6 * r + c)]; };
  // Position first, unchanged.
  EXPECT_NEAR(C(0, 0), 10, 1e-12);
  EXPECT_NEAR(C(1, 1), 20, 1e-12);
  EXPECT_NEAR(C(2, 2), 30, 1e-12);
  // Rotated by +90 deg about z: body x is world y, body y is world -x.
  EXPECT_NEAR(C(3, 3), 2, 1e-12);
  EXPECT_NEAR(C(4, 4), 1, 1e-12);
  EXPECT_NEAR(C(5, 5), 3, 1e-12);
  // Cross term δθ_x(body) - p_z becomes θ_y(world) - z.
  EXPECT_NEAR(C(2, 4), 0.5, 1e-12);
  EXPECT_NEAR(C(4, 2), 0.5, 1e-12);
  EXPECT_NEAR(C(2, 3), 0.0, 1e-12);
}

TEST(RosOutputs, TransformAndPathPose) {
  const auto tf = ros1::toTransform(output(), ros1::Frames{"map", "body"});
  EXPECT_EQ(tf.header.frame_id, "map");
  EXPECT_EQ(tf.child_frame_id, "body");
  EXPECT_DOUBLE_EQ(tf.transform.translation.z, 3.0);
  const auto pose = ros1::toPoseStamped(output(), ros1::Frames{"map", "body"});
  EXPECT_EQ(pose.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(pose.pose.position.x, 1.0);
}

TEST(RosOutputs, TrackImageIsTheLeftImageWithTextDrawn) {
  ImageU8 left;
  left.width = 200;
  left.height = 60;
  left.pixels.assign(200 * 60, 100);
  const sensor_msgs::Image img = ros1::trackImage(left, output(), "cam0");
  EXPECT_EQ(img.encoding, "mono8");
  EXPECT_EQ(img.width, 200u);
  EXPECT_EQ(bag::fromRosTime(img.header.stamp), output().t_ns);
  std::size_t changed = 0;
  for (std::uint8_t v : img.data) changed += v != 100;
  EXPECT_GT(changed, 50u);                  // the text is there
  EXPECT_LT(changed, img.data.size() / 2);  // and the image is still the image
}

}  // namespace
}  // namespace dsvio
