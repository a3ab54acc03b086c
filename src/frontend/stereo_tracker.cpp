#include "frontend/stereo_tracker.hpp"

#include <algorithm>
#include <chrono>

#include "core/rotation.hpp"
#include "frontend/grid_detector.hpp"
#include "frontend/gyro_prediction.hpp"
#include "frontend/image_view.hpp"
#include "frontend/motion_refinement.hpp"
#include "frontend/photometric.hpp"
#include "frontend/warm_up.hpp"

namespace dsvio::frontend {

namespace {
// Milliseconds since `since`, and restarts it.
double lap(std::chrono::steady_clock::time_point& since) {
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - since).count();
  since = now;
  return ms;
}
}  // namespace

Expected<StereoTracker> StereoTracker::create(const StereoRigCalibration& rig,
                                              const TrackerConfig& config) {
  DSVIO_RETURN_IF_ERROR(validate(config));
  DSVIO_RETURN_IF_ERROR(validate(rig, "frontend calibration"));
  return StereoTracker(rig, config);
}

StereoTracker::StereoTracker(const StereoRigCalibration& rig, const TrackerConfig& config)
    : rig_(rig), config_(config), cam0_(rig.cam0), cam1_(rig.cam1), stereo_(rig) {
  warmUpImagePipeline(rig.cam0.width, rig.cam0.height, config_);
}

void StereoTracker::reset() {
  tracks_.clear();
  prev_left_pyr_.clear();
  velocity_C0_mps_.reset();
  cell_cooldown_.clear();
  has_prev_ = false;
}

void StereoTracker::bufferImu(const std::vector<ImuSample>& imu) {
  for (const ImuSample& s : imu) {
    if (imu_buffer_.empty() || s.t_ns > imu_buffer_.back().t_ns) imu_buffer_.push_back(s);
  }
}

Eigen::Matrix3d StereoTracker::gyroRotation(TimeNs t_prev, TimeNs t_cur) const {
  if (!config_.use_gyro_prediction || imu_buffer_.empty()) return Eigen::Matrix3d::Identity();
  return integrateGyro(imu_buffer_, t_prev, t_cur, gyro_bias_radps_);
}

