#include "frontend/track_scoring.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>

#include "core/feature_ray.hpp"
#include "core/pose_interpolation.hpp"
#include "frontend/stereo_geometry.hpp"

namespace dsvio::frontend {

namespace {
// An observation for scoring: the geometry plus the camera to measure its error in pixels.
struct ScoredObservation {
  CameraObservation obs;
  const CameraModel* camera;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}
}  // namespace

std::optional<Eigen::Vector2d> observationResidual(const Eigen::Vector3d& p_FinG,
                                                   const CameraObservation& o,
                                                   Eigen::Matrix<double, 2, 3>* J) {
  const Eigen::Vector3d p = o.R_GtoC * (p_FinG - o.p_CinG);
  if (p.z() <= 1e-6) return std::nullopt;
  if (J) {
    Eigen::Matrix<double, 2, 3> J_p;
    J_p << 1.0 / p.z(), 0.0, -p.x() / (p.z() * p.z()), 0.0, 1.0 / p.z(), -p.y() / (p.z() * p.z());
    *J = J_p * o.R_GtoC;
  }
  return Eigen::Vector2d(p.hnormalized() - o.xy);
}

std::optional<Eigen::Vector3d> triangulate(const std::vector<CameraObservation>& obs) {
  // Linear: for p = R (X - c), p_x - x p_z = 0 and p_y - y p_z = 0.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& o : obs) {
    for (int r = 0; r < 2; ++r) {
      const Eigen::RowVector3d row = o.R_GtoC.row(r) - o.xy[r] * o.R_GtoC.row(2);
      A += row.transpose() * row;
      b += row.transpose() * row.dot(o.p_CinG);
    }
  }
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-14) return std::nullopt;
  Eigen::Vector3d X = ldlt.solve(b);
  if (!X.allFinite()) return std::nullopt;
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const auto& o : obs) {
      Eigen::Matrix<double, 2, 3> J;
      const auto r = observationResidual(X, o, &J);
      if (!r) return std::nullopt;
      H += J.transpose() * J;
      g += J.transpose() * *r;
    }
    const Eigen::Vector3d dx = H.ldlt().solve(-g);
    if (!dx.allFinite()) return std::nullopt;
    X += dx;
    if (dx.norm() < 1e-10 * (1.0 + X.norm())) break;
  }
  for (const auto& o : obs) {
    if (!observationResidual(X, o)) return std::nullopt;
  }
  return X;
}

void scoreEpipolar(const std::vector<FeatureMeasurements>& measurements,
                   const StereoRigCalibration& rig, TrackScore& score) {
  const StereoGeometry stereo(rig);
  score.epipolar_px.clear();
  std::vector<EpipolarSample> samples;
  for (const auto& m : measurements) {
    for (const auto& f : m.features) {
      const double e = stereo.signedEpipolarErrorPx(f.ray0, f.ray1);
      score.epipolar_px.push_back(std::abs(e));
      // The field is fitted over the normalized plane.
      const auto xy0 = planeCoordinates(f.ray0);
      if (std::isfinite(e) && xy0) samples.push_back({*xy0, e});
    }
  }
  score.epipolar_field = fitEpipolarField(samples);
  score.epipolar_median_px = quantile(score.epipolar_px, 0.5);
  const auto within = std::count_if(score.epipolar_px.begin(), score.epipolar_px.end(),
                                    [](double e) { return e <= 1.0; });
  score.epipolar_within_1px_pct =
      score.epipolar_px.empty()
          ? 0.0
          : 100.0 * static_cast<double>(within) / static_cast<double>(score.epipolar_px.size());
}

