// Built-in motion profiles: stated bounds hold on the fitted spline, static-start is exactly still,
// the EuRoC-like mount, determinism per seed, and bad arguments.
#include "sim/profiles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/imu_synth.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {
namespace {

struct Extremes {
  double max_speed = 0, mean_speed = 0, max_accel = 0, max_rate = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
};

Extremes measure(const Trajectory& traj) {
  Extremes e;
  double n = 0;
  for (TimeNs t = traj.startNs(); t <= traj.endNs(); t += 2'500'000) {
    const KinematicState s = traj.evaluate(t);
    e.max_speed = std::max(e.max_speed, s.v_IinG.norm());
    e.mean_speed += s.v_IinG.norm();
    e.max_accel = std::max(e.max_accel, s.a_IinG.norm());
    e.max_rate = std::max(e.max_rate, s.w_IinI.norm());
    e.lo = e.lo.cwiseMin(s.pose.p_IinG);
    e.hi = e.hi.cwiseMax(s.pose.p_IinG);
    n += 1;
  }
  e.mean_speed /= n;
  return e;
}

Trajectory fitProfile(const std::string& name, double duration_s, std::uint64_t seed) {
  const Expected<std::vector<StampedPose>> poses = makeProfile(name, duration_s, seed);
  EXPECT_TRUE(poses.isOk()) << (poses.isOk() ? "" : poses.message());
  Expected<Trajectory> traj = Trajectory::fit(*poses, 0.1);
  EXPECT_TRUE(traj.isOk()) << (traj.isOk() ? "" : traj.message());
  return std::move(traj).value();
}

const ProfileInfo& info(const std::string& name) {
  const auto& all = profileInfos();
  return *std::find_if(all.begin(), all.end(),
                       [&](const ProfileInfo& i) { return i.name == name; });
}

TEST(Profiles, ListsTheRequiredProfiles) {
  const std::vector<std::string> names = profileNames();
  for (const char* required :
       {"static-start", "mav", "handheld", "aggressive", "handheld-still", "hover", "rotate"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  EXPECT_EQ(names.size(), profileInfos().size());
}

TEST(Profiles, SamplesAt200HzFromZero) {
  const Expected<std::vector<StampedPose>> poses = makeProfile("mav", 3.0, 1);
  ASSERT_TRUE(poses.isOk());
  ASSERT_EQ(poses->size(), 601u);
  for (size_t k = 0; k < poses->size(); ++k)
    EXPECT_EQ((*poses)[k].t_ns, static_cast<TimeNs>(k) * 5'000'000);
}

TEST(Profiles, StayWithinTheirStatedBounds) {
  for (const std::string& name : profileNames()) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Extremes e = measure(fitProfile(name, 60.0, seed));
      const ProfileInfo& i = info(name);
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      EXPECT_LE(e.max_speed, i.max_speed_mps);
      EXPECT_LE(e.max_accel, i.max_accel_mps2);
      EXPECT_LE(e.max_rate, i.max_rate_radps);
      // Every profile flies inside an 8×6×3 m room.
      const Eigen::Vector3d extent = e.hi - e.lo;
      EXPECT_LT(extent.x(), 8.0);
      EXPECT_LT(extent.y(), 6.0);
      EXPECT_LT(extent.z(), 3.0);
      EXPECT_GT(e.lo.z(), 0.0);
      EXPECT_LT(e.hi.z(), 3.0);
    }
  }
}

TEST(Profiles, MavFliesAtEurocSpeedsWithGentleYaw) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Extremes e = measure(fitProfile("mav", 60.0, seed));
    EXPECT_GT(e.mean_speed, 0.5);
    EXPECT_LT(e.mean_speed, 1.0);
    EXPECT_LT(e.max_rate, 0.6);
  }
}

TEST(Profiles, HandheldWalksAndRotatesMore) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Extremes hand = measure(fitProfile("handheld", 60.0, seed));
    const Extremes mav = measure(fitProfile("mav", 60.0, seed));
    EXPECT_GT(hand.mean_speed, 0.7);
    EXPECT_LT(hand.mean_speed, 1.5);
    EXPECT_GT(hand.max_rate, 2.0 * mav.max_rate);
  }
}

TEST(Profiles, AggressiveReachesItsLimits) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const Extremes e = measure(fitProfile("aggressive", 30.0, seed));
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GT(e.max_rate, 2.0);
    EXPECT_LE(e.max_rate, 3.0);
    EXPECT_GT(e.max_accel, 6.0);
    EXPECT_LE(e.max_accel, 10.0);
  }
}

TEST(Profiles, StaticStartIsExactlyStillForTwoSeconds) {
  const Trajectory traj = fitProfile("static-start", 20.0, 4);
  const KinematicState first = traj.evaluate(traj.startNs());
  for (TimeNs t = traj.startNs(); t <= traj.startNs() + secToNs(2.0); t += 1'000'000) {
    const KinematicState s = traj.evaluate(t);
    ASSERT_EQ(s.v_IinG.norm(), 0.0) << nsToSec(t);
    ASSERT_EQ(s.a_IinG.norm(), 0.0) << nsToSec(t);
    ASSERT_EQ(s.w_IinI.norm(), 0.0) << nsToSec(t);
    ASSERT_EQ(s.pose.p_IinG, first.pose.p_IinG);
    ASSERT_EQ(s.pose.q_ItoG.coeffs(), first.pose.q_ItoG.coeffs());
  }
  // ... and then it flies.
  const Extremes e = measure(traj);
  EXPECT_GT(e.max_speed, 0.5);
  EXPECT_GT(traj.evaluate(traj.startNs() + secToNs(kStaticStartHoldS + 0.05)).v_IinG.norm(), 0.0);
}

