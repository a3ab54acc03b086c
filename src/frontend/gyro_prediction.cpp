#include "frontend/gyro_prediction.hpp"

#include <algorithm>

#include "core/feature_ray.hpp"
#include "core/rotation.hpp"

namespace dsvio::frontend {

namespace {
// Gyro rate at time t: linear interpolation, constant extrapolation.
Eigen::Vector3d rateAt(const std::vector<ImuSample>& s, TimeNs t) {
  if (t <= s.front().t_ns) return s.front().w_radps;
  if (t >= s.back().t_ns) return s.back().w_radps;
  const auto it = std::lower_bound(s.begin(), s.end(), t,
                                   [](const ImuSample& a, TimeNs tt) { return a.t_ns < tt; });
  const ImuSample& b = *it;
  const ImuSample& a = *(it - 1);
  if (b.t_ns == a.t_ns) return b.w_radps;
  const double alpha = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return (1.0 - alpha) * a.w_radps + alpha * b.w_radps;
}
}  // namespace

Eigen::Matrix3d integrateGyro(const std::vector<ImuSample>& samples, TimeNs t_prev_ns,
                              TimeNs t_cur_ns, const Eigen::Vector3d& bias_radps) {
  Eigen::Matrix3d R_IcurToIprev = Eigen::Matrix3d::Identity();
  if (samples.empty() || t_cur_ns <= t_prev_ns) return R_IcurToIprev;
  // Breakpoints: the interval ends and every sample strictly inside; midpoint rule per piece
  // (exact for the piecewise-linear rate up to the non-commutativity of rotations).
  std::vector<TimeNs> knots{t_prev_ns};
  for (const ImuSample& s : samples) {
    if (s.t_ns > t_prev_ns && s.t_ns < t_cur_ns) knots.push_back(s.t_ns);
  }
  knots.push_back(t_cur_ns);
  for (size_t k = 0; k + 1 < knots.size(); ++k) {
    const double dt_s = nsToSec(knots[k + 1] - knots[k]);
    const Eigen::Vector3d w =
        0.5 * (rateAt(samples, knots[k]) + rateAt(samples, knots[k + 1])) - bias_radps;
    // R_ItoG(t+dt) = R_ItoG(t) Exp(w dt): right-multiplying accumulates I_cur -> I_prev.
    R_IcurToIprev = R_IcurToIprev * expSO3(w * dt_s);
  }
  return R_IcurToIprev;
}

Eigen::Matrix3d cameraRotation(const Eigen::Matrix3d& R_IcurToIprev,
                               const Eigen::Matrix3d& R_CtoI) {
  // p_Ccur = R_ItoC * R_IprevToIcur * R_CtoI * p_Cprev
  return R_CtoI.transpose() * R_IcurToIprev.transpose() * R_CtoI;
}

namespace {
// A ray on the plane keeps to the plane's seeds (none beyond ~84° off the axis); one off it is
// projected wherever the lens sees it.
std::optional<Eigen::Vector2d> seedPixel(const CameraModel& camera, const Eigen::Vector3d& ray_prev,
                                         const Eigen::Vector3d& p_inCcur) {
  if (!isPlaneRay(ray_prev)) {
    if (!camera.inFieldOfView(p_inCcur)) return std::nullopt;
    return camera.project(p_inCcur);
  }
  if (p_inCcur.z() < 0.1 * p_inCcur.norm() || p_inCcur.z() < 1e-3) return std::nullopt;
  return camera.normalizedToPixel(p_inCcur.hnormalized());
}
}  // namespace

std::optional<Eigen::Vector2d> predictPixel(const CameraModel& camera,
                                            const Eigen::Matrix3d& R_CprevToCcur,
                                            const Eigen::Vector3d& ray_prev) {
  return seedPixel(camera, ray_prev, R_CprevToCcur * ray_prev);
}

std::optional<Eigen::Vector2d> predictPixel(const CameraModel& camera,
                                            const Eigen::Matrix3d& R_CprevToCcur,
                                            const Eigen::Vector3d& p_CprevinCcur,
                                            const Eigen::Vector3d& ray_prev, double depth_m) {
  return seedPixel(camera, ray_prev, R_CprevToCcur * (depth_m * ray_prev) + p_CprevinCcur);
}

}  // namespace dsvio::frontend
