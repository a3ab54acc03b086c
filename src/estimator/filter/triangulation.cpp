#include "estimator/filter/triangulation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/feature_ray.hpp"

namespace dsvio::estimator {
namespace {

// One camera: its pose and observation.
struct View {
  Eigen::Matrix3d R_GtoC;
  Eigen::Vector3d p_CinG;
  Eigen::Vector3d ray;
};

std::vector<View> makeViews(const std::vector<TrackObservation>& obs,
                            const Eigen::Isometry3d& T_C0toC1) {
  std::vector<View> views;
  views.reserve(2 * obs.size());
  for (const TrackObservation& o : obs) {
    const Eigen::Matrix3d R_GtoC0 = jplToRot(o.q_GtoC0);
    const Eigen::Matrix3d R_GtoC1 = T_C0toC1.linear() * R_GtoC0;
    views.push_back({R_GtoC0, o.p_C0inG, o.ray0});
    if (!o.has_ray1) continue;  // a monocular observation: one ray
    views.push_back({R_GtoC1, o.p_C0inG - R_GtoC1.transpose() * T_C0toC1.translation(), o.ray1});
  }
  // The inverse depth needs the anchor's ray in front of its plane: beyond, turn the anchor's
  // frame to look along the ray.
  if (!views.empty() && !isPlaneRay(views.front().ray)) {
    View& a = views.front();
    const Eigen::Matrix3d R_AtoA =
        Eigen::Quaterniond::FromTwoVectors(a.ray, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    a.R_GtoC = R_AtoA * a.R_GtoC;
    a.ray = R_AtoA * a.ray;
  }
  return views;
}

Eigen::Vector3d rayInG(const View& v) { return (v.R_GtoC.transpose() * v.ray).normalized(); }

double maxParallax(const std::vector<View>& views) {
  double min_cos = 1.0;
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(views.size());
  for (const View& v : views) rays.push_back(rayInG(v));
  for (size_t i = 0; i < rays.size(); ++i) {
    for (size_t j = i + 1; j < rays.size(); ++j) min_cos = std::min(min_cos, rays[i].dot(rays[j]));
  }
  return std::acos(std::clamp(min_cos, -1.0, 1.0));
}

// Midpoint least squares; false when the normal matrix is (near) singular.
bool linearTriangulation(const std::vector<View>& views, Eigen::Vector3d* p_FinG) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const View& v : views) {
    const Eigen::Vector3d d = rayInG(v);
    const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += M;
    b += M * v.p_CinG;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  if (es.eigenvalues()(0) < 1e-12 * es.eigenvalues()(2)) return false;
  *p_FinG = A.ldlt().solve(b);
  return p_FinG->allFinite();
}

// Inverse-depth problem relative to the anchor camera A (views[0]).
struct InverseDepthProblem {
  std::vector<Eigen::Matrix3d> R_AtoC;
  std::vector<Eigen::Vector3d> t_AinC;  // p_C = R_AtoC p_A + t_AinC
  std::vector<Eigen::Vector3d> ray;

  // Sum of squared residuals; false when the point is behind a camera.
  bool cost(const Eigen::Vector3d& abr, double* c, double* max_err) const {
    *c = 0.0;
    *max_err = 0.0;
    const Eigen::Vector3d m(abr.x(), abr.y(), 1.0);
    for (size_t i = 0; i < ray.size(); ++i) {
      const Eigen::Vector3d h = R_AtoC[i] * m + abr.z() * t_AinC[i];
      const auto r = rayResidual(ray[i], h);
      if (!r) return false;
      const Eigen::Vector2d e = *r;
      *c += e.squaredNorm();
      *max_err = std::max(*max_err, e.norm());
    }
    return true;
  }

