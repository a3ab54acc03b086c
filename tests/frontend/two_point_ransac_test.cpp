// Two-point RANSAC on synthetic correspondences with planted outliers.
#include <gtest/gtest.h>

#include <random>

#include "core/rotation.hpp"
#include "frontend/two_point_ransac.hpp"

namespace dsvio::frontend {
namespace {

struct Correspondences {
  std::vector<Eigen::Vector3d> prev, cur;
  std::vector<bool> outlier;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// Points 1-10 m ahead; cur = R prev + t; noise_px of pixel noise (f = 450); a fraction of the
// current observations replaced by random points.
Correspondences makeCorrespondences(int n, double outlier_fraction, double noise_px,
                                    const Eigen::Vector3d& t, std::uint64_t seed) {
  Correspondences c;
  c.R = expSO3(Eigen::Vector3d(0.02, -0.05, 0.03));
  c.t = t;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.6, 0.6), depth(1.0, 10.0);
  std::normal_distribution<double> noise(0.0, noise_px / 450.0);
  while (static_cast<int>(c.prev.size()) < n) {
    const Eigen::Vector3d p = Eigen::Vector3d(u(rng), u(rng), 1.0) * depth(rng);
    const Eigen::Vector3d q = c.R * p + t;
    if (q.z() < 0.5) continue;
    c.prev.push_back(p.hnormalized().homogeneous());
    Eigen::Vector2d xy = q.hnormalized() + Eigen::Vector2d(noise(rng), noise(rng));
    const bool out = static_cast<double>(c.prev.size()) <= outlier_fraction * n;
    if (out) xy += Eigen::Vector2d(u(rng), u(rng)) * 0.1 + Eigen::Vector2d(0.03, -0.03);
    c.cur.push_back(xy.homogeneous());
    c.outlier.push_back(out);
  }
  return c;
}

TEST(TwoPointRansac, RemovesPlantedOutliersKeepsInliers) {
  const auto c = makeCorrespondences(150, 0.2, 0.3, Eigen::Vector3d(0.1, 0.02, 0.05), 3);
  RansacOptions opt;
  opt.threshold = 1.0 / 450.0;
  const RansacResult r = twoPointRansac(c.prev, c.cur, c.R, opt);
  int kept_out = 0, lost_in = 0, outliers = 0;
  for (size_t i = 0; i < c.prev.size(); ++i) {
    // A planted "outlier" may by chance land within the threshold of its epipolar line: judge
    // by the true model, not by the label.
    const bool truly_out = epipolarDistance(c.prev[i], c.cur[i], c.R, c.t) > opt.threshold;
    outliers += truly_out;
    if (truly_out && r.inlier[i]) ++kept_out;
    if (!c.outlier[i] && !r.inlier[i]) ++lost_in;
  }
  EXPECT_GE(outliers, 25);
  EXPECT_EQ(kept_out, 0);
  EXPECT_LE(lost_in, 3);  // 0.3 px noise vs a 1 px threshold
  // Translation direction recovered (up to sign).
  EXPECT_GT(std::abs(r.t_dir.dot(c.t.normalized())), std::cos(3.0 * M_PI / 180.0));
}

TEST(TwoPointRansac, PureRotationKeepsInliersRejectsOutliers) {
  const auto c = makeCorrespondences(100, 0.1, 0.2, Eigen::Vector3d::Zero(), 5);
  RansacOptions opt;
  opt.threshold = 1.0 / 450.0;
  const RansacResult r = twoPointRansac(c.prev, c.cur, c.R, opt);
  int kept_out = 0, lost_in = 0;
  for (size_t i = 0; i < c.prev.size(); ++i) {
    const double moved = (c.cur[i].hnormalized() - (c.R * c.prev[i]).hnormalized()).norm();
    if (moved > 3.0 * opt.threshold && r.inlier[i]) ++kept_out;
    if (!c.outlier[i] && !r.inlier[i]) ++lost_in;
  }
  EXPECT_LE(kept_out, 1);
  EXPECT_LE(lost_in, 2);
}

TEST(TwoPointRansac, DeterministicForASeedAndKeepsAllWhenTooFew) {
  const auto c = makeCorrespondences(80, 0.3, 0.5, Eigen::Vector3d(0.0, 0.1, 0.1), 9);
  RansacOptions opt;
  const RansacResult a = twoPointRansac(c.prev, c.cur, c.R, opt);
  const RansacResult b = twoPointRansac(c.prev, c.cur, c.R, opt);
  EXPECT_EQ(a.inlier, b.inlier);
  EXPECT_EQ(a.t_dir, b.t_dir);
  const std::vector<Eigen::Vector3d> few(c.prev.begin(), c.prev.begin() + 4);
  const std::vector<Eigen::Vector3d> few_cur(c.cur.begin(), c.cur.begin() + 4);
  const RansacResult r = twoPointRansac(few, few_cur, c.R, opt);
  EXPECT_EQ(r.num_inliers, 4);
  EXPECT_EQ(r.inlier, std::vector<std::uint8_t>(4, 1));
}

}  // namespace
}  // namespace dsvio::frontend