Expected<FeatureMeasurements> StereoTracker::track(const StereoImages& images,
                                                   const std::vector<ImuSample>& imu) {
  DSVIO_RETURN_IF_ERROR(checkStereoImages(images, rig_));
  const TimeNs t_imu_ns = images.t_ns + rig_.timeshift_cam_imu_ns;
  if (has_prev_ && t_imu_ns <= prev_t_imu_ns_) {
    return makeError("frame " + std::to_string(images.t_ns),
                     "timestamp is not after the previous frame's");
  }
  bufferImu(imu);
  stats_ = FrameStats{};
  stats_.t_ns = t_imu_ns;
  stats_.previous = static_cast<int>(tracks_.size());
  stats_.right_image = right_check_.check(images.left, images.right);
  const bool right_usable = stats_.right_image == RightImageState::kUsable;

  auto clock = std::chrono::steady_clock::now();
  cv::Mat left, right;
  // A monocular frame preprocesses the left image alone (its result never depends on the right).
  preprocessStereo(asMat(images.left), asMat(right_usable ? images.right : images.left), config_,
                   left, right);
  stats_.preprocess_ms = lap(clock);
  const cv::Size size = left.size();
  Pyramid left_pyr = buildPyramid(left, config_, true);
  const Pyramid right_pyr = right_usable ? buildPyramid(right, config_, false) : Pyramid();
  stats_.pyramid_ms = lap(clock);

  std::vector<Track> kept;
  if (has_prev_ && !tracks_.empty()) {
    const Eigen::Matrix3d R_IcurToIprev = gyroRotation(prev_t_imu_ns_, t_imu_ns);
    const Eigen::Matrix3d R_C0 = cameraRotation(R_IcurToIprev, rig_.T_C0toI.linear());
    const double dt_s = nsToSec(t_imu_ns - prev_t_imu_ns_);
    std::optional<Eigen::Vector3d> p_C0;
    if (config_.use_velocity_prediction && velocity_C0_mps_) p_C0 = *velocity_C0_mps_ * dt_s;
    kept = trackTemporal(left_pyr, R_C0, p_C0, size);
    stats_.temporal_ms = lap(clock);
    stats_.temporal_tracked = static_cast<int>(kept.size());
    stats_.stereo_attempted = static_cast<int>(kept.size());
    std::vector<std::vector<StereoSeed>> seeds(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) {
      // The last stereo depth predicts the disparity well: few levels, the full pyramid if not.
      if (kept[i].depth_m > 0.0) {
        seeds[i] = {{kept[i].depth_m, config_.stereo_tracked_levels},
                    {kept[i].depth_m, config_.pyramid_levels}};
      } else {  // born in a monocular frame: no depth yet
        for (double d : config_.stereo_seed_depths_m)
          seeds[i].push_back({d, config_.pyramid_levels});
      }
    }
    if (right_usable) {
      kept = matchStereo(std::move(kept), seeds, left_pyr, right_pyr, size);
    } else {
      for (Track& t : kept) t.has_ray1 = false;
      stats_.stereo_attempted = 0;
    }
    stats_.stereo_lost = stats_.temporal_tracked - static_cast<int>(kept.size());
    stats_.stereo_matched = static_cast<int>(kept.size());
    stats_.stereo_ms = lap(clock);
    const size_t before = kept.size();
    Eigen::Matrix3d R_C0_measured = R_C0;
    if (right_usable) {
      R_C0_measured = measureRotation(kept, R_C0, R_IcurToIprev, dt_s);
    } else {
      velocity_C0_mps_.reset();  // no stereo depth this frame: no motion measured
    }
    const Eigen::Matrix3d R_C0toC1 = stereo_.R_C0toC1();
    kept = rejectOutliers(std::move(kept), R_C0_measured,
                          R_C0toC1 * R_C0_measured * R_C0toC1.transpose(), right_usable);
    stats_.ransac_rejected = static_cast<int>(before - kept.size());
    stats_.ransac_ms = lap(clock);
    const size_t before_prune = kept.size();
    kept = prune(std::move(kept), size);
    stats_.pruned = static_cast<int>(before_prune - kept.size());
    // Renewal (in id order, so the fresh ids follow it, oldest first) is capped per frame: tracks
    // born together (the first frame's, or all of them after a still spell) would otherwise all
    // change id on one frame, and a frame with no id in common with the previous one breaks what
    // relates consecutive frames (the motion initializer's relative poses at a still start). The
    // cap spreads renewals evenly over max_track_length frames; tracks over the limit wait.
    const int renew_cap = config_.max_track_length > 0
                              ? static_cast<int>((kept.size() + config_.max_track_length - 1) /
                                                 static_cast<size_t>(config_.max_track_length))
                              : 0;
    for (Track& t : kept) {
      if (config_.max_track_length > 0 && t.length > config_.max_track_length &&
          stats_.renewed < renew_cap) {
        t.id = next_id_++;
        t.length = 1;
        ++stats_.renewed;
      }
    }
  } else {
    velocity_C0_mps_.reset();  // no tracks, no motion measured: nothing to extrapolate
  }
  std::vector<Track> fresh = detectNew(left, kept);
  stats_.detected = static_cast<int>(fresh.size());
  stats_.detect_ms = lap(clock);
  if (right_usable) {
    stats_.stereo_attempted += static_cast<int>(fresh.size());
    std::vector<Track> matched =
        matchStereo(fresh, seedsForNew(fresh, kept, size), left_pyr, right_pyr, size);
    stats_.stereo_ms += lap(clock);
    stats_.stereo_matched += static_cast<int>(matched.size());
    updateCooldown(fresh, matched, size);
    fresh = std::move(matched);
  } else {
    for (Track& t : fresh) t.has_ray1 = false;  // left-only until the right camera is back
  }
  for (Track& t : fresh) t.id = next_id_++;  // after matching: ids of outputs only, no gaps wasted
  kept.insert(kept.end(), fresh.begin(), fresh.end());

  // Renewed and fresh tracks carry the largest ids: restore id order.
  std::sort(kept.begin(), kept.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
  tracks_ = std::move(kept);
  prev_left_pyr_ = std::move(left_pyr);
  prev_t_imu_ns_ = t_imu_ns;
  has_prev_ = true;
  ++frame_index_;
  // Samples before the frame are no longer needed, except the last one (to interpolate from).
  const auto first_after = std::find_if(imu_buffer_.begin(), imu_buffer_.end(),
                                        [&](const ImuSample& s) { return s.t_ns > t_imu_ns; });
  if (first_after - imu_buffer_.begin() > 1)
    imu_buffer_.erase(imu_buffer_.begin(), first_after - 1);

  FeatureMeasurements out;
  out.t_ns = t_imu_ns;
  out.features.reserve(tracks_.size());
  for (const Track& t : tracks_) out.features.push_back({t.id, t.ray0, t.ray1, t.has_ray1});
  stats_.output = static_cast<int>(out.features.size());
  return out;
}

Eigen::Matrix3d StereoTracker::measureRotation(const std::vector<Track>& tracks,
                                               const Eigen::Matrix3d& R_prior,
                                               const Eigen::Matrix3d& R_IcurToIprev_gyro,
                                               double dt_s) {
  if (!config_.refine_rotation) return R_prior;
  std::vector<StereoPointMatch> matches;
  matches.reserve(tracks.size());
  for (const Track& t : tracks) {
    // The refinement works on the normalized plane: rays off it do not take part.
    const auto xy0 = planeCoordinates(t.ray0), xy1 = planeCoordinates(t.ray1);
    if (t.prev_depth_m <= 0.0 || !xy0 || !xy1) continue;
    matches.push_back({t.prev_depth_m * t.prev_ray0, *xy0, *xy1});
  }
  MotionRefinementOptions options;
  options.cauchy_scale = 1.0 / (0.5 * (rig_.cam0.fx + rig_.cam0.fy));
  const auto motion =
      refineMotion(matches, stereo_.R_C0toC1(), stereo_.p_C0inC1(), R_prior, options);
  velocity_C0_mps_.reset();
  if (!motion) return R_prior;
  stats_.rotation_refined = true;
  if (dt_s > 0.0) velocity_C0_mps_ = motion->p_C0previnC0cur / dt_s;
  if (config_.use_gyro_prediction && config_.gyro_bias_gain > 0.0 && dt_s > 0.0) {
    // Body rotation implied by the measurement; its difference to the gyro's is the bias error
    // (R_true^T R_gyro(b̂) = Exp((b - b̂) dt) for a constant bias).
    const Eigen::Matrix3d R_C0toI = rig_.T_C0toI.linear();
    const Eigen::Matrix3d R_IcurToIprev_measured =
        (R_C0toI * motion->R_C0prevToC0cur * R_C0toI.transpose()).transpose();
    const Eigen::Vector3d bias_error =
        logSO3(R_IcurToIprev_measured.transpose() * R_IcurToIprev_gyro) / dt_s;
    gyro_bias_radps_ += config_.gyro_bias_gain * bias_error;
  }
  return motion->R_C0prevToC0cur;
}

void StereoTracker::updateCooldown(const std::vector<Track>& detected,
                                   const std::vector<Track>& matched, const cv::Size& size) {
  const FeatureGrid grid(size.width, size.height, config_.grid_rows, config_.grid_cols);
  cell_cooldown_.resize(static_cast<size_t>(grid.numCells()), 0);
  for (int& c : cell_cooldown_) c = std::max(0, c - 1);
  // A cell without any corner is cheap to search again (and must be, e.g. after a dark frame);
  // the stereo search of corners that keep failing is what costs.
  std::vector<int> tried(cell_cooldown_.size(), 0), gained(cell_cooldown_.size(), 0);
  for (const Track& t : detected) {
    const int c = grid.cellOf(t.uv0);
    if (c >= 0) ++tried[static_cast<size_t>(c)];
  }
  for (const Track& t : matched) {
    const int c = grid.cellOf(t.uv0);
    if (c >= 0) ++gained[static_cast<size_t>(c)];
  }
  for (size_t c = 0; c < cell_cooldown_.size(); ++c) {
    if (tried[c] > 0 && gained[c] == 0) cell_cooldown_[c] = config_.detection_cooldown_frames;
  }
}

std::vector<std::vector<StereoTracker::StereoSeed>> StereoTracker::seedsForNew(
    const std::vector<Track>& fresh, const std::vector<Track>& matched,
    const cv::Size& size) const {
  const FeatureGrid grid(size.width, size.height, config_.grid_rows, config_.grid_cols);
  std::vector<std::vector<double>> cell_depths(static_cast<size_t>(grid.numCells()));
  for (const Track& t : matched) {
    const int c = grid.cellOf(t.uv0);
    if (c >= 0 && t.depth_m > 0.0) cell_depths[static_cast<size_t>(c)].push_back(t.depth_m);
  }
  std::vector<double> cell_median(cell_depths.size(), 0.0);
  for (size_t c = 0; c < cell_depths.size(); ++c) {
    auto& d = cell_depths[c];
    if (d.empty()) continue;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    cell_median[c] = d[d.size() / 2];
  }
  std::vector<std::vector<StereoSeed>> seeds(fresh.size());
  for (size_t i = 0; i < fresh.size(); ++i) {
    const int c = grid.cellOf(fresh[i].uv0);
    if (c >= 0 && cell_median[static_cast<size_t>(c)] > 0.0) {
      // Neighbours' depth is the best prior; more guesses rarely help and cost a KLT call each.
      seeds[i].push_back({cell_median[static_cast<size_t>(c)], config_.pyramid_levels});
      continue;
    }
    for (double d : config_.stereo_seed_depths_m) seeds[i].push_back({d, config_.pyramid_levels});
  }
  return seeds;
}

std::vector<StereoTracker::Track> StereoTracker::prune(std::vector<Track> tracks,
                                                       const cv::Size& size) const {
  // Older tracks first (they carry more information for the estimator), then lower id.
  std::vector<size_t> order(tracks.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (tracks[a].length != tracks[b].length) return tracks[a].length > tracks[b].length;
    return tracks[a].id < tracks[b].id;
  });
  const FeatureGrid grid(size.width, size.height, config_.grid_rows, config_.grid_cols);
  std::vector<int> count(static_cast<size_t>(grid.numCells()), 0);
  // Two tracks closer than this have collapsed onto one corner: keep the older one.
  const float merge2 = static_cast<float>(0.25 * config_.min_distance_px * config_.min_distance_px);
  std::vector<std::uint8_t> keep(tracks.size(), 0);
  std::vector<size_t> accepted;
  for (size_t i : order) {
    const Track& t = tracks[i];
    const int cell = grid.cellOf(t.uv0);
    if (cell < 0 || count[static_cast<size_t>(cell)] >= config_.max_features_per_cell) continue;
    bool duplicate = false;
    for (size_t j : accepted) {
      const cv::Point2f d = tracks[j].uv0 - t.uv0;
      if (d.dot(d) < merge2) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) continue;
    ++count[static_cast<size_t>(cell)];
    keep[i] = 1;
    accepted.push_back(i);
  }
  std::vector<Track> out;  // back in id order
  out.reserve(accepted.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (keep[i]) out.push_back(tracks[i]);
  }
  return out;
}

}  // namespace dsvio::frontend