// The start kinds of --init auto. Held by hand: jitter of 5-10 mm/s and small rates for 5 s, then a
// walk.
TEST(Profiles, HandheldStillJittersThenWalks) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Trajectory traj = fitProfile("handheld-still", 12.0, seed);
    double max_speed = 0.0, max_rate = 0.0, mean_speed = 0.0;
    int n = 0;
    for (TimeNs t = traj.startNs(); t <= traj.startNs() + secToNs(kHandheldStillHoldS);
         t += 5'000'000, ++n) {
      const KinematicState s = traj.evaluate(t);
      max_speed = std::max(max_speed, s.v_IinG.norm());
      max_rate = std::max(max_rate, s.w_IinI.norm());
      mean_speed += s.v_IinG.norm();
    }
    mean_speed /= n;
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GT(mean_speed, 0.003);
    EXPECT_LT(mean_speed, 0.012);
    EXPECT_LT(max_speed, 0.025);
    EXPECT_GT(max_rate, 0.005);
    EXPECT_LT(max_rate, 0.05);
    EXPECT_GT(traj.evaluate(traj.startNs() + secToNs(kHandheldStillHoldS + 3.0)).v_IinG.norm(),
              0.3);
  }
}

// Hovering: slow wander of a few cm/s; turning in place: 1.2-2 rad/s with little translation.
TEST(Profiles, HoverHoldsPositionAndRotateTurnsInPlace) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Extremes hover = measure(fitProfile("hover", 20.0, seed));
    EXPECT_GT(hover.max_speed, 0.02);
    EXPECT_LT((hover.hi - hover.lo).maxCoeff(), 0.12);
    const Trajectory rotate = fitProfile("rotate", 20.0, seed);
    const Extremes r = measure(rotate);
    EXPECT_LT((r.hi - r.lo).maxCoeff(), 0.1);
    for (TimeNs t = rotate.startNs(); t <= rotate.endNs(); t += 50'000'000) {
      const double rate = rotate.evaluate(t).w_IinI.norm();
      ASSERT_GT(rate, 1.1) << nsToSec(t - rotate.startNs());
      ASSERT_LT(rate, 2.3) << nsToSec(t - rotate.startNs());
    }
  }
  EXPECT_GT(info("hover").imu_vibration_accel_mps2, 0.0);
  EXPECT_EQ(info("mav").imu_vibration_accel_mps2, 0.0);
}

TEST(Profiles, ImuIsMountedLikeEuroc) {
  // Level hover: the accelerometer reads gravity mostly along +x_I, as on the EuRoC MAV, and
  // the EuRoC cameras (optical axis ≈ z_I) look horizontally.
  const Trajectory traj = fitProfile("static-start", 5.0, 2);
  const KinematicState s = traj.evaluate(traj.startNs());
  const ImuSample m = idealImu(s, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_GT(m.a_mps2.x(), 9.7);
  const Eigen::Vector3d z_I_in_G = s.pose.q_ItoG * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::abs(z_I_in_G.z()), 0.15);
}

TEST(Profiles, DeterministicPerSeed) {
  for (const std::string& name : profileNames()) {
    const auto a = makeProfile(name, 5.0, 42), b = makeProfile(name, 5.0, 42),
               c = makeProfile(name, 5.0, 43);
    ASSERT_TRUE(a.isOk() && b.isOk() && c.isOk());
    bool same = true, differs = false;
    for (size_t k = 0; k < a->size(); ++k) {
      same = same && (*a)[k].pose.p_IinG == (*b)[k].pose.p_IinG &&
             (*a)[k].pose.q_ItoG.coeffs() == (*b)[k].pose.q_ItoG.coeffs();
      differs = differs || (*a)[k].pose.p_IinG != (*c)[k].pose.p_IinG;
    }
    EXPECT_TRUE(same) << name;
    EXPECT_TRUE(differs) << name;
  }
}

TEST(Profiles, BadArgumentsGiveClearErrors) {
  const auto unknown = makeProfile("loop-the-loop", 10.0, 1);
  ASSERT_FALSE(unknown.isOk());
  EXPECT_NE(unknown.message().find("unknown profile 'loop-the-loop'"), std::string::npos);
  EXPECT_NE(unknown.message().find("aggressive"), std::string::npos);  // lists the known ones
  for (double d : {0.5, -3.0, std::nan(""), 1e9}) {
    const auto p = makeProfile("mav", d, 1);
    ASSERT_FALSE(p.isOk()) << d;
    EXPECT_NE(p.message().find("duration"), std::string::npos);
  }
}

}  // namespace
}  // namespace dsvio::sim
