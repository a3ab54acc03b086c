#include "eval/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::eval {
namespace {

// Angle of R_a^T R_b in degrees, from the quaternion (accurate near 0, unlike acos of the trace).
double rotationAngleDeg(const Eigen::Quaterniond& q_a, const Eigen::Quaterniond& q_b) {
  const Eigen::Quaterniond d = q_a.normalized().conjugate() * q_b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w())) * kRadToDeg;
}

double rms(const std::vector<double>& v) {
  double sum_sq = 0.0;
  for (double x : v) sum_sq += x * x;
  return v.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(v.size()));
}

}  // namespace

ErrorStats computeStats(std::vector<double> errors) {
  ErrorStats st;
  st.count = errors.size();
  if (errors.empty()) return st;
  double sum = 0.0;
  for (double e : errors) {
    sum += e;
    st.max = std::max(st.max, e);
  }
  st.mean = sum / static_cast<double>(errors.size());
  st.rmse = rms(errors);
  std::sort(errors.begin(), errors.end());
  const size_t mid = errors.size() / 2;
  st.median = errors.size() % 2 == 1 ? errors[mid] : 0.5 * (errors[mid - 1] + errors[mid]);
  return st;
}

AteResult computeAte(const std::vector<PosePair>& aligned_pairs) {
  AteResult r;
  r.position_errors_m.reserve(aligned_pairs.size());
  r.rotation_errors_deg.reserve(aligned_pairs.size());
  for (const PosePair& p : aligned_pairs) {
    r.position_errors_m.push_back((p.groundtruth.p_IinG - p.estimate.p_IinG).norm());
    r.rotation_errors_deg.push_back(rotationAngleDeg(p.groundtruth.q_ItoG, p.estimate.q_ItoG));
  }
  r.position_m = computeStats(r.position_errors_m);
  r.rot_rmse_deg = rms(r.rotation_errors_deg);
  return r;
}

double tiltRmseDeg(const std::vector<PosePair>& pairs) {
  std::vector<double> errors;
  errors.reserve(pairs.size());
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (const PosePair& p : pairs) {
    const Eigen::Vector3d a = p.groundtruth.q_ItoG.normalized().conjugate() * up;
    const Eigen::Vector3d b = p.estimate.q_ItoG.normalized().conjugate() * up;
    errors.push_back(std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg);
  }
  return rms(errors);
}

double groundTruthPathLength(const std::vector<PosePair>& pairs) {
  double length = 0.0;
  for (size_t k = 1; k < pairs.size(); ++k) {
    length += (pairs[k].groundtruth.p_IinG - pairs[k - 1].groundtruth.p_IinG).norm();
  }
  return length;
}

std::vector<double> defaultRpeSegments(double path_length_m) {
  std::vector<double> segments;
  if (!(path_length_m > 0.0)) return segments;
  for (double d : {1.0, 2.0, 5.0, 10.0}) {
    if (d <= path_length_m) segments.push_back(d);
  }
  if (segments.empty()) {
    for (double f : {0.1, 0.2, 0.3, 0.4}) segments.push_back(f * path_length_m);
  }
  return segments;
}

std::vector<RpeSegment> computeRpe(const std::vector<PosePair>& aligned_pairs,
                                   const std::vector<double>& segments_m) {
  const size_t n = aligned_pairs.size();
  // Cumulative ground-truth path length at each pair.
  std::vector<double> dist(n, 0.0);
  for (size_t k = 1; k < n; ++k) {
    dist[k] =
        dist[k - 1] +
        (aligned_pairs[k].groundtruth.p_IinG - aligned_pairs[k - 1].groundtruth.p_IinG).norm();
  }
  std::vector<RpeSegment> out;
  for (double d : segments_m) {
    RpeSegment seg;
    seg.segment_m = d;
    std::vector<double> trans_err, rot_err;
    size_t j = 0;
    for (size_t i = 0; i < n && d > 0.0; ++i) {
      // dist is non-decreasing, so the first j for start i+1 is never before the one for i.
      j = std::max(j, i + 1);
      while (j < n && dist[j] - dist[i] < d) ++j;
      if (j >= n) break;
      const Pose& gi = aligned_pairs[i].groundtruth;
      const Pose& gj = aligned_pairs[j].groundtruth;
      const Pose& ei = aligned_pairs[i].estimate;
      const Pose& ej = aligned_pairs[j].estimate;
      // Relative motions expressed in the start frame i of each trajectory.
      const Eigen::Quaterniond q_gi = gi.q_ItoG.normalized(), q_ei = ei.q_ItoG.normalized();
      const Eigen::Vector3d t_Q = q_gi.conjugate() * (gj.p_IinG - gi.p_IinG);
      const Eigen::Vector3d t_P = q_ei.conjugate() * (ej.p_IinG - ei.p_IinG);
      const Eigen::Quaterniond q_Q = q_gi.conjugate() * gj.q_ItoG.normalized();
      const Eigen::Quaterniond q_P = q_ei.conjugate() * ej.q_ItoG.normalized();
      trans_err.push_back((t_P - t_Q).norm());
      rot_err.push_back(rotationAngleDeg(q_Q, q_P));
    }
    const ErrorStats st = computeStats(trans_err);
    seg.count = st.count;
    seg.trans_rmse_m = st.rmse;
    seg.trans_mean_m = st.mean;
    seg.trans_median_m = st.median;
    seg.trans_pct = st.count > 0 ? st.mean / d * 100.0 : 0.0;
    seg.rot_rmse_deg = rms(rot_err);
    out.push_back(seg);
  }
  return out;
}

}  // namespace dsvio::eval
