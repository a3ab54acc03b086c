// Triangulation of one stereo feature track over camera clones.
//
// Every clone observation gives two rays (C0, and C1 through T_C0toC1). The point is initialized
// by the linear midpoint least squares over all rays (min Σ |(I - b bᵀ)(p - c)|²) or from a given
// guess, then refined by Levenberg-Marquardt on the reprojection error (in each ray's chart,
// core/feature_ray.hpp) in inverse-depth form (α, β, ρ) = (X/Z, Y/Z, 1/Z) in the first
// observation's C0 frame (as msckf_vio's initializePosition), which is well behaved for distant
// points; for a first ray beyond the normalized plane, in that frame turned to look along it. The
// result is rejected with a reason when observations are too few, rays too parallel, the point
// behind or too close to a camera, too far, or its reprojection error too large.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/rotation.hpp"

namespace dsvio::estimator {

struct TrackObservation {
  QuatJpl q_GtoC0 = QuatJpl(0, 0, 0, 1);
  Eigen::Vector3d p_C0inG = Eigen::Vector3d::Zero();
  Eigen::Vector3d ray0 = Eigen::Vector3d::UnitZ();  // left camera (core/feature_ray.hpp)
  Eigen::Vector3d ray1 = Eigen::Vector3d::UnitZ();  // right camera, when has_ray1
  bool has_ray1 = true;                             // false: seen by the left camera only
};

struct TriangulationConfig {
  int min_observations = 2;           // clones (each gives a stereo pair)
  double min_parallax_rad = 0.01;     // largest angle between any two rays
  double min_depth_m = 0.1;           // in every camera
  double max_depth_m = 100.0;         // in the anchor camera
  double max_reprojection_px = 4.58;  // largest |residual| [cam0 px]
  int max_iterations = 10;
};

enum class TriangulationStatus {
  kOk,
  kTooFewObservations,
  kLowParallax,
  kDegenerate,
  kBehindCamera,
  kTooFar,
  kLargeReprojectionError,
};
const char* toString(TriangulationStatus status);

struct TriangulationResult {
  TriangulationStatus status = TriangulationStatus::kDegenerate;
  Eigen::Vector3d p_FinG = Eigen::Vector3d::Zero();
  double max_reprojection = 0.0;  // normalized units
  double parallax_rad = 0.0;
  int iterations = 0;
  bool ok() const { return status == TriangulationStatus::kOk; }
};

// focal_px: cam0 pixels per normalized unit (the observations are normalized, the reprojection
// limit is in pixels). initial_guess_FinG: e.g. the previous estimate of the same track (skips the
// linear step).
TriangulationResult triangulateTrack(const std::vector<TrackObservation>& obs,
                                     const Eigen::Isometry3d& T_C0toC1,
                                     const TriangulationConfig& config, double focal_px,
                                     const Eigen::Vector3d* initial_guess_FinG = nullptr);

}  // namespace dsvio::estimator
