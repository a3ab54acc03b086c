#include "estimator/init/dynamic_init_vision.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "estimator/dynamic_init_vision";

struct Match {
  const StereoPoint* a = nullptr;
  const StereoPoint* b = nullptr;
};

Eigen::Vector2d project(const Eigen::Vector3d& X) { return X.head<2>() / X.z(); }

Eigen::Matrix<double, 2, 3> projectJacobian(const Eigen::Vector3d& X) {
  Eigen::Matrix<double, 2, 3> J;
  const double iz = 1.0 / X.z();
  J << iz, 0, -X.x() * iz * iz, 0, iz, -X.y() * iz * iz;
  return J;
}

// Rigid fit X_B ≈ R X_A + t (Kabsch/Horn, no scale).
bool fitRigid(const std::vector<Eigen::Vector3d>& A, const std::vector<Eigen::Vector3d>& B,
              Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  const double n = static_cast<double>(A.size());
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < A.size(); ++i) {
    ca += A[i] / n;
    cb += B[i] / n;
  }
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < A.size(); ++i) S += (B[i] - cb) * (A[i] - ca).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()(1) < 1e-9) return false;  // collinear sample
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  *R = svd.matrixU() * D * svd.matrixV().transpose();
  *t = cb - *R * ca;
  return true;
}

// Largest reprojection error of a match's A point in B and B point in A (left cameras).
double matchError(const Match& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  const Eigen::Vector3d Xb = R * m.a->X_C0 + t;
  const Eigen::Vector3d Xa = R.transpose() * (m.b->X_C0 - t);
  if (Xb.z() <= 0 || Xa.z() <= 0) return 1e9;
  return std::max((project(Xb) - m.b->xy0).norm(), (project(Xa) - m.a->xy0).norm());
}

// Normal equations of the reprojection errors of `set` in both directions and both cameras, for
// the perturbation R ← Exp(δθ) R, t ← t + δp of X_B = R X_A + t.
struct Normal {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
  double ssr = 0.0;
  int residuals = 0;
};

Normal normalEquations(const std::vector<const Match*>& set, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& t, const Eigen::Isometry3d& T_C0toC1) {
  const Eigen::Matrix3d R01 = T_C0toC1.linear();
  const Eigen::Vector3d t01 = T_C0toC1.translation();
  Normal ne;
  // Each point's 4 residuals (its projections into the other frame's two cameras) are weighted by
  // their covariance in units of the image noise σ²: 2 I (both frames' image noise) plus the
  // stereo depth error along the projected ray direction, σ_d² = 2 σ² d⁴ / b² (disparity noise
  // √2 σ). Without it, far points' depth errors bias the rotation/translation (they trade off).
  const double b2 = std::max(t01.squaredNorm(), 1e-6);
  const auto add = [&](const Eigen::Vector3d& X, const Eigen::Matrix<double, 3, 6>& dX,
                       const Eigen::Vector3d& dX_dd, double depth, const Eigen::Vector2d& obs0,
                       const Eigen::Vector2d& obs1) {
    const Eigen::Vector3d X1 = R01 * X + t01;
    if (X.z() <= 0 || X1.z() <= 0) return;
    Eigen::Matrix<double, 4, 1> r;
    r << obs0 - project(X), obs1 - project(X1);
    Eigen::Matrix<double, 4, 3> P;
    P << projectJacobian(X), projectJacobian(X1) * R01;
    const Eigen::Matrix<double, 4, 6> J = P * dX;
    const Eigen::Matrix<double, 4, 1> u = P * dX_dd;
    const double k = 2.0 * depth * depth * depth * depth / b2;
    // (2 I + k u uᵀ)⁻¹ by Sherman-Morrison.
    const Eigen::Matrix4d W =
        0.5 * (Eigen::Matrix4d::Identity() - (k / (2.0 + k * u.squaredNorm())) * u * u.transpose());
    ne.H += J.transpose() * W * J;
    ne.g += J.transpose() * W * r;
    ne.ssr += r.dot(W * r);
    ne.residuals += 4;
  };
  for (const Match* m : set) {
    // A's point in B: X_B = R X_A + t.
    const Eigen::Vector3d RXa = R * m->a->X_C0;
    Eigen::Matrix<double, 3, 6> dXb;
    dXb << -skew(RXa), Eigen::Matrix3d::Identity();
    const double da = m->a->X_C0.z();
    add(RXa + t, dXb, RXa / da, da, m->b->xy0, m->b->xy1);
    // B's point in A: X_A = Rᵀ (X_B - t), with Rᵀ ← Rᵀ Exp(-δθ).
    const Eigen::Vector3d d = m->b->X_C0 - t;
    Eigen::Matrix<double, 3, 6> dXa;
    dXa << R.transpose() * skew(d), -R.transpose();
    const double db = m->b->X_C0.z();
    add(R.transpose() * d, dXa, R.transpose() * m->b->X_C0 / db, db, m->a->xy0, m->a->xy1);
  }
  return ne;
}

