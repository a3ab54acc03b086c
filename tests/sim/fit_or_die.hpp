// The spline fit of a pose list for tests whose input is known to fit (a failure is a test error).
#pragma once

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "sim/trajectory.hpp"

namespace dsvio::test {

inline sim::Trajectory fitOrDie(const std::vector<StampedPose>& poses, double knot_s = 0.1) {
  Expected<sim::Trajectory> traj = sim::Trajectory::fit(poses, knot_s);
  EXPECT_TRUE(traj.isOk()) << (traj.isOk() ? "" : traj.message());
  return std::move(traj).value();
}

}  // namespace dsvio::test
