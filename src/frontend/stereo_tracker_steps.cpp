// The per-frame steps of StereoTracker (temporal KLT, stereo matching, RANSAC, detection); the
// frame loop and track bookkeeping are in stereo_tracker.cpp.
#include <algorithm>
#include <cmath>

#include "frontend/grid_detector.hpp"
#include "frontend/gyro_prediction.hpp"
#include "frontend/stereo_tracker.hpp"
#include "frontend/two_point_ransac.hpp"

namespace dsvio::frontend {

namespace {
cv::Point2f toCv(const Eigen::Vector2d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y())};
}
Eigen::Vector2d toEigen(const cv::Point2f& p) { return {p.x, p.y}; }
}  // namespace

std::vector<StereoTracker::Track> StereoTracker::trackTemporal(
    const Pyramid& left_pyr, const Eigen::Matrix3d& R_C0,
    const std::optional<Eigen::Vector3d>& p_C0, const cv::Size& size) {
  const size_t n = tracks_.size();
  std::vector<cv::Point2f> from(n), guess(n), fallback(n);
  for (size_t i = 0; i < n; ++i) {
    const Track& t = tracks_[i];
    from[i] = t.uv0;
    const auto rotated =
        config_.use_gyro_prediction ? predictPixel(cam0_, R_C0, t.ray0) : std::nullopt;
    fallback[i] = rotated ? toCv(*rotated) : t.uv0;
    const auto moved = p_C0 && t.depth_m > 0.0 ? predictPixel(cam0_, R_C0, *p_C0, t.ray0, t.depth_m)
                                               : std::nullopt;
    guess[i] = moved ? toCv(*moved) : fallback[i];
  }
  // Predicted points first with few levels (cheap); the ones that fail get the full pyramid.
  std::vector<cv::Point2f> to = guess;
  std::vector<std::uint8_t> ok;
  trackKlt(prev_left_pyr_, left_pyr, from, to, ok, config_, size, config_.predicted_levels);
  if (config_.predicted_levels < config_.pyramid_levels) {
    std::vector<cv::Point2f> retry_from, retry_to;
    std::vector<size_t> idx;
    for (size_t i = 0; i < n; ++i) {
      if (ok[i]) continue;
      retry_from.push_back(from[i]);
      retry_to.push_back(fallback[i]);  // a wrong depth or velocity must not doom the track
      idx.push_back(i);
    }
    std::vector<std::uint8_t> retry_ok;
    trackKlt(prev_left_pyr_, left_pyr, retry_from, retry_to, retry_ok, config_, size,
             config_.pyramid_levels);
    for (size_t k = 0; k < idx.size(); ++k) {
      ok[idx[k]] = retry_ok[k];
      to[idx[k]] = retry_to[k];
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (ok[i]) continue;
    ++stats_.klt_lost;
    const float b = static_cast<float>(config_.border_px);
    const cv::Point2f& p = to[i];
    if (!(p.x >= b && p.y >= b && p.x <= static_cast<float>(size.width - 1) - b &&
          p.y <= static_cast<float>(size.height - 1) - b)) {
      ++stats_.outside_lost;
    }
  }
  if (config_.forward_backward_check) {
    // Track the results back, from where they started: a consistent track returns within a
    // fraction of a pixel at full resolution; one that slid along an edge or jumped does not.
    std::vector<cv::Point2f> fwd, back;
    std::vector<size_t> idx;
    for (size_t i = 0; i < n; ++i) {
      if (!ok[i]) continue;
      fwd.push_back(to[i]);
      back.push_back(from[i]);
      idx.push_back(i);
    }
    std::vector<std::uint8_t> ok_back;
    trackKlt(left_pyr, prev_left_pyr_, fwd, back, ok_back, config_, size, 0);
    const double thr2 =
        config_.forward_backward_threshold_px * config_.forward_backward_threshold_px;
    for (size_t k = 0; k < idx.size(); ++k) {
      const cv::Point2f d = back[k] - from[idx[k]];
      if (!ok_back[k] || d.dot(d) > thr2) {
        ok[idx[k]] = 0;
        ++stats_.fb_rejected;
      }
    }
  }
  std::vector<Track> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (!ok[i]) continue;
    const auto ray0 = cam0_.pixelToRay(toEigen(to[i]));
    if (!ray0) continue;
    Track t = tracks_[i];
    t.prev_ray0 = t.ray0;
    t.prev_ray1 = t.ray1;
    t.prev_depth_m = t.depth_m;
    t.prev_has_ray1 = t.has_ray1;
    t.uv0 = to[i];
    t.ray0 = *ray0;
    ++t.length;
    out.push_back(t);
  }
  return out;
}

