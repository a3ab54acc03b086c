// SLAM landmarks beside the MSCKF features (a hybrid MSCKF-SLAM filter, as OpenVINS keeps its
// "SLAM features"): up to `max_landmarks` long-lived features live in the state (global XYZ,
// landmark_state.hpp) and are updated by their stereo observation in every frame.
//
// Life cycle (driven by MsckfEstimator::processFrame, msckf_estimator_slam.cpp):
// - Promotion: a live track that reached max_track_length (the MSCKF would use it now and consume
//   its observations) or that has observations in a clone leaving the window (it outlived the
//   window; the MSCKF would use those now), while there is room. Its stacked, OC-modified stereo
//   system over its clones [H_x H_f r] is split by the QR of H_f: the rows orthogonal to H_f are
//   exactly the MSCKF's projected feature (used in the frame's MSCKF update, gated as any track,
//   within the row budget); the 3 remaining rows (H_f triangular, invertible) initialize the
//   landmark after that update (initializeLandmark: delayed initialization, no information
//   used twice). They are re-linearized at the updated clones (same point p_F): the update moved
//   the clones, and the landmark mean must follow (r₁ ≈ r₁,before - H_x,1 δx̂).
// - Update: every later frame, the landmark's stereo observation in the new clone: residual 4,
//   H over [clone 6 | landmark 3], gated by its Mahalanobis distance at the χ²(4) quantile; all
//   passing observations in one stacked update after the MSCKF update.
// - Removal: not seen in the frame, behind a camera, or failing the gate on two frames in a row
//   (one miss is skipped: a consistent filter fails a 95 % gate on 5 % of good observations):
//   marginalized. A landmark depends on no clone after initialization, so the clone policy removes
//   clones freely. The frontend continues a track under a fresh id after tracker.max_track_length
//   frames (default 20, the same as estimator.max_track_length): its landmark then ends as lost
//   a frame or two after promotion; with tracker.max_track_length 0 it lives as long as the track.
// Consistency (OC-EKF, as the MSCKF features; stereo_measurement.hpp): each observation's
// Jacobian is evaluated at the current estimates and then constrained with the clone's
// augmentation-time pose and the landmark's FIRST estimate, so that H_x N_clone + H_f N_F = 0 for
// translation and yaw with N_F = [I | -[p_F,first]× g] fixed over the landmark's life; the
// initialization maps the clones' nullspace onto exactly that N_F.
// With the cameras' calibration in the state (options.calib), the landmark rows carry its columns
// as the MSCKF rows do (calib_measurement.hpp): the initializing rows over [clones | calibration],
// each update over [clone | landmarks | calibration]; rows that took the calibration as known
// made the landmarks and the calibration states pull against each other.
// Row budget: the promoted tracks' MSCKF rows are inside it (they are due live tracks); the
// landmark update (≤ 4 max_landmarks rows) is not: its observations cannot wait (the clone they
// relate to may leave the window this frame) and its size is bounded by construction.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "core/status.hpp"
#include "estimator/filter/chi2.hpp"
#include "estimator/filter/feature_map.hpp"
#include "estimator/filter/feature_update.hpp"
#include "estimator/filter/stereo_measurement.hpp"
#include "estimator/slam/landmark_state.hpp"
#include "estimator/state/msckf_state.hpp"
#include "estimator/state/value_list.hpp"

