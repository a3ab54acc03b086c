#include "estimator/msckf/msckf_config.hpp"

#include <cmath>

namespace dsvio::estimator {

Status MsckfConfig::validate() const {
  const char* where = "estimator config";
  if (!(gravity_mps2 > 0)) return makeError(where, "gravity must be positive");
  if (!(noise_from_data.window_s > 0) || !(noise_from_data.min_span_s >= 0) ||
      noise_from_data.min_span_s > noise_from_data.window_s) {
    return makeError(where, "noise_from_data: window_s must be positive and >= min_span_s >= 0");
  }
  if (!(feature_sigma_px > 0)) return makeError(where, "feature_sigma_px must be positive");
  if (!(triangulation.max_reprojection_px > 0)) {
    return makeError(where, "triangulation.max_reprojection_px must be positive");
  }
  const FeatureNoiseMeterConfig& fn = feature_noise_from_data;
  if (fn.window_frames < 1 || fn.min_rows < 0 || !(fn.min_ratio > 0) || !(fn.min_ratio <= 1) ||
      !(fn.max_ratio >= 1) || !std::isfinite(fn.max_ratio)) {
    return makeError(where,
                     "feature_noise_from_data: window_frames >= 1, min_rows >= 0 and "
                     "0 < min_ratio <= 1 <= max_ratio (finite) are required");
  }
  if (max_clones < 3) return makeError(where, "max_clones must be at least 3");
  if (min_track_length < 2) return makeError(where, "min_track_length must be at least 2");
  if (max_track_length != 0 && max_track_length < min_track_length) {
    return makeError(where, "max_track_length must be 0 (off) or >= min_track_length");
  }
  if (slam_features < 0) return makeError(where, "slam_features must be >= 0 (0: none)");
  if (max_update_rows < 0) return makeError(where, "max_update_rows must be >= 0 (0: no budget)");
  if (!(chi2_probability > 0 && chi2_probability < 1)) {
    return makeError(where, "chi2_probability must be in (0, 1)");
  }
  const KeyframePolicyConfig& k = keyframe;
  if (!(k.min_parallax_px > 0) || k.min_tracked_features < 0 || k.clones_per_removal < 1 ||
      k.clones_per_removal >= max_clones) {
    return makeError(where,
                     "keyframe policy: min_parallax must be positive, min_tracked_features >= 0, "
                     "clones_per_removal in [1, max_clones)");
  }
  DSVIO_RETURN_IF_ERROR(calib.validate());
  if (!(max_frame_extrapolation_s >= 0) || !(max_imu_gap_s > 0)) {
    return makeError(where, "time tolerances must be positive");
  }
  return Status::ok();
}

}  // namespace dsvio::estimator