bool gaussNewtonStep(const Normal& ne, Eigen::Matrix3d* R, Eigen::Vector3d* t) {
  const Eigen::Matrix<double, 6, 1> dx =
      (ne.H + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(ne.g);
  if (!dx.allFinite()) return false;
  *R = orthonormalize(expSO3(dx.head<3>()) * *R);
  *t += dx.tail<3>();
  return true;
}

struct TwoViewResult {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Eigen::Matrix<double, 6, 6> cov;
  double rms = 0.0;
};

// Two-view bundle adjustment: the pose and every point (in A's left camera, from its stereo
// triangulation) against all four observations of each point, points eliminated by the Schur
// complement. The maximum-likelihood motion: unlike the fixed-point fits, the stereo depth errors
// do not bias it.
TwoViewResult twoViewAdjustment(const std::vector<const Match*>& set, Eigen::Matrix3d R,
                                Eigen::Vector3d t, const Eigen::Isometry3d& T_C0toC1,
                                int iterations) {
  const Eigen::Matrix3d R01 = T_C0toC1.linear();
  const Eigen::Vector3d t01 = T_C0toC1.translation();
  std::vector<Eigen::Vector3d> X(set.size());
  for (size_t i = 0; i < set.size(); ++i) X[i] = set[i]->a->X_C0;
  using M36 = Eigen::Matrix<double, 3, 6>;
  using M6 = Eigen::Matrix<double, 6, 6>;
  using V6 = Eigen::Matrix<double, 6, 1>;
  M6 S = M6::Identity();
  double ssr = 0.0;
  int used = 0;
  for (int it = 0; it <= iterations; ++it) {
    S.setZero();
    V6 b = V6::Zero();
    ssr = 0.0;
    used = 0;
    std::vector<Eigen::Matrix3d> Hpp_inv(set.size());
    std::vector<M36> Hpx(set.size());
    std::vector<Eigen::Vector3d> gp(set.size());
    std::vector<bool> ok(set.size(), false);
    for (size_t i = 0; i < set.size(); ++i) {
      const Match& m = *set[i];
      const Eigen::Vector3d XA1 = R01 * X[i] + t01;
      const Eigen::Vector3d XB = R * X[i] + t;
      const Eigen::Vector3d XB1 = R01 * XB + t01;
      if (X[i].z() <= 0 || XA1.z() <= 0 || XB.z() <= 0 || XB1.z() <= 0) continue;
      Eigen::Matrix<double, 8, 1> r;
      r << m.a->xy0 - project(X[i]), m.a->xy1 - project(XA1), m.b->xy0 - project(XB),
          m.b->xy1 - project(XB1);
      Eigen::Matrix<double, 8, 3> Jp;
      Jp << projectJacobian(X[i]), projectJacobian(XA1) * R01, projectJacobian(XB) * R,
          projectJacobian(XB1) * R01 * R;
      M36 dXB;
      dXB << -skew(R * X[i]), Eigen::Matrix3d::Identity();
      Eigen::Matrix<double, 8, 6> Jx = Eigen::Matrix<double, 8, 6>::Zero();
      Jx.middleRows<2>(4) = projectJacobian(XB) * dXB;
      Jx.middleRows<2>(6) = projectJacobian(XB1) * R01 * dXB;
      const Eigen::Matrix3d Hpp = Jp.transpose() * Jp + 1e-12 * Eigen::Matrix3d::Identity();
      Hpp_inv[i] = Hpp.inverse();
      Hpx[i] = Jp.transpose() * Jx;
      gp[i] = Jp.transpose() * r;
      ok[i] = true;
      S += Jx.transpose() * Jx - Hpx[i].transpose() * Hpp_inv[i] * Hpx[i];
      b += Jx.transpose() * r - Hpx[i].transpose() * Hpp_inv[i] * gp[i];
      ssr += r.squaredNorm();
      ++used;
    }
    if (it == iterations || used < 3) break;
    const V6 dx = (S + 1e-12 * M6::Identity()).ldlt().solve(b);
    if (!dx.allFinite()) break;
    for (size_t i = 0; i < set.size(); ++i) {
      if (ok[i]) X[i] += Hpp_inv[i] * (gp[i] - Hpx[i] * dx);
    }
    R = orthonormalize(expSO3(dx.head<3>()) * R);
    t += dx.tail<3>();
  }
  TwoViewResult out;
  out.R = R;
  out.t = t;
  // 8 residuals and 3 unknowns per point, 6 for the pose.
  const int dof = std::max(1, 5 * used - 6);
  out.cov = (ssr / dof) * S.inverse();
  out.rms = std::sqrt(ssr / std::max(1, 8 * used));
  return out;
}

}  // namespace

