// The ROS1 node end to end: a roscore started here on a free loopback port, dsvio_node started
// against it, the rendered bag replayed to it (dsvio_bag_replay's code, in this process); the
// node's nav_msgs/Odometry poses must match `dsvio run --bag` on the same bag within 1 mm.
// Skips when roscore is not installed. Every child is killed by its process group at the end;
// every wait is bounded, so the test ends by itself.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "apps/run_cli.hpp"
#include "bag_replay.hpp"
#include "core/time.hpp"
#include "rosbag/bag_messages.hpp"
#include "sim_sequence.hpp"

namespace dsvio {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  for (std::string dir; std::getline(ss, dir, ':');) {
    if (!dir.empty() && access((fs::path(dir) / exe).c_str(), X_OK) == 0) return true;
  }
  return false;
}

int freeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  int port = -1;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  close(fd);
  return port;
}

// A child process in its own process group (roscore starts rosmaster and rosout under it).
class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& log) {
    pid_ = fork();
    if (pid_ == 0) {
      setpgid(0, 0);
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
    if (pid_ > 0) setpgid(pid_, pid_);
  }
  ~Child() { stop(); }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;
    }
    return true;
  }
  // SIGINT (ROS shuts down cleanly), SIGKILL after 5 s.
  void stop() {
    if (pid_ <= 0) return;
    kill(-pid_, SIGINT);
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    int status = 0;
    while (Clock::now() < deadline) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        kill(-pid_, SIGKILL);  // any grandchild left in the group
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(-pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

struct TumPose {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

std::map<TimeNs, TumPose> readTum(const fs::path& file) {
  std::map<TimeNs, TumPose> poses;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string t;
    double x, y, z, qx, qy, qz, qw;
    ss >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
    const auto t_ns = parseSecondsToNs(t);
    if (t_ns) poses[*t_ns] = {Eigen::Vector3d(x, y, z), Eigen::Quaterniond(qw, qx, qy, qz)};
  }
  return poses;
}

std::string tail(const fs::path& log) {
  const std::string s = test::slurp(log);
  return s.size() > 3000 ? s.substr(s.size() - 3000) : s;
}

TEST(RosNode, OdometryFromAReplayedBagMatchesTheOfflineRun) {
  if (!onPath("roscore")) GTEST_SKIP() << "roscore not installed (Debian package ros-core)";
  const auto seq = test::simSequence();
  ASSERT_TRUE(fs::exists(seq.bag));
  const fs::path dir = test::scratchDir("rosbag_node");

  // The offline reference: the same bag through `dsvio run`.
  const test::CliResult ref_run =
      test::runDsvio("run --bag '" + seq.bag.string() + "' --calib '" + seq.camchain.string() +
                         "' --output '" + (dir / "ref.tum").string() + "' --imu-rate-output '" +
                         (dir / "ref_imu.tum").string() + "'",
                     "rosbag_node_ref");
  ASSERT_EQ(ref_run.exit_code, 0) << ref_run.err;
  const auto ref = readTum(dir / "ref.tum");
  ASSERT_GT(ref.size(), 100u);
  const auto ref_imu = readTum(dir / "ref_imu.tum");
  ASSERT_GT(ref_imu.size(), 5 * ref.size());

  const int port = freeLoopbackPort();
  ASSERT_GT(port, 0);
  const std::string master = "http://127.0.0.1:" + std::to_string(port);
  setenv("ROS_MASTER_URI", master.c_str(), 1);
  setenv("ROS_HOSTNAME", "127.0.0.1", 1);
  unsetenv("ROS_IP");
  setenv("ROS_HOME", (dir / "ros_home").c_str(), 1);
  setenv("ROS_LOG_DIR", (dir / "ros_log").c_str(), 1);
  Child roscore({"roscore", "-p", std::to_string(port)}, dir / "roscore.log");

  std::map<std::string, std::string> remappings;
  ros::init(remappings, "dsvio_node_test",
            ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
  const auto master_deadline = Clock::now() + std::chrono::seconds(30);
  while (!ros::master::check() && Clock::now() < master_deadline && roscore.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(ros::master::check()) << "roscore did not come up on " << master << ":\n"
                                    << tail(dir / "roscore.log");

  Child node({DSVIO_NODE_EXE, "__name:=dsvio", "_calib:=" + seq.camchain.string(),
              "_image_queue:=1000", "_imu_queue:=10000"},
             dir / "node.log");

  ros::NodeHandle nh;
  std::mutex mutex;
  std::vector<nav_msgs::Odometry> received;
  std::size_t tf_messages = 0;
  std::vector<nav_msgs::Odometry> received_imu;
  ros::Subscriber imu_rate_sub = nh.subscribe<nav_msgs::Odometry>(
      "/dsvio/odometry_imu", 100000, [&](const nav_msgs::OdometryConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        received_imu.push_back(*m);
      });
  ros::Subscriber odo_sub = nh.subscribe<nav_msgs::Odometry>(
      "/dsvio/odometry", 10000, [&](const nav_msgs::OdometryConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        received.push_back(*m);
      });
  ros::Subscriber tf_sub =
      nh.subscribe<tf2_msgs::TFMessage>("/tf", 10000, [&](const tf2_msgs::TFMessageConstPtr&) {
        std::lock_guard<std::mutex> lock(mutex);
        ++tf_messages;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // The node's output publisher must be connected before the first pose comes out.
  const auto sub_deadline = Clock::now() + std::chrono::seconds(30);
  while (odo_sub.getNumPublishers() == 0 && Clock::now() < sub_deadline && node.running()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_GT(odo_sub.getNumPublishers(), 0u) << "no /dsvio/odometry publisher:\n"
                                            << tail(dir / "node.log");

  ros1::ReplayOptions replay;
  replay.bag = seq.bag;
  replay.rate = 4.0;  // 8 s of data in 2 s; the node's queues hold the whole bag anyway
  replay.wait_for_subscribers_s = 30.0;
  const auto replayed = ros1::replayBag(replay);
  ASSERT_TRUE(replayed.isOk()) << replayed.message();
  EXPECT_EQ(replayed->messages, 1920u);

  // Until every frame's pose is in, or 20 s without a new one (bounded either way).
  std::size_t last_count = 0;
  auto last_change = Clock::now();
  for (;;) {
    std::size_t n;
    {
      std::lock_guard<std::mutex> lock(mutex);
      n = received.size();
    }
    if (n >= ref.size()) break;
    if (n != last_count) last_count = n, last_change = Clock::now();
    if (Clock::now() - last_change > std::chrono::seconds(20)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  spinner.stop();
  node.stop();
  ros::shutdown();
  roscore.stop();

  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(received.size(), ref.size()) << tail(dir / "node.log");
  EXPECT_EQ(tf_messages, received.size());
  double max_dp = 0.0, max_dq = 0.0;
  std::size_t matched = 0;
  for (const nav_msgs::Odometry& m : received) {
    EXPECT_EQ(m.header.frame_id, "world");
    EXPECT_EQ(m.child_frame_id, "imu");
    const auto it = ref.find(bag::fromRosTime(m.header.stamp));
    if (it == ref.end()) {
      ADD_FAILURE() << "pose at " << formatNsAsSeconds(bag::fromRosTime(m.header.stamp))
                    << " s is not in the offline trajectory";
      continue;
    }
    ++matched;
    const auto& pp = m.pose.pose.position;
    const auto& pq = m.pose.pose.orientation;
    max_dp = std::max(max_dp, (Eigen::Vector3d(pp.x, pp.y, pp.z) - it->second.p).norm());
    max_dq =
        std::max(max_dq, Eigen::Quaterniond(pq.w, pq.x, pq.y, pq.z).angularDistance(it->second.q));
    for (int i = 0; i < 6; ++i) EXPECT_GT(m.pose.covariance[static_cast<size_t>(7 * i)], 0.0);
  }
  EXPECT_GT(matched, 100u);
  EXPECT_LT(max_dp, 1e-3) << "max position difference [m]";
  EXPECT_LT(max_dq, 1e-3) << "max orientation difference [rad]";
  std::printf("node: %zu poses, max |dp| %.3g m, max dq %.3g rad vs the offline run\n", matched,
              max_dp, max_dq);
  // At IMU rate: a pose per IMU message once initialized, on the offline run's IMU-rate poses.
  // Images and IMU reach the node on separate subscriptions, so a prediction may start from the
  // frame before the offline one's: equal within the correction of one frame's update.
  EXPECT_GE(received_imu.size(), ref_imu.size() * 9 / 10);
  double max_imu_dp = 0.0;
  std::size_t imu_matched = 0, imu_exact = 0;
  for (const nav_msgs::Odometry& m : received_imu) {
    const auto it = ref_imu.find(bag::fromRosTime(m.header.stamp));
    if (it == ref_imu.end()) continue;
    ++imu_matched;
    const auto& pp = m.pose.pose.position;
    const double dp = (Eigen::Vector3d(pp.x, pp.y, pp.z) - it->second.p).norm();
    max_imu_dp = std::max(max_imu_dp, dp);
    if (dp < 1e-6) ++imu_exact;
  }
  EXPECT_GE(imu_matched, received_imu.size() * 9 / 10);
  EXPECT_LT(max_imu_dp, 0.05) << "max position difference at IMU rate [m]";
  // How many start from the same frame depends on how the messages interleave, i.e. on the
  // machine's load: some must, the bound above holds for all.
  EXPECT_GT(imu_exact, 0u) << "IMU-rate poses equal to the offline ones";
  std::printf("node: %zu IMU-rate poses (offline %zu), %zu equal, max |dp| %.3g m\n",
              received_imu.size(), ref_imu.size(), imu_exact, max_imu_dp);
}

}  // namespace
}  // namespace dsvio
