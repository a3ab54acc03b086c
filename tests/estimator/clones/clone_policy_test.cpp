#include "estimator/clones/clone_policy.hpp"

#include <gtest/gtest.h>

#include "estimator/clones/smsckf_clone_policy.hpp"

namespace dsvio::estimator {
namespace {

// n clones along x, step_m apart, rotating yaw_step_rad each.
std::vector<CloneState> window(int n, double step_m, double yaw_step_rad) {
  std::vector<CloneState> out;
  for (int i = 0; i < n; ++i) {
    CloneState c;
    c.id = static_cast<CloneId>(100 + i);
    c.q_GtoC0 = rotToJpl(Eigen::AngleAxisd(yaw_step_rad * i, Eigen::Vector3d::UnitZ()).matrix());
    c.p_C0inG = Eigen::Vector3d(step_m * i, 0, 0);
    out.push_back(c);
  }
  return out;
}

TEST(SmsckfClonePolicy, KeepsTheWindowWhileItFits) {
  auto policy = makeClonePolicy(ClonePolicyKind::kSmsckf, {}, {}, 458.0);
  EXPECT_STREQ(policy->name(), "smsckf");
  const FeatureMap features;
  const auto clones = window(20, 0.01, 0.0);
  EXPECT_TRUE(policy->selectClonesToRemove({clones, features, 0.9, 20}).empty());
}

TEST(SmsckfClonePolicy, RemovesRedundantRecentClonesWhenStill) {
  SmsckfClonePolicy policy({});
  const FeatureMap features;
  const auto clones =
      window(21, 0.01, 0.001);  // hardly moving: the 3rd and 2nd newest are redundant
  const auto rm = policy.selectClonesToRemove({clones, features, 0.9, 20});
  ASSERT_EQ(rm.size(), 2u);
  EXPECT_EQ(rm[0], clones[18].id);
  EXPECT_EQ(rm[1], clones[19].id);
}

TEST(SmsckfClonePolicy, RemovesTheOldestWhenMovingOrTrackingPoorly) {
  SmsckfClonePolicy policy({});
  const FeatureMap features;
  for (const auto& clones : {window(21, 0.5, 0.0), window(21, 0.01, 0.3)}) {
    const auto rm = policy.selectClonesToRemove({clones, features, 0.9, 20});
    ASSERT_EQ(rm.size(), 2u);
    EXPECT_EQ(rm[0], clones[0].id);
    EXPECT_EQ(rm[1], clones[1].id);
  }
  const auto still = window(21, 0.01, 0.0);
  const auto rm = policy.selectClonesToRemove({still, features, 0.3, 20});  // poor tracking
  EXPECT_EQ(rm, (std::vector<CloneId>{still[0].id, still[1].id}));
}

TEST(SmsckfClonePolicy, MixedCase) {
  // The 3rd newest is close to the key, the 2nd newest jumped away: remove the 3rd newest and the
  // oldest.
  SmsckfClonePolicy policy({});
  const FeatureMap features;
  auto clones = window(21, 0.01, 0.0);
  clones[19].p_C0inG.x() += 1.0;
  const auto rm = policy.selectClonesToRemove({clones, features, 0.9, 20});
  EXPECT_EQ(rm, (std::vector<CloneId>{clones[0].id, clones[18].id}));
  EXPECT_NE(rm.back(), clones.back().id);
}

}  // namespace
}  // namespace dsvio::estimator
