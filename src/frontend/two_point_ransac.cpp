#include "frontend/two_point_ransac.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/feature_ray.hpp"

namespace dsvio::frontend {

namespace {
struct Match {
  Eigen::Vector3d Rx_prev;  // R * ray_prev
  Eigen::Vector3d x_cur;    // ray_cur, unit when off the plane
  Eigen::Vector3d a;        // Rx_prev × x_cur: the constraint is t · a = 0
  bool on_plane = true;     // x_cur's chart
};

Match makeMatch(const Eigen::Vector3d& ray_prev, const Eigen::Vector3d& ray_cur,
                const Eigen::Matrix3d& R_prevToCur) {
  Match m;
  m.Rx_prev = R_prevToCur * ray_prev;
  m.on_plane = isPlaneRay(ray_cur);
  m.x_cur = m.on_plane ? ray_cur : ray_cur.normalized();
  m.a = m.Rx_prev.cross(m.x_cur);
  return m;
}

double residual(const Match& m, const Eigen::Vector3d& t) {
  const Eigen::Vector3d line = t.cross(m.Rx_prev);  // epipolar line of x_prev in the current image
  // Off the plane: x_cur · line / |line| is the sine of the angle to the epipolar plane.
  const double n = m.on_plane ? line.head<2>().norm() : line.norm();
  const double num = std::abs(t.dot(m.a));
  if (n < 1e-12) return num < 1e-12 ? 0.0 : std::numeric_limits<double>::infinity();
  return num / n;
}

int countInliers(const std::vector<Match>& matches, const Eigen::Vector3d& t, double thr,
                 double* cost) {
  int n = 0;
  double c = 0.0;
  for (const Match& m : matches) {
    const double r = residual(m, t);
    if (r < thr) {
      ++n;
      c += r * r;
    } else {
      c += thr * thr;
    }
  }
  *cost = c;
  return n;
}

// Unit t minimising Σ (t·a)² over the given matches (smallest eigenvector of Σ a aᵀ).
Eigen::Vector3d refineDirection(const std::vector<Match>& matches,
                                const std::vector<std::uint8_t>& in) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < matches.size(); ++i) {
    if (in[i]) A += matches[i].a * matches[i].a.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  return es.eigenvectors().col(0);
}
}  // namespace

double epipolarDistance(const Eigen::Vector3d& ray_prev, const Eigen::Vector3d& ray_cur,
                        const Eigen::Matrix3d& R_prevToCur, const Eigen::Vector3d& t_dir) {
  return residual(makeMatch(ray_prev, ray_cur, R_prevToCur), t_dir.normalized());
}

RansacResult twoPointRansac(const std::vector<Eigen::Vector3d>& ray_prev,
                            const std::vector<Eigen::Vector3d>& ray_cur,
                            const Eigen::Matrix3d& R_prevToCur, const RansacOptions& options) {
  RansacResult result;
  const size_t n = std::min(ray_prev.size(), ray_cur.size());
  result.inlier.assign(n, 1);
  result.num_inliers = static_cast<int>(n);
  if (n < static_cast<size_t>(std::max(options.min_points, 2))) return result;

  std::vector<Match> matches(n);
  for (size_t i = 0; i < n; ++i) matches[i] = makeMatch(ray_prev[i], ray_cur[i], R_prevToCur);

  std::mt19937_64 rng(options.seed);
  Eigen::Vector3d best_t = Eigen::Vector3d::UnitZ();
  int best_count = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  int needed = options.max_iterations;
  int it = 0;
  for (; it < needed && it < options.max_iterations; ++it) {
    // Modulo sampling instead of std::uniform_int_distribution: identical on every standard
    // library.
    const size_t i = static_cast<size_t>(rng() % n);
    size_t j = static_cast<size_t>(rng() % (n - 1));
    if (j >= i) ++j;
    Eigen::Vector3d t = matches[i].a.cross(matches[j].a);
    const double norm = t.norm();
    if (!(norm > 1e-15)) continue;  // both matches fit any t (e.g. pure rotation): no information
    t /= norm;
    double cost = 0.0;
    const int count = countInliers(matches, t, options.threshold, &cost);
    if (count > best_count || (count == best_count && cost < best_cost)) {
      best_count = count;
      best_cost = cost;
      best_t = t;
      const double w = static_cast<double>(count) / static_cast<double>(n);
      const double p_fail = 1.0 - w * w;
      if (p_fail <= 1e-12) {
        needed = 0;
      } else {
        needed = static_cast<int>(std::ceil(std::log(1.0 - options.confidence) / std::log(p_fail)));
      }
    }
  }
  result.iterations = it;
  if (best_count < 0) return result;  // every sample degenerate: nothing to reject

  auto classify = [&](const Eigen::Vector3d& t) {
    int count = 0;
    for (size_t k = 0; k < n; ++k) {
      result.inlier[k] = residual(matches[k], t) < options.threshold ? 1 : 0;
      count += result.inlier[k];
    }
    return count;
  };
  result.num_inliers = classify(best_t);
  // One least-squares refinement on the inliers; keep it only if it does not lose support.
  if (result.num_inliers >= 3) {
    const std::vector<std::uint8_t> before = result.inlier;
    const Eigen::Vector3d t_refined = refineDirection(matches, result.inlier);
    const int refined_count = classify(t_refined);
    if (refined_count >= result.num_inliers) {
      result.num_inliers = refined_count;
      best_t = t_refined;
    } else {
      result.inlier = before;
    }
  }
  result.t_dir = best_t;
  return result;
}

}  // namespace dsvio::frontend
