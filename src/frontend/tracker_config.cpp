#include "frontend/tracker_config.hpp"

#include <cmath>
#include <ostream>

namespace dsvio::frontend {

// Every field once, so that equality and printing cannot drift apart from the struct.
// Laid out by hand: clang-format lays this list out differently from one run to the next.
// clang-format off
#define DSVIO_TRACKER_CONFIG_FIELDS(X)                                                             \
  X(grid_rows)                                                                                     \
  X(grid_cols)                                                                                     \
  X(min_features_per_cell)                                                                         \
  X(max_features_per_cell) X(min_distance_px) X(border_px) X(detection_cooldown_frames)            \
      X(detector) X(shi_tomasi_quality) X(shi_tomasi_min_eigen) X(fast_threshold)                  \
          X(pyramid_levels) X(predicted_levels) X(stereo_tracked_levels) X(patch_size_px)          \
              X(klt_max_iterations) X(klt_epsilon) X(forward_backward_check)                       \
                  X(forward_backward_threshold_px) X(use_gyro_prediction)                          \
                      X(use_velocity_prediction) X(refine_rotation) X(gyro_bias_gain)              \
                          X(stereo_seed_depths_m) X(stereo_epipolar_threshold_px) X(use_ransac)    \
                              X(ransac_threshold_px) X(ransac_max_iterations) X(ransac_confidence) \
                                  X(ransac_seed) X(photometric) X(clahe_clip_limit) X(clahe_tiles) \
                                      X(max_track_length)
// clang-format on

std::string toString(DetectorType type) {
  return type == DetectorType::kFast ? "fast" : "shi_tomasi";
}

std::string toString(PhotometricMode mode) {
  switch (mode) {
    case PhotometricMode::kMatchRightToLeft:
      return "match_right_to_left";
    case PhotometricMode::kEqualize:
      return "equalize";
    case PhotometricMode::kClahe:
      return "clahe";
    case PhotometricMode::kNone:
      break;
  }
  return "none";
}

std::optional<PhotometricMode> parsePhotometricMode(std::string_view name) {
  for (PhotometricMode m : {PhotometricMode::kNone, PhotometricMode::kMatchRightToLeft,
                            PhotometricMode::kEqualize, PhotometricMode::kClahe}) {
    if (toString(m) == name) return m;
  }
  return std::nullopt;
}

namespace {
template <typename T>
void printValue(std::ostream& os, const T& v) {
  os << v;
}
void printValue(std::ostream& os, bool v) { os << (v ? "true" : "false"); }
void printValue(std::ostream& os, DetectorType v) { os << toString(v); }
void printValue(std::ostream& os, PhotometricMode v) { os << toString(v); }
void printValue(std::ostream& os, const std::vector<double>& v) {
  os << "[";
  for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "]";
}
}  // namespace

bool TrackerConfig::operator==(const TrackerConfig& o) const {
#define DSVIO_EQ(f) &&f == o.f
  return true DSVIO_TRACKER_CONFIG_FIELDS(DSVIO_EQ);
#undef DSVIO_EQ
}

std::ostream& operator<<(std::ostream& os, const TrackerConfig& c) {
#define DSVIO_PRINT(f) \
  os << #f ": ";       \
  printValue(os, c.f); \
  os << "\n";
  DSVIO_TRACKER_CONFIG_FIELDS(DSVIO_PRINT)
#undef DSVIO_PRINT
  return os;
}

Status validate(const TrackerConfig& c) {
  const std::string where = "frontend config";
  auto bad = [&](const std::string& what) { return Status(makeError(where, what)); };
  if (c.grid_rows < 1 || c.grid_cols < 1) return bad("grid_rows and grid_cols must be >= 1");
  if (c.min_features_per_cell < 0 || c.max_features_per_cell < 1 ||
      c.min_features_per_cell > c.max_features_per_cell) {
    return bad("need 0 <= min_features_per_cell <= max_features_per_cell, max >= 1");
  }
  if (!(c.min_distance_px >= 1.0) || !(c.border_px >= 0.0)) {
    return bad("min_distance_px must be >= 1 and border_px >= 0");
  }
  if (c.pyramid_levels < 0 || c.pyramid_levels > 6) return bad("pyramid_levels must be in [0, 6]");
  if (c.predicted_levels < 0 || c.predicted_levels > c.pyramid_levels) {
    return bad("predicted_levels must be in [0, pyramid_levels]");
  }
  if (c.stereo_tracked_levels < 0 || c.stereo_tracked_levels > c.pyramid_levels) {
    return bad("stereo_tracked_levels must be in [0, pyramid_levels]");
  }
  if (c.patch_size_px < 5 || c.patch_size_px % 2 == 0)
    return bad("patch_size_px must be odd, >= 5");
  if (c.klt_max_iterations < 1 || !(c.klt_epsilon > 0.0)) {
    return bad("klt_max_iterations must be >= 1 and klt_epsilon > 0");
  }
  if (!(c.forward_backward_threshold_px > 0.0) || !(c.stereo_epipolar_threshold_px > 0.0) ||
      !(c.ransac_threshold_px > 0.0)) {
    return bad("forward-backward, epipolar and RANSAC thresholds must be > 0");
  }
  if (c.stereo_seed_depths_m.empty()) return bad("stereo_seed_depths_m needs at least one depth");
  for (double d : c.stereo_seed_depths_m) {
    if (!(d > 0.0) || !std::isfinite(d))
      return bad("stereo_seed_depths_m must be positive and finite");
  }
  if (c.ransac_max_iterations < 1 || !(c.ransac_confidence > 0.0 && c.ransac_confidence < 1.0)) {
    return bad("ransac_max_iterations must be >= 1 and ransac_confidence in (0, 1)");
  }
  if (!(c.shi_tomasi_quality > 0.0 && c.shi_tomasi_quality < 1.0) || c.shi_tomasi_min_eigen < 0) {
    return bad("shi_tomasi_quality must be in (0, 1) and shi_tomasi_min_eigen >= 0");
  }
  if (c.fast_threshold < 1 || c.fast_threshold > 255)
    return bad("fast_threshold must be in [1, 255]");
  if (!(c.clahe_clip_limit > 0.0) || c.clahe_tiles < 1) {
    return bad("clahe_clip_limit must be > 0 and clahe_tiles >= 1");
  }
  if (!(c.gyro_bias_gain >= 0.0 && c.gyro_bias_gain <= 1.0)) {
    return bad("gyro_bias_gain must be in [0, 1]");
  }
  if (c.detection_cooldown_frames < 0) return bad("detection_cooldown_frames must be >= 0");
  if (c.max_track_length < 0) return bad("max_track_length must be >= 0 (0 = no limit)");
  return Status::ok();
}

}  // namespace dsvio::frontend
