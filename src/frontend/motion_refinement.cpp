#include "frontend/motion_refinement.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::frontend {

namespace {
// Normalized projection of p and its Jacobian wrt p.
bool projectNormalized(const Eigen::Vector3d& p, Eigen::Vector2d& xy,
                       Eigen::Matrix<double, 2, 3>* J) {
  if (p.z() <= 1e-3) return false;
  const double iz = 1.0 / p.z();
  xy = p.head<2>() * iz;
  if (J) *J << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  return true;
}
}  // namespace

std::optional<Eigen::Vector4d> stereoMotionResidual(const StereoPointMatch& m,
                                                    const Eigen::Matrix3d& R,
                                                    const Eigen::Vector3d& t,
                                                    const Eigen::Matrix3d& R_C0toC1,
                                                    const Eigen::Vector3d& p_C0inC1,
                                                    Eigen::Matrix<double, 4, 6>* J) {
  const Eigen::Vector3d Rp = R * m.p_inC0prev;
  const Eigen::Vector3d p0 = Rp + t;
  const Eigen::Vector3d p1 = R_C0toC1 * p0 + p_C0inC1;
  Eigen::Vector2d xy0, xy1;
  Eigen::Matrix<double, 2, 3> J0, J1;
  if (!projectNormalized(p0, xy0, J ? &J0 : nullptr) ||
      !projectNormalized(p1, xy1, J ? &J1 : nullptr)) {
    return std::nullopt;
  }
  if (J) {
    // d p0 / d[dθ, dt] = [-[R p]x, I]; p1 = R_C0toC1 p0 + p.
    Eigen::Matrix<double, 3, 6> J_p0;
    J_p0.leftCols<3>() = -skew(Rp);
    J_p0.rightCols<3>().setIdentity();
    J->topRows<2>() = J0 * J_p0;
    J->bottomRows<2>() = J1 * R_C0toC1 * J_p0;
  }
  Eigen::Vector4d r;
  r << xy0 - m.xy0_cur, xy1 - m.xy1_cur;
  return r;
}

std::optional<RelativeMotion> refineMotion(const std::vector<StereoPointMatch>& matches,
                                           const Eigen::Matrix3d& R_C0toC1,
                                           const Eigen::Vector3d& p_C0inC1,
                                           const Eigen::Matrix3d& R_prior,
                                           const MotionRefinementOptions& options) {
  if (static_cast<int>(matches.size()) < options.min_points) return std::nullopt;
  Eigen::Matrix3d R = R_prior;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  const double c2 = options.cauchy_scale * options.cauchy_scale;
  for (int it = 0; it < options.iterations; ++it) {
    // Parameters: R <- Exp(dθ) R, t <- t + dt; p_cur = R p_prev + t.
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& m : matches) {
      Eigen::Matrix<double, 4, 6> J;
      const auto r = stereoMotionResidual(m, R, t, R_C0toC1, p_C0inC1, &J);
      if (!r) continue;
      for (int cam = 0; cam < 2; ++cam) {
        const Eigen::Vector2d rc = r->segment<2>(2 * cam);
        const Eigen::Matrix<double, 2, 6> Jc = J.middleRows<2>(2 * cam);
        const double w = 1.0 / (1.0 + rc.squaredNorm() / c2);  // Cauchy IRLS weight, per camera
        H += w * Jc.transpose() * Jc;
        g += w * Jc.transpose() * rc;
      }
    }
    Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
    if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) return std::nullopt;
    const Eigen::Matrix<double, 6, 1> dx = ldlt.solve(-g);
    if (!dx.allFinite()) return std::nullopt;
    R = expSO3(dx.head<3>()) * R;
    t += dx.tail<3>();
    if (dx.norm() < 1e-9) break;
  }
  if (logSO3(R * R_prior.transpose()).norm() > options.max_rotation_change_rad) return std::nullopt;
  RelativeMotion motion;
  motion.R_C0prevToC0cur = orthonormalize(R);
  motion.p_C0previnC0cur = t;
  motion.num_points = static_cast<int>(matches.size());
  return motion;
}

}  // namespace dsvio::frontend
