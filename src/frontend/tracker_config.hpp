// Settings of the stereo KLT tracker (StereoTracker), with defaults tuned for EuRoC (752x480 global
// shutter stereo at 20 Hz). Equality and printing make configurations comparable and loggable.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"

namespace dsvio::frontend {

enum class DetectorType { kShiTomasi, kFast };

// How left and right images are made photometrically comparable before KLT.
enum class PhotometricMode {
  kNone,              // raw images
  kMatchRightToLeft,  // remap right intensities so its histogram matches the left one (stereo gain)
  kEqualize,          // global histogram equalization of both images
  kClahe,             // contrast-limited adaptive equalization of both images
};

std::string toString(DetectorType type);
std::string toString(PhotometricMode mode);
// The mode toString names ("none", "match_right_to_left", "equalize", "clahe"); nullopt otherwise.
std::optional<PhotometricMode> parsePhotometricMode(std::string_view name);

struct TrackerConfig {
  // ---- Grid detection ------------------------------------------------------------------------
  int grid_rows = 4;
  int grid_cols = 5;
  int min_features_per_cell = 7;   // a cell with fewer is "thin" and gets new detections
  int max_features_per_cell = 10;  // cap; surplus tracks in a cell are dropped (youngest first)
  double min_distance_px = 15.0;   // between a new feature and any other
  double border_px = 8.0;          // no feature closer to the image edge
  // A thin cell whose new corners all failed to match in the right image is not searched again
  // for this many frames: out-of-stereo-view or badly textured cells would otherwise cost a
  // detection and a full-pyramid stereo search every frame for nothing. (A cell without any
  // corner is searched again at once: that is cheap, and needed after a dark frame.)
  int detection_cooldown_frames = 5;
  DetectorType detector = DetectorType::kFast;  // 3-4x cheaper than Shi-Tomasi per cell
  double shi_tomasi_quality = 0.01;             // relative to the strongest corner of the cell
  double shi_tomasi_min_eigen = 3e-4;           // absolute floor on the min eigenvalue (flat areas)
  int fast_threshold = 15;

  // ---- KLT -----------------------------------------------------------------------------------
  int pyramid_levels = 3;    // levels above the full-resolution image (new features, fallbacks)
  int predicted_levels = 1;  // levels for gyro-predicted temporal tracking (failures retry with
                             // pyramid_levels)
  int stereo_tracked_levels = 0;  // levels for stereo matching at a track's last depth (same)
  int patch_size_px = 11;         // square window side (odd); KLT cost grows with its area
  int klt_max_iterations = 30;
  double klt_epsilon = 0.01;           // [px] stop when an iteration moves less
  bool forward_backward_check = true;  // re-track current -> previous on the left image
  double forward_backward_threshold_px = 0.5;

  // ---- Motion prediction ---------------------------------------------------------------------
  bool use_gyro_prediction = true;  // seed temporal KLT with the gyro-integrated rotation
  // ... and with the translation of the previous frame's measured motion (constant velocity) at
  // each track's stereo depth: fast translation moves near points beyond the pyramid's reach.
  bool use_velocity_prediction = true;
  // Refine each frame's rotation from the stereo tracks (robust 3D-2D Gauss-Newton) and use it for
  // RANSAC; track the gyro bias from the difference (prediction of the next frames).
  bool refine_rotation = true;
  double gyro_bias_gain = 0.2;  // per-frame low-pass gain of the bias estimate (0: no estimate)

  // ---- Stereo --------------------------------------------------------------------------------
  // Depths tried, in order, to seed a new feature in the right image when no neighbouring track
  // gives one (near points have disparities beyond the pyramid's capture range from far seeds).
  std::vector<double> stereo_seed_depths_m = {5.0, 1.5, 0.6};
  double stereo_epipolar_threshold_px = 2.0;

  // ---- Outlier rejection (two-point RANSAC with the gyro rotation) ----------------------------
  bool use_ransac = true;
  double ransac_threshold_px = 1.5;  // epipolar distance, converted with the mean focal length
  int ransac_max_iterations = 100;
  double ransac_confidence = 0.995;
  std::uint64_t ransac_seed = 42;

  // ---- Photometric ---------------------------------------------------------------------------
  PhotometricMode photometric = PhotometricMode::kMatchRightToLeft;
  double clahe_clip_limit = 2.0;
  int clahe_tiles = 8;

  // ---- Track lifetime ------------------------------------------------------------------------
  // A track observed in more frames continues under a fresh id (0 = never): the estimator sees
  // the old track end and a new one start at the same corner, with no detection cost. Keeps
  // tracks about as long as the estimator's window. At most ceil(tracks / max_track_length) are
  // renewed per frame (oldest first), so tracks born together do not all change id at once.
  int max_track_length = 20;

  bool operator==(const TrackerConfig& other) const;
  bool operator!=(const TrackerConfig& other) const { return !(*this == other); }
};

// Multi-line "key: value" listing of every field.
std::ostream& operator<<(std::ostream& os, const TrackerConfig& config);

// Rejects values the tracker cannot work with (non-positive grid, even patch, ...).
Status validate(const TrackerConfig& config);

}  // namespace dsvio::frontend
