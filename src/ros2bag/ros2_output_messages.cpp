#include "ros2bag/ros2_output_messages.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <map>
#include <set>

#include "ros2bag/cdr_writer.hpp"

namespace dsvio::ros2 {

const char* const kOfferedQosReliableVolatile =
    "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: "
    "9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  "
    "liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  "
    "avoid_ros_namespace_conventions: false";

namespace {

struct Definition {
  const char* text;
  std::vector<const char*> uses;  // the types its fields name, directly
};

// The .msg definitions (comments and defaults left out), by full name. Types of other packages
// are named in full (pkg/msg/Name), as the MSG: lines name them, so that parsers matching names
// exactly (Foxglove's) resolve them; types of the same package by their short name.
const std::map<std::string, Definition>& definitions() {
  static const std::map<std::string, Definition> d = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header",
       {"builtin_interfaces/msg/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion", {"float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n", {}}},
      {"geometry_msgs/msg/Pose",
       {"Point position\nQuaternion orientation\n",
        {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseWithCovariance",
       {"Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/Twist",
       {"Vector3 linear\nVector3 angular\n", {"geometry_msgs/msg/Vector3"}}},
      {"geometry_msgs/msg/TwistWithCovariance",
       {"Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/msg/Twist"}}},
      {"geometry_msgs/msg/PoseStamped",
       {"std_msgs/msg/Header header\nPose pose\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/Transform",
       {"Vector3 translation\nQuaternion rotation\n",
        {"geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/TransformStamped",
       {"std_msgs/msg/Header header\nstring child_frame_id\nTransform transform\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Transform"}}},
      {kOdometryType,
       {"std_msgs/msg/Header header\nstring child_frame_id\ngeometry_msgs/msg/PoseWithCovariance "
        "pose\n"
        "geometry_msgs/msg/TwistWithCovariance twist\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseWithCovariance",
         "geometry_msgs/msg/TwistWithCovariance"}}},
      {kTfMessageType,
       {"geometry_msgs/msg/TransformStamped[] transforms\n",
        {"geometry_msgs/msg/TransformStamped"}}},
      {kPathType,
       {"std_msgs/msg/Header header\ngeometry_msgs/msg/PoseStamped[] poses\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseStamped"}}},
      {"sensor_msgs/msg/Image",
       {"std_msgs/msg/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 "
        "is_bigendian\nuint32 step\nuint8[] data\n",
        {"std_msgs/msg/Header"}}},
  };
  return d;
}

// Depth first, each type once, in the order its fields name them.
void appendDependencies(const std::string& type, std::set<std::string>* done, std::string* out) {
  for (const char* used : definitions().at(type).uses) {
    if (!done->insert(used).second) continue;
    *out += "================================================================================\n";
    *out += std::string("MSG: ") + used + "\n";
    *out += definitions().at(used).text;
    appendDependencies(used, done, out);
  }
}

void header(CdrWriter& w, TimeNs t_ns, const std::string& frame_id) {
  const std::int64_t sec = t_ns >= 0 ? t_ns / 1000000000 : (t_ns - 999999999) / 1000000000;
  w.i32(static_cast<std::int32_t>(sec));
  w.u32(static_cast<std::uint32_t>(t_ns - sec * 1000000000));
  w.string(frame_id);
}

void vector3(CdrWriter& w, const Eigen::Vector3d& v) { w.f64(v.x()).f64(v.y()).f64(v.z()); }

// As given (the TUM file prints the same numbers): the caller's quaternion is a unit one.
void quaternion(CdrWriter& w, const Eigen::Quaterniond& q) {
  w.f64(q.x()).f64(q.y()).f64(q.z()).f64(q.w());
}

void pose(CdrWriter& w, const Pose& p) {
  vector3(w, p.p_IinG);
  quaternion(w, p.q_ItoG);
}

void covariance(CdrWriter& w, const Matrix6d& C) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) w.f64(C(r, c));
  }
}

}  // namespace

std::string ros2MessageDefinition(const std::string& type) {
  const auto it = definitions().find(type);
  if (it == definitions().end()) return {};
  std::string out = it->second.text;
  std::set<std::string> done;
  appendDependencies(type, &done, &out);
  return out;
}

Matrix6d rosPoseCovariance(const Eigen::Quaterniond& q_ItoG, const Matrix6d& P_thetaI_p) {
  Matrix6d J = Matrix6d::Zero();
  J.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity();
  J.block<3, 3>(3, 0) = q_ItoG.normalized().toRotationMatrix();
  return J * P_thetaI_p * J.transpose();
}

std::vector<std::uint8_t> encodeOdometry(const OdometryMsg& m) {
  CdrWriter w;
  header(w, m.t_ns, m.frame_id);
  w.string(m.child_frame_id);
  pose(w, m.pose);
  covariance(w, m.pose_covariance);
  vector3(w, m.v_IinI);
  vector3(w, m.w_IinI);
  covariance(w, m.twist_covariance);
  return w.take();
}

std::vector<std::uint8_t> encodeTransform(TimeNs t_ns, const std::string& frame_id,
                                          const std::string& child_frame_id, const Pose& p) {
  CdrWriter w;
  w.sequenceLength(1);
  header(w, t_ns, frame_id);
  w.string(child_frame_id);
  pose(w, p);  // translation, rotation: the same layout as a Pose
  return w.take();
}

std::vector<std::uint8_t> encodePath(const std::string& frame_id,
                                     const std::vector<StampedPose>& poses) {
  CdrWriter w;
  header(w, poses.empty() ? 0 : poses.back().t_ns, frame_id);
  w.sequenceLength(poses.size());
  for (const StampedPose& p : poses) {
    header(w, p.t_ns, frame_id);
    pose(w, p.pose);
  }
  return w.take();
}

std::vector<std::uint8_t> encodeImage(TimeNs t_ns, const std::string& frame_id, int width,
                                      int height, int channels, const std::uint8_t* pixels,
                                      std::size_t step) {
  CdrWriter w;
  header(w, t_ns, frame_id);
  const std::size_t row_bytes =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  w.u32(static_cast<std::uint32_t>(height)).u32(static_cast<std::uint32_t>(width));
  w.string(channels == 3 ? "rgb8" : "mono8");
  w.u8(0);
  w.u32(static_cast<std::uint32_t>(row_bytes));
  std::vector<std::uint8_t> data(row_bytes * static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    std::copy(pixels + static_cast<std::size_t>(y) * step,
              pixels + static_cast<std::size_t>(y) * step + row_bytes,
              data.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y) * row_bytes));
  }
  w.bytes(data.data(), data.size());
  return w.take();
}

}  // namespace dsvio::ros2