StereoFrame triangulateStereo(const FeatureMeasurements& frame, const Eigen::Isometry3d& T_C0toC1,
                              const StereoVisionConfig& config) {
  StereoFrame out;
  out.t_ns = frame.t_ns;
  const Eigen::Matrix3d R = T_C0toC1.linear();
  const Eigen::Vector3d t = T_C0toC1.translation();
  for (const FeatureObservation& f : frame.features) {
    // The start works on the normalized plane: rays beyond it are left to the filter.
    if (!f.has_ray1 || !f.ray0.allFinite() || !f.ray1.allFinite()) continue;
    const auto p0 = planeCoordinates(f.ray0), p1 = planeCoordinates(f.ray1);
    if (!p0 || !p1) continue;
    // Depth d along b0 with R (d b0) + t ∥ b1: least squares on b1 × (R b0 d + t) = 0.
    const Eigen::Vector2d xy0 = *p0, xy1 = *p1;
    const Eigen::Vector3d b0(xy0.x(), xy0.y(), 1.0);
    const Eigen::Vector3d b1(xy1.x(), xy1.y(), 1.0);
    const Eigen::Vector3d A = b1.cross(R * b0);
    const Eigen::Vector3d c = b1.cross(t);
    const double aa = A.squaredNorm();
    if (aa < 1e-12) continue;
    const double d = -A.dot(c) / aa;
    if (!(d >= config.min_depth_m && d <= config.max_depth_m)) continue;
    const Eigen::Vector3d X = d * b0;
    const Eigen::Vector3d X1 = R * X + t;
    if (X1.z() <= 0 || (project(X1) - xy1).norm() > config.max_stereo_error) continue;
    out.points.push_back({f.id, X, xy0, xy1});
  }
  std::sort(out.points.begin(), out.points.end(),
            [](const StereoPoint& p, const StereoPoint& q) { return p.id < q.id; });
  return out;
}

