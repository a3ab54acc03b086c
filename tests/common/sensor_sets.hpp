// Tiny EuRoC sensor sets for suite tests: a rig flown along a straight line at constant velocity
// (rendered small by the simulator, then its images removed, so that it looks like
// ../shared/data/euroc_sensors/*), and another system's trajectory made from a ground truth with
// a known error whose ATE after any alignment is a closed form.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "io/trajectory_io.hpp"
#include "sim/simulate.hpp"

namespace dsvio::test {

// Body x (EuRoC's IMU "up") along world z, cameras looking along world -x; the line runs along
// world y at `speed_mps`, 1.5 m up.
inline Pose straightLinePose(double t_s, double speed_mps) {
  Pose p;
  p.q_ItoG = Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()));
  p.p_IinG = Eigen::Vector3d(0.0, speed_mps * t_s, 1.5);
  return p;
}

// root/<name>: a sensor set of `duration_s` seconds (mav0 with IMU, 17-column ground truth,
// camera stamps and sensor.yaml files, no images), rendered at `scale` of 752x480.
inline std::filesystem::path makeStraightLineSensorSet(const std::filesystem::path& root,
                                                       const std::string& name, double duration_s,
                                                       double scale = 0.5) {
  namespace fs = std::filesystem;
  fs::create_directories(root);
  const fs::path tum = root / (name + "_line.txt");
  std::vector<StampedPose> line;
  for (int k = 0; k <= static_cast<int>((duration_s + 2.0) * 200); ++k) {
    const double t = 0.005 * k;
    line.push_back(
        {static_cast<TimeNs>(k) * 5'000'000 + 1'000'000'000'000'000'000, straightLinePose(t, 0.5)});
  }
  EXPECT_TRUE(io::writeTum(tum, line).isOk());
  sim::SimConfig c;
  c.trajectory_file = tum;
  c.start_s = 0.5;
  c.duration_s = duration_s;
  c.seed = 5;
  c.resolution_scale = scale;
  const fs::path set = root / name;
  auto made = sim::simulate(c, set);
  EXPECT_TRUE(made.isOk()) << made.message();
  fs::remove_all(set / "mav0" / "cam0" / "data");
  fs::remove_all(set / "mav0" / "cam1" / "data");
  return set;
}

// The ground truth without its first and last 4 poses (so that every pose lies inside its span
// whatever the rounding of TUM's seconds), a multiple of 4 poses, each position moved by
// d·(+1, −1, −1, +1, ...)·ẑ (period 4). On a straight constant-velocity line sampled uniformly
// (positions linear in the index) these errors have zero mean and zero correlation with the
// centred positions, so the best se3 or posyaw alignment leaves them as they are and the ATE RMSE
// is exactly d.
inline std::vector<StampedPose> offsetEstimate(const std::vector<StampedPose>& gt, double d_m) {
  std::vector<StampedPose> out;
  if (gt.size() < 12) return out;
  const size_t n = (gt.size() - 8) / 4 * 4;
  for (size_t i = 0; i < n; ++i) {
    const int phase = static_cast<int>(i % 4);
    const double s = (phase == 0 || phase == 3) ? 1.0 : -1.0;
    StampedPose p = gt[4 + i];
    p.pose.p_IinG.z() += s * d_m;
    out.push_back(p);
  }
  return out;
}

}  // namespace dsvio::test
