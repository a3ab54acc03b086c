#include "eval/align.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

namespace dsvio::eval {
namespace {

Eigen::Vector3d mean(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& p : pts) m += p;
  return pts.empty() ? m : Eigen::Vector3d(m / static_cast<double>(pts.size()));
}

}  // namespace

std::string alignModeName(AlignMode mode) {
  switch (mode) {
    case AlignMode::kNone:
      return "none";
    case AlignMode::kSe3:
      return "se3";
    case AlignMode::kPosYaw:
      return "posyaw";
    case AlignMode::kSim3:
      return "sim3";
  }
  return "unknown";
}

std::optional<AlignMode> parseAlignMode(std::string_view name) {
  for (AlignMode m : {AlignMode::kNone, AlignMode::kSe3, AlignMode::kPosYaw, AlignMode::kSim3}) {
    if (name == alignModeName(m)) return m;
  }
  return std::nullopt;
}

Pose Similarity::apply(const Pose& pose) const {
  Pose out;
  out.p_IinG = apply(pose.p_IinG);
  out.q_ItoG = Eigen::Quaterniond(R * pose.q_ItoG.normalized().toRotationMatrix()).normalized();
  return out;
}

Similarity umeyama(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst,
                   bool with_scale) {
  const double n = static_cast<double>(src.size());
  const Eigen::Vector3d mu_src = mean(src), mu_dst = mean(dst);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // Σ_dst,src of Umeyama's paper
  double var_src = 0.0;
  for (size_t k = 0; k < src.size(); ++k) {
    const Eigen::Vector3d a = src[k] - mu_src, b = dst[k] - mu_dst;
    cov += b * a.transpose();
    var_src += a.squaredNorm();
  }
  cov /= n;
  var_src /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d d = Eigen::Vector3d::Ones();
  // Reflection guard: a proper rotation even when the best orthogonal fit is a reflection.
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) d(2) = -1.0;
  Similarity S;
  S.R = svd.matrixU() * d.asDiagonal() * svd.matrixV().transpose();
  S.s = (with_scale && var_src > 0.0) ? svd.singularValues().dot(d) / var_src : 1.0;
  S.t = mu_dst - S.s * S.R * mu_src;
  return S;
}

Similarity posYaw(const std::vector<Eigen::Vector3d>& src,
                  const std::vector<Eigen::Vector3d>& dst) {
  const Eigen::Vector3d mu_src = mean(src), mu_dst = mean(dst);
  // Maximize Σ b·Rz(ψ)a = cosψ·Σ(bx ax + by ay) + sinψ·Σ(by ax − bx ay) + const.
  double c = 0.0, s = 0.0;
  for (size_t k = 0; k < src.size(); ++k) {
    const Eigen::Vector3d a = src[k] - mu_src, b = dst[k] - mu_dst;
    c += b.x() * a.x() + b.y() * a.y();
    s += b.y() * a.x() - b.x() * a.y();
  }
  const double yaw = (c == 0.0 && s == 0.0) ? 0.0 : std::atan2(s, c);
  Similarity S;
  S.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  S.t = mu_dst - S.R * mu_src;
  return S;
}

Expected<Similarity> computeAlignment(const std::vector<PosePair>& pairs,
                                      const AlignOptions& options) {
  if (pairs.empty()) return Error{"no matched poses to align"};
  if (options.mode == AlignMode::kNone) return Similarity{};
  size_t n = pairs.size();
  if (options.n_to_align > 0) n = std::min(n, static_cast<size_t>(options.n_to_align));
  if (n < kMinPosesForAlignment) {
    return Error{alignModeName(options.mode) + " alignment needs at least " +
                 std::to_string(kMinPosesForAlignment) + " matched poses, got " +
                 std::to_string(n)};
  }
  std::vector<Eigen::Vector3d> src(n), dst(n);
  for (size_t k = 0; k < n; ++k) {
    src[k] = pairs[k].estimate.p_IinG;
    dst[k] = pairs[k].groundtruth.p_IinG;
  }
  if (options.mode == AlignMode::kPosYaw) return posYaw(src, dst);
  if (options.mode == AlignMode::kSim3) {
    const Eigen::Vector3d mu = mean(src);
    double spread = 0.0;
    for (const auto& p : src) spread = std::max(spread, (p - mu).norm());
    if (!(spread > 1e-9 * std::max(1.0, mu.norm()))) {
      return Error{"sim3 alignment is undefined: the estimate positions do not move"};
    }
  }
  return umeyama(src, dst, options.mode == AlignMode::kSim3);
}

std::vector<PosePair> applyAlignment(const std::vector<PosePair>& pairs, const Similarity& S) {
  std::vector<PosePair> out = pairs;
  for (PosePair& p : out) p.estimate = S.apply(p.estimate);
  return out;
}

}  // namespace dsvio::eval