std::vector<StereoTracker::Track> StereoTracker::matchStereo(
    std::vector<Track> tracks, const std::vector<std::vector<StereoSeed>>& seeds,
    const Pyramid& left_pyr, const Pyramid& right_pyr, const cv::Size& size) const {
  std::vector<std::uint8_t> matched(tracks.size(), 0);
  size_t passes = 0;
  for (const auto& s : seeds) passes = std::max(passes, s.size());
  // Pass p tries the p-th seed of every still unmatched track, one KLT call per level count.
  for (size_t p = 0; p < passes; ++p) {
    for (const int levels : {config_.stereo_tracked_levels, config_.pyramid_levels}) {
      std::vector<cv::Point2f> from, to;
      std::vector<size_t> idx;
      for (size_t i = 0; i < tracks.size(); ++i) {
        if (matched[i] || seeds[i].size() <= p || seeds[i][p].levels != levels) continue;
        const auto uv1 = cam1_.project(stereo_.rightPoint(tracks[i].ray0, seeds[i][p].depth_m));
        if (!uv1) continue;
        from.push_back(tracks[i].uv0);
        to.push_back(toCv(*uv1));
        idx.push_back(i);
      }
      if (idx.empty()) continue;
      std::vector<std::uint8_t> ok;
      trackKlt(left_pyr, right_pyr, from, to, ok, config_, size, levels);
      for (size_t k = 0; k < idx.size(); ++k) {
        if (!ok[k]) continue;
        const auto ray1 = cam1_.pixelToRay(toEigen(to[k]));
        if (!ray1) continue;
        Track& t = tracks[idx[k]];
        if (stereo_.epipolarErrorPx(t.ray0, *ray1) > config_.stereo_epipolar_threshold_px) continue;
        const auto depth = stereo_.depthInC0(t.ray0, *ray1);
        if (!depth) continue;  // in front of the left camera only: wrong by construction
        t.uv1 = to[k];
        t.ray1 = *ray1;
        t.depth_m = *depth;
        t.has_ray1 = true;
        matched[idx[k]] = 1;
      }
    }
  }
  std::vector<Track> out;
  out.reserve(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (matched[i]) out.push_back(tracks[i]);
  }
  return out;
}

std::vector<StereoTracker::Track> StereoTracker::rejectOutliers(std::vector<Track> tracks,
                                                                const Eigen::Matrix3d& R_C0,
                                                                const Eigen::Matrix3d& R_C1,
                                                                bool right_usable) const {
  if (!config_.use_ransac) return tracks;
  std::vector<Eigen::Vector3d> p0, c0, p1, c1;
  std::vector<int> right_index(tracks.size(), -1);  // into p1, c1
  for (size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    p0.push_back(t.prev_ray0);
    c0.push_back(t.ray0);
    if (!right_usable || !t.prev_has_ray1) continue;
    right_index[i] = static_cast<int>(p1.size());
    p1.push_back(t.prev_ray1);
    c1.push_back(t.ray1);
  }
  RansacOptions opt;
  opt.max_iterations = config_.ransac_max_iterations;
  opt.confidence = config_.ransac_confidence;
  // A fresh but reproducible stream per frame.
  opt.seed = config_.ransac_seed ^ (frame_index_ * 0x9E3779B97F4A7C15ull);
  opt.threshold = config_.ransac_threshold_px / (0.5 * (rig_.cam0.fx + rig_.cam0.fy));
  const RansacResult left = twoPointRansac(p0, c0, R_C0, opt);
  opt.threshold = config_.ransac_threshold_px / (0.5 * (rig_.cam1.fx + rig_.cam1.fy));
  const RansacResult right = twoPointRansac(p1, c1, R_C1, opt);
  std::vector<Track> out;
  out.reserve(tracks.size());
  for (size_t i = 0; i < tracks.size(); ++i) {
    const bool right_inlier =
        right_index[i] < 0 || right.inlier[static_cast<size_t>(right_index[i])];
    if (left.inlier[i] && right_inlier) out.push_back(tracks[i]);
  }
  return out;
}

std::vector<StereoTracker::Track> StereoTracker::detectNew(const cv::Mat& left,
                                                           const std::vector<Track>& existing) {
  std::vector<cv::Point2f> pts;
  pts.reserve(existing.size());
  for (const Track& t : existing) pts.push_back(t.uv0);
  std::vector<std::uint8_t> skip(cell_cooldown_.size(), 0);
  for (size_t c = 0; c < skip.size(); ++c) skip[c] = cell_cooldown_[c] > 0;
  const std::vector<DetectedCorner> corners = detectOnGrid(left, pts, config_, skip);
  std::vector<Track> fresh;
  fresh.reserve(corners.size());
  for (const DetectedCorner& c : corners) {
    const auto ray0 = cam0_.pixelToRay(toEigen(c.pt));
    if (!ray0) continue;
    Track t;
    t.uv0 = c.pt;
    t.ray0 = *ray0;
    t.length = 1;
    fresh.push_back(t);
  }
  return fresh;
}

}  // namespace dsvio::frontend