Expected<RelativePose> relativePose(const StereoFrame& a, const StereoFrame& b,
                                    const Eigen::Isometry3d& T_C0toC1,
                                    const StereoVisionConfig& config, std::uint64_t seed) {
  std::vector<Match> matches;
  for (size_t i = 0, j = 0; i < a.points.size() && j < b.points.size();) {
    if (a.points[i].id < b.points[j].id) {
      ++i;
    } else if (b.points[j].id < a.points[i].id) {
      ++j;
    } else {
      matches.push_back({&a.points[i++], &b.points[j++]});
    }
  }
  RelativePose out;
  out.common = static_cast<int>(matches.size());
  if (out.common < std::max(config.min_inliers, 3)) {
    return makeError(kWhere, fmt::format("{} stereo points in common (need {})", out.common,
                                         config.min_inliers));
  }

  // RANSAC over 3-point rigid fits, scored by the inlier count (ties: the smaller error sum).
  std::mt19937_64 rng(seed);
  const auto n = static_cast<std::uint64_t>(matches.size());
  Eigen::Matrix3d R_best = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_best = Eigen::Vector3d::Zero();
  int best = -1;
  double best_cost = 0.0;
  for (int it = 0; it < config.ransac_iterations; ++it) {
    std::uint64_t k[3];
    k[0] = rng() % n;
    do k[1] = rng() % n;
    while (k[1] == k[0]);
    do k[2] = rng() % n;
    while (k[2] == k[0] || k[2] == k[1]);
    std::vector<Eigen::Vector3d> A, B;
    for (std::uint64_t s : k) {
      A.push_back(matches[s].a->X_C0);
      B.push_back(matches[s].b->X_C0);
    }
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    if (!fitRigid(A, B, &R, &t)) continue;
    // The 3-point rigid fit suffers from the stereo depth noise: refine it on the sample's
    // reprojections (a P3P-like hypothesis).
    const std::vector<const Match*> sample = {&matches[k[0]], &matches[k[1]], &matches[k[2]]};
    bool ok = true;
    for (int s = 0; s < 3 && ok; ++s)
      ok = gaussNewtonStep(normalEquations(sample, R, t, T_C0toC1), &R, &t);
    if (!ok) continue;
    int count = 0;
    double cost = 0.0;
    for (const Match& m : matches) {
      const double e = matchError(m, R, t);
      if (e < config.inlier_threshold) {
        ++count;
        cost += e;
      }
    }
    if (count > best || (count == best && cost < best_cost)) {
      best = count;
      best_cost = cost;
      R_best = R;
      t_best = t;
    }
  }
  if (best < config.min_inliers) {
    return makeError(kWhere, fmt::format("{} RANSAC inliers of {} (need {})", std::max(best, 0),
                                         out.common, config.min_inliers));
  }

  // Gauss-Newton on all inliers, re-selected each step.
  Eigen::Matrix3d R = R_best;
  Eigen::Vector3d t = t_best;
  Normal ne;
  int inliers = 0;
  for (int it = 0; it <= config.refine_iterations; ++it) {
    std::vector<const Match*> in;
    for (const Match& m : matches) {
      if (matchError(m, R, t) < config.inlier_threshold) in.push_back(&m);
    }
    inliers = static_cast<int>(in.size());
    if (inliers < config.min_inliers) {
      return makeError(kWhere, fmt::format("{} inliers after refinement of {} (need {})", inliers,
                                           out.common, config.min_inliers));
    }
    ne = normalEquations(in, R, t, T_C0toC1);
    if (it == config.refine_iterations) break;
    if (!gaussNewtonStep(ne, &R, &t)) return makeError(kWhere, "degenerate relative pose");
  }
  std::vector<const Match*> in;
  for (const Match& m : matches) {
    if (matchError(m, R, t) < config.inlier_threshold) in.push_back(&m);
  }
  if (static_cast<int>(in.size()) < config.min_inliers) {
    return makeError(kWhere, fmt::format("{} inliers after refinement of {} (need {})", in.size(),
                                         out.common, config.min_inliers));
  }
  const TwoViewResult ba = twoViewAdjustment(in, R, t, T_C0toC1, config.bundle_iterations);
  out.R_AtoB = ba.R;
  out.p_AinB = ba.t;
  out.inliers = static_cast<int>(in.size());
  out.rms = ba.rms;
  out.cov = ba.cov;
  return out;
}

}  // namespace dsvio::estimator
