// Scores feature tracks against ground truth, independently of any estimator: each track is
// triangulated with the TRUE body poses and the rig calibration (linear least squares, then
// Gauss-Newton on the reprojection error), and the reprojection error of its observations is
// reported in pixels; every stereo match also gets its distance to the calibrated epipolar line.
// Tracking noise, drift and outliers all show up as reprojection error; a perfect tracker on
// perfect ground truth scores zero.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/feature_measurements.hpp"
#include "core/types.hpp"
#include "frontend/epipolar_field.hpp"

namespace dsvio::frontend {

// Reprojection error of the observations of tracks seen in [min_frames, max_frames] frames.
// Tracking noise scores the same at every length; drift (a track sliding off its point) grows with
// it, and so does the ground truth's own error (a long track spans more of it), which this scoring
// cannot tell apart from drift.
struct LengthBucket {
  int min_frames = 0;
  int max_frames = 0;  // 0: no upper bound
  std::size_t tracks = 0;
  double reprojection_median_px = 0.0;  // 0 when the bucket has no tracks
};

struct TrackScore {
  std::size_t tracks_total = 0;
  std::size_t tracks_scored = 0;  // observed in >= min_frames frames and triangulated
  std::size_t tracks_failed = 0;  // long enough but not triangulable (behind a camera, degenerate)
  std::vector<double> reprojection_px;  // per observation (left and right) of the scored tracks
  std::vector<double> epipolar_px;      // per stereo match, every frame
  double reprojection_median_px = 0.0;
  double reprojection_mean_px = 0.0;
  double reprojection_p90_px = 0.0;
  double epipolar_median_px = 0.0;
  double epipolar_within_1px_pct = 0.0;  // % of stereo matches within 1 px of the epipolar line
  EpipolarField epipolar_field;          // the epipolar error split into calibration and matching
  std::vector<LengthBucket> by_length;   // 2-5, 6-10, 11-20, 21-40, 41+ frames (empty ones too;
                                         // the first from min_frames when that is 1)
};

struct ScoringOptions {
  int min_frames = 2;  // tracks seen in fewer frames are not triangulated (a lone stereo pair
                       // fits itself up to its epipolar error and would flatter the figure)
};

// One observation of a point: the observing camera's pose and the normalized coordinates.
struct CameraObservation {
  Eigen::Matrix3d R_GtoC = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_CinG = Eigen::Vector3d::Zero();
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
};

// Predicted minus observed normalized coordinates of p_FinG, with the Jacobian wrt p_FinG;
// nullopt when the point is not in front of the camera.
std::optional<Eigen::Vector2d> observationResidual(const Eigen::Vector3d& p_FinG,
                                                   const CameraObservation& obs,
                                                   Eigen::Matrix<double, 2, 3>* J = nullptr);

// Linear least squares, then Gauss-Newton on the normalized reprojection error. nullopt for a
// degenerate configuration or a point behind any observing camera.
std::optional<Eigen::Vector3d> triangulate(const std::vector<CameraObservation>& observations);

// body_poses[k] is the true pose of I in G at measurements[k].t_ns; nullopt skips frame k (no
// ground truth there) for triangulation.
TrackScore scoreTracks(const std::vector<FeatureMeasurements>& measurements,
                       const std::vector<std::optional<Pose>>& body_poses,
                       const StereoRigCalibration& rig, const ScoringOptions& options = {});

// Epipolar figures only (no ground truth needed).
void scoreEpipolar(const std::vector<FeatureMeasurements>& measurements,
                   const StereoRigCalibration& rig, TrackScore& score);

// Ground truth at t_ns: linear position, slerp orientation between the bracketing rows; nullopt
// outside the covered span or across a gap longer than max_gap_ns.
std::optional<Pose> interpolateGroundTruth(const std::vector<GroundTruthState>& ground_truth,
                                           TimeNs t_ns, TimeNs max_gap_ns = 50'000'000);

}  // namespace dsvio::frontend
