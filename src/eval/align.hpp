// Alignment of an estimated trajectory to ground truth before computing ATE.
//
// A VIO estimate lives in its own world frame; the transform S = (s, R, t) with
// p_gt ≈ s·R·p_est + t is found in closed form from matched positions and applied to the estimate:
//   se3    Umeyama (1991) rotation + translation (s = 1),
//   sim3   Umeyama with scale (monocular-style evaluation),
//   posyaw rotation about gravity (z) + translation: the 4 unobservable directions of VIO, so the
//          error in roll/pitch stays visible (as rpg_trajectory_evaluation and OpenVINS' posyaw),
//   none   identity.
// Only positions enter the fit (as evo and rpg_trajectory_evaluation do).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "eval/associate.hpp"

namespace dsvio::eval {

enum class AlignMode { kNone, kSe3, kPosYaw, kSim3 };

// "none", "se3", "posyaw", "sim3".
std::string alignModeName(AlignMode mode);
std::optional<AlignMode> parseAlignMode(std::string_view name);

// Similarity transform from the estimate's world frame into ground truth's: p -> s·R·p + t.
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return s * (R * p) + t; }
  // Orientation is rotated only: scale does not act on rotations.
  Pose apply(const Pose& pose) const;
};

struct AlignOptions {
  AlignMode mode = AlignMode::kSe3;
  // Fit on the first n_to_align pairs only (evo's --n_to_align); <= 0 uses all.
  int n_to_align = 0;
};

// Minimum number of pairs a fit needs (se3/sim3/posyaw); `none` needs one.
constexpr size_t kMinPosesForAlignment = 3;

// Fits S mapping estimate positions onto ground-truth positions. Fails with fewer than
// kMinPosesForAlignment pairs, or for sim3 when the estimate positions do not spread.
Expected<Similarity> computeAlignment(const std::vector<PosePair>& pairs,
                                      const AlignOptions& options = {});

// Applies S to every estimate pose (ground truth unchanged).
std::vector<PosePair> applyAlignment(const std::vector<PosePair>& pairs, const Similarity& S);

// Closed forms on raw point sets (same length >= 1): minimize
// Σ |dst_k - (s·R·src_k + t)|². umeyama: with_scale false gives SE(3). posYaw: R = Rz(yaw), s = 1.
Similarity umeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                   bool with_scale);
Similarity posYaw(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst);

}  // namespace dsvio::eval