  void normalEquations(const Eigen::Vector3d& abr, Eigen::Matrix3d* JtJ,
                       Eigen::Vector3d* Jte) const {
    JtJ->setZero();
    Jte->setZero();
    const Eigen::Vector3d m(abr.x(), abr.y(), 1.0);
    for (size_t i = 0; i < ray.size(); ++i) {
      const Eigen::Vector3d h = R_AtoC[i] * m + abr.z() * t_AinC[i];
      Eigen::Matrix<double, 2, 3> Jpi;
      Eigen::Vector2d e;
      // The plane's rows by the reciprocal, as the refinement always computed them (rayResidual
      // divides), so pinhole tracks triangulate exactly as before.
      if (isPlaneRay(ray[i])) {
        const double iz = 1.0 / h.z();
        Jpi << iz, 0.0, -h.x() * iz * iz, 0.0, iz, -h.y() * iz * iz;
        e = ray[i].head<2>() - h.head<2>() * iz;
      } else if (const auto r = rayResidual(ray[i], h, &Jpi)) {
        e = *r;
      } else {
        continue;  // behind the ray: cost() has already refused this estimate
      }
      Eigen::Matrix3d dh;
      dh << R_AtoC[i].col(0), R_AtoC[i].col(1), t_AinC[i];
      const Eigen::Matrix<double, 2, 3> J = Jpi * dh;
      *JtJ += J.transpose() * J;
      *Jte += J.transpose() * e;
    }
  }
};

}  // namespace

const char* toString(TriangulationStatus status) {
  switch (status) {
    case TriangulationStatus::kOk:
      return "ok";
    case TriangulationStatus::kTooFewObservations:
      return "too few observations";
    case TriangulationStatus::kLowParallax:
      return "low parallax";
    case TriangulationStatus::kDegenerate:
      return "degenerate geometry";
    case TriangulationStatus::kBehindCamera:
      return "behind a camera";
    case TriangulationStatus::kTooFar:
      return "too far";
    case TriangulationStatus::kLargeReprojectionError:
      return "large reprojection error";
  }
  return "unknown";
}

TriangulationResult triangulateTrack(const std::vector<TrackObservation>& obs,
                                     const Eigen::Isometry3d& T_C0toC1,
                                     const TriangulationConfig& config, double focal_px,
                                     const Eigen::Vector3d* initial_guess_FinG) {
  TriangulationResult res;
  if (static_cast<int>(obs.size()) < std::max(1, config.min_observations)) {
    res.status = TriangulationStatus::kTooFewObservations;
    return res;
  }
  const std::vector<View> views = makeViews(obs, T_C0toC1);
  res.parallax_rad = maxParallax(views);
  if (res.parallax_rad < config.min_parallax_rad) {
    res.status = TriangulationStatus::kLowParallax;
    return res;
  }

  const View& anchor = views.front();
  Eigen::Vector3d p_FinG;
  bool have_guess = false;
  if (initial_guess_FinG != nullptr && initial_guess_FinG->allFinite()) {
    p_FinG = *initial_guess_FinG;
    have_guess = (anchor.R_GtoC * (p_FinG - anchor.p_CinG)).z() > config.min_depth_m;
  }
  if (!have_guess && !linearTriangulation(views, &p_FinG)) {
    res.status = TriangulationStatus::kDegenerate;
    return res;
  }
  const Eigen::Vector3d p_A = anchor.R_GtoC * (p_FinG - anchor.p_CinG);
  if (!(p_A.z() > 0)) {
    res.status = TriangulationStatus::kBehindCamera;
    return res;
  }

  InverseDepthProblem prob;
  for (const View& v : views) {
    const Eigen::Matrix3d R_AtoC = v.R_GtoC * anchor.R_GtoC.transpose();
    prob.R_AtoC.push_back(R_AtoC);
    prob.t_AinC.push_back(v.R_GtoC * (anchor.p_CinG - v.p_CinG));
    prob.ray.push_back(v.ray);
  }
  Eigen::Vector3d abr(p_A.x() / p_A.z(), p_A.y() / p_A.z(), 1.0 / p_A.z());
  double cost = 0.0, max_err = 0.0;
  if (!prob.cost(abr, &cost, &max_err)) {
    res.status = TriangulationStatus::kBehindCamera;
    return res;
  }
  double lambda = 1e-3;
  for (int it = 0; it < config.max_iterations; ++it) {
    res.iterations = it + 1;
    Eigen::Matrix3d JtJ;
    Eigen::Vector3d Jte;
    prob.normalEquations(abr, &JtJ, &Jte);
    bool accepted = false;
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    for (int attempt = 0; attempt < 8 && !accepted; ++attempt) {
      Eigen::Matrix3d A = JtJ;
      A.diagonal() *= (1.0 + lambda);
      step = A.ldlt().solve(Jte);
      double c_new = 0.0, e_new = 0.0;
      if (step.allFinite() && prob.cost(abr + step, &c_new, &e_new) && c_new < cost) {
        abr += step;
        cost = c_new;
        max_err = e_new;
        lambda = std::max(1e-10, lambda * 0.1);
        accepted = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!accepted || step.norm() < 1e-10 * (1.0 + abr.norm())) break;
  }

  res.max_reprojection = max_err;
  if (!(abr.z() > 0)) {
    res.status = TriangulationStatus::kBehindCamera;
    return res;
  }
  const Eigen::Vector3d m(abr.x(), abr.y(), 1.0);
  res.p_FinG = anchor.R_GtoC.transpose() * (m / abr.z()) + anchor.p_CinG;
  for (size_t i = 0; i < views.size(); ++i) {
    const double depth =
        depthAlongRay(prob.ray[i], prob.R_AtoC[i] * m + abr.z() * prob.t_AinC[i]) / abr.z();
    if (!(depth > config.min_depth_m)) {
      res.status = TriangulationStatus::kBehindCamera;
      return res;
    }
  }
  if (1.0 / abr.z() > config.max_depth_m) {
    res.status = TriangulationStatus::kTooFar;
    return res;
  }
  if (!(max_err <= config.max_reprojection_px / focal_px)) {
    res.status = TriangulationStatus::kLargeReprojectionError;
    return res;
  }
  res.status = TriangulationStatus::kOk;
  return res;
}

}  // namespace dsvio::estimator