TrackScore scoreTracks(const std::vector<FeatureMeasurements>& measurements,
                       const std::vector<std::optional<Pose>>& body_poses,
                       const StereoRigCalibration& rig, const ScoringOptions& options) {
  TrackScore score;
  scoreEpipolar(measurements, rig, score);
  const CameraModel cam0(rig.cam0), cam1(rig.cam1);
  // Observations grouped by id (std::map: ordered, deterministic).
  std::map<std::uint64_t, std::vector<ScoredObservation>> tracks;
  std::map<std::uint64_t, int> frames_seen;
  for (size_t k = 0; k < measurements.size(); ++k) {
    const bool have_pose = k < body_poses.size() && body_poses[k].has_value();
    Eigen::Isometry3d T_ItoG = Eigen::Isometry3d::Identity();
    if (have_pose) {
      T_ItoG.linear() = body_poses[k]->q_ItoG.normalized().toRotationMatrix();
      T_ItoG.translation() = body_poses[k]->p_IinG;
    }
    const Eigen::Isometry3d T_C0toG = T_ItoG * rig.T_C0toI, T_C1toG = T_ItoG * rig.T_C1toI;
    for (const auto& f : measurements[k].features) {
      auto& obs = tracks[f.id];
      // Scored on the normalized plane: rays off it do not count.
      const auto xy0 = planeCoordinates(f.ray0), xy1 = planeCoordinates(f.ray1);
      if (!have_pose || !xy0 || !xy1) continue;
      ++frames_seen[f.id];
      obs.push_back(
          {{T_C0toG.linear().transpose(), T_C0toG.translation(), *xy0}, &cam0});
      obs.push_back(
          {{T_C1toG.linear().transpose(), T_C1toG.translation(), *xy1}, &cam1});
    }
  }
  score.tracks_total = tracks.size();
  const int bounds[][2] = {{2, 5}, {6, 10}, {11, 20}, {21, 40}, {41, 0}};
  std::vector<std::vector<double>> bucket_px(std::size(bounds));
  for (const auto& b : bounds) score.by_length.push_back({b[0], b[1], 0, 0.0});
  score.by_length.front().min_frames = std::min(options.min_frames, 2);  // 1 with min_frames 1
  for (const auto& [id, obs] : tracks) {
    const auto it = frames_seen.find(id);
    if (it == frames_seen.end() || it->second < options.min_frames) continue;
    std::vector<CameraObservation> geometry;
    geometry.reserve(obs.size());
    for (const auto& o : obs) geometry.push_back(o.obs);
    const auto X = triangulate(geometry);
    if (!X) {
      ++score.tracks_failed;
      continue;
    }
    ++score.tracks_scored;
    std::size_t bucket = 0;
    while (bucket + 1 < score.by_length.size() && it->second > score.by_length[bucket].max_frames) {
      ++bucket;
    }
    ++score.by_length[bucket].tracks;
    for (const auto& o : obs) {
      const Eigen::Vector3d p = o.obs.R_GtoC * (*X - o.obs.p_CinG);
      const Eigen::Vector2d uv = o.camera->normalizedToPixel(p.hnormalized());
      score.reprojection_px.push_back((uv - o.camera->normalizedToPixel(o.obs.xy)).norm());
      bucket_px[bucket].push_back(score.reprojection_px.back());
    }
  }
  for (std::size_t b = 0; b < bucket_px.size(); ++b) {
    score.by_length[b].reprojection_median_px = quantile(bucket_px[b], 0.5);
  }
  const auto& r = score.reprojection_px;
  score.reprojection_median_px = quantile(r, 0.5);
  score.reprojection_p90_px = quantile(r, 0.9);
  double sum = 0.0;
  for (double e : r) sum += e;
  score.reprojection_mean_px = r.empty() ? 0.0 : sum / static_cast<double>(r.size());
  return score;
}

std::optional<Pose> interpolateGroundTruth(const std::vector<GroundTruthState>& gt, TimeNs t_ns,
                                           TimeNs max_gap_ns) {
  if (gt.empty() || t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) return std::nullopt;
  const auto it = std::lower_bound(gt.begin(), gt.end(), t_ns,
                                   [](const GroundTruthState& s, TimeNs t) { return s.t_ns < t; });
  if (it->t_ns == t_ns) return it->pose;
  const GroundTruthState& b = *it;
  const GroundTruthState& a = *(it - 1);
  if (b.t_ns - a.t_ns > max_gap_ns) return std::nullopt;
  return interpolatePose(a.pose, b.pose, interpolationFraction(a.t_ns, b.t_ns, t_ns));
}

}  // namespace dsvio::frontend