namespace dsvio::estimator {

// A track's linearized stereo system split for a delayed landmark initialization.
struct LandmarkInitSystem {
  // Rows orthogonal to H_f: the MSCKF update; its `removed` rows (3 × (6M + calibration) over
  // msckf.clones, msckf.calib_vars) are the landmark's H_x.
  ProjectedFeature msckf;
  Eigen::Matrix3d H_f = Eigen::Matrix3d::Zero();  // upper triangular
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_FinG = Eigen::Vector3d::Zero();  // linearization point (first estimate)
};

// The track's observations in `clones` at p_FinG (OC-modified when options say so, as
// projectFeature). False when a point is behind a camera, fewer than 2 clones, or H_f singular.
bool landmarkInitSystem(const MsckfState& state, const FeatureTrack& track,
                        const std::vector<CloneId>& clones, const Eigen::Vector3d& p_FinG,
                        const FeatureJacobianOptions& options, LandmarkInitSystem* out);

// One stereo observation of a landmark in a clone: residual z - h and H_x (clone), H_f
// (landmark); with the OC constraint at the clone's null pose and the landmark's first estimate.
// Adds a landmark to the state from the invertible part of a linearized measurement
// r = H_x x̃_B + H_f p̃_F + n, n ~ N(0, σ² I) (H_f 3×3 invertible, H_x over the variables `from`):
// p_F ← p̂_F + H_f⁻¹ r, P_FF = H_f⁻¹ (H_x P_BB H_xᵀ + σ² I) H_f⁻ᵀ, P_Fx = -H_f⁻¹ H_x P_Bx (the
// delayed initialization: the rest of the rows go to an update).
Expected<LandmarkVariable*> initializeLandmark(MsckfState* state, const LandmarkState& landmark,
                                               const VariableList& from, const Eigen::MatrixXd& H_x,
                                               const Eigen::Matrix3d& H_f, const Eigen::Vector3d& r,
                                               double sigma2);

// With options.calib, H_c (4 × calib.cols()) gets the calibration's columns and the residual is
// taken against the prediction π(p) + A δk; H_c may be null without calibration states.
bool landmarkJacobians(const CloneState& clone, const LandmarkState& landmark,
                       const StereoObservation& obs, const FeatureJacobianOptions& options,
                       StereoJacobians* out, Eigen::MatrixXd* H_c = nullptr);

struct SlamStats {
  std::uint64_t promoted = 0;
  std::uint64_t observations_used = 0;
  std::uint64_t rejected_gating = 0;  // observations over the gate (skipped; twice: dropped)
  std::uint64_t marginalized = 0;     // landmarks removed (lost, behind, gated out)
  std::uint64_t updates_failed = 0;
  int landmarks = 0;  // in the state after the last frame
};

class SlamLandmarks {
 public:
  explicit SlamLandmarks(int max_landmarks = 0) : max_(max_landmarks) {}
  bool enabled() const { return max_ > 0; }
  // Forgets every landmark (after the state was initialized or cleared again).
  void clear();
  // The landmarks in the state, in the order added.
  const ValueList<LandmarkState>& landmarks() const { return landmark_values_; }
  const LandmarkState* find(LandmarkId id) const;

  // After the frame is in the feature map: takes this frame's observations of the landmarks out
  // of their tracks. Each such track keeps only its newest observation, so it continues (the
  // tracking rate and the frontend's id stay) but never reaches an MSCKF update.
  void takeObservations(CloneId current, FeatureMap* features);
  bool hasRoom() const { return static_cast<int>(in_state_.size() + pending_.size()) < max_; }
  // A landmark in the state or waiting for its initialization.
  bool holds(LandmarkId id) const;
  // A promoted track (its observations in `clones`, triangulated at p_FinG): initialized by
  // finishFrame, after the MSCKF update that uses its other rows.
  void addPending(const FeatureTrack& track, std::vector<CloneId> clones,
                  const Eigen::Vector3d& p_FinG);

  // After the frame's MSCKF update, before clones leave: the landmarks' update with the frame's
  // observations in clone `current`, the lost ones marginalized, the promoted ones initialized.
  Status finishFrame(MsckfState* state, CloneId current, const FeatureJacobianOptions& options,
                     double sigma2, bool gating, Chi2Table* chi2);

  const SlamStats& stats() const { return stats_; }

 private:
  void listLandmarks();
  Status marginalize(LandmarkId id, MsckfState* state);

  int max_ = 0;
  std::vector<LandmarkVariable*> in_state_;  // owned by the state
  ValueList<LandmarkState> landmark_values_;
  std::map<LandmarkId, StereoObservation> seen_;  // this frame's observations
  std::map<LandmarkId, int> gated_;               // consecutive gate failures
  struct Pending {
    FeatureTrack track;
    std::vector<CloneId> clones;
    Eigen::Vector3d p_FinG;
  };
  std::vector<Pending> pending_;
  SlamStats stats_;
};

}  // namespace dsvio::estimator
