#include "sim/trajectory_fit.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/rotation.hpp"

namespace dsvio::sim::detail {
namespace {

// Symmetric positive definite system with a band of half-width bw (normal equations of a
// B-spline fit), solved by banded Cholesky: O(n·bw²) where a dense solve would be O(n³).
class BandedSpdSystem {
 public:
  BandedSpdSystem(int n, int bw, int rhs_cols)
      : n_(n),
        bw_(bw),
        band_(Eigen::MatrixXd::Zero(n, bw + 1)),
        rhs_(Eigen::MatrixXd::Zero(n, rhs_cols)) {}

  // H(i, j) += v for i, j within the band (call once per unordered pair; mirrored implicitly).
  void addSym(int i, int j, double v) {
    if (i > j) std::swap(i, j);
    band_(i, j - i) += v;
  }
  double h(int i, int j) const { return i <= j ? band_(i, j - i) : band_(j, i - j); }
  Eigen::MatrixXd& rhs() { return rhs_; }

  // Pins unknown i to value: eliminated from the other equations, identity row of its own.
  void pin(int i, const Eigen::RowVectorXd& value) {
    for (int r = std::max(0, i - bw_); r <= std::min(n_ - 1, i + bw_); ++r) {
      if (r != i) rhs_.row(r) -= h(r, i) * value;
    }
    for (int r = std::max(0, i - bw_); r <= i; ++r) band_(r, i - r) = 0.0;
    for (int c = i; c <= std::min(n_ - 1, i + bw_); ++c) band_(i, c - i) = 0.0;
    band_(i, 0) = 1.0;
    rhs_.row(i) = value;
  }

  // Solves H X = rhs; false when H is not numerically positive definite.
  bool solve(Eigen::MatrixXd* X) const {
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n_, bw_ + 1);  // L(i, i-k) stored at (i, k)
    auto l = [&](int i, int j) -> double& { return L(i, i - j); };
    for (int i = 0; i < n_; ++i) {
      const int j0 = std::max(0, i - bw_);
      for (int j = j0; j <= i; ++j) {
        double s = h(i, j);
        for (int k = j0; k < j; ++k) s -= l(i, k) * l(j, k);
        if (i == j) {
          if (!(s > 0.0)) return false;
          l(i, i) = std::sqrt(s);
        } else {
          l(i, j) = s / l(j, j);
        }
      }
    }
    *X = rhs_;
    for (int i = 0; i < n_; ++i) {  // forward: L y = b
      for (int k = std::max(0, i - bw_); k < i; ++k) X->row(i) -= l(i, k) * X->row(k);
      X->row(i) /= l(i, i);
    }
    for (int i = n_ - 1; i >= 0; --i) {  // backward: L^T x = y
      for (int k = i + 1; k <= std::min(n_ - 1, i + bw_); ++k) X->row(i) -= l(k, i) * X->row(k);
      X->row(i) /= l(i, i);
    }
    return true;
  }

 private:
  int n_, bw_;
  Eigen::MatrixXd band_;  // H(i, i+k) at (i, k)
  Eigen::MatrixXd rhs_;
};

// Weight of the prior relative to the data: vanishing for well-sampled input, enough to make
// controls without data (gaps) follow their neighbours instead of being undetermined.
constexpr double kPriorWeightPerSample = 1e-6;
// Huber threshold of the rotation fit [rad]: mocap noise stays quadratic, outliers get linear.
constexpr double kHuberRad = 0.02;
constexpr int kMaxGaussNewtonIterations = 8;

Eigen::Matrix3d toRot(const Eigen::Quaterniond& q) { return q.normalized().toRotationMatrix(); }

bool samePose(const Pose& a, const Pose& b) {
  return a.p_IinG == b.p_IinG && a.q_ItoG.coeffs() == b.q_ItoG.coeffs();
}

double priorWeight(const SplineLayout& layout, size_t num_samples) {
  return kPriorWeightPerSample *
         std::max(1.0, static_cast<double>(num_samples) / layout.numControls());
}

}  // namespace

void SplineLayout::locate(TimeNs t_ns, int* segment, double* u) const {
  const TimeNs span = static_cast<TimeNs>(num_segments) * dt_ns;
  const TimeNs off = std::clamp<TimeNs>(t_ns - t0_ns, 0, span);
  const int seg = std::min(static_cast<int>(off / dt_ns), num_segments - 1);
  *segment = seg;
  *u = static_cast<double>(off - static_cast<TimeNs>(seg) * dt_ns) / static_cast<double>(dt_ns);
}

CubicBasis cubicBasis(double u) {
  const double u2 = u * u, u3 = u2 * u, v = 1.0 - u;
  CubicBasis B;
  B.b = {v * v * v / 6.0, (3 * u3 - 6 * u2 + 4) / 6.0, (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0,
         u3 / 6.0};
  B.db = {-v * v / 2.0, (3 * u2 - 4 * u) / 2.0, (-3 * u2 + 2 * u + 1) / 2.0, u2 / 2.0};
  B.ddb = {v, 3 * u - 2, -3 * u + 1, u};
  // Cumulative: cb_j = sum_{k>=j} b_k.
  B.cb = {1.0, B.b[1] + B.b[2] + B.b[3], B.b[2] + B.b[3], B.b[3]};
  B.dcb = {0.0, B.db[1] + B.db[2] + B.db[3], B.db[2] + B.db[3], B.db[3]};
  B.ddcb = {0.0, B.ddb[1] + B.ddb[2] + B.ddb[3], B.ddb[2] + B.ddb[3], B.ddb[3]};
  return B;
}

Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d K = skew(phi);
  if (th < 1e-5) return Eigen::Matrix3d::Identity() - 0.5 * K + K * K / 6.0;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(th)) / (th * th) * K +
         (th - std::sin(th)) / (th * th * th) * K * K;
}

Eigen::Matrix3d rightJacobianInvSO3(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d K = skew(phi);
  if (th < 1e-5) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 12.0;
  const double c = 1.0 / (th * th) - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th));
  return Eigen::Matrix3d::Identity() + 0.5 * K + c * K * K;
}

Eigen::Matrix3d segmentRotation(const std::array<Eigen::Matrix3d, 4>& R_ctrl, double u) {
  const CubicBasis B = cubicBasis(u);
  Eigen::Matrix3d R = R_ctrl[0];
  for (int j = 1; j < 4; ++j) {
    R = R * expSO3(B.cb[j] * logSO3(R_ctrl[j - 1].transpose() * R_ctrl[j]));
  }
  return R;
}

Eigen::Vector3d rotationResidual(const std::array<Eigen::Matrix3d, 4>& R_ctrl, double u,
                                 const Eigen::Matrix3d& R_meas, std::array<Eigen::Matrix3d, 4>* J) {
  const CubicBasis B = cubicBasis(u);
  std::array<Eigen::Vector3d, 4> d;
  std::array<Eigen::Matrix3d, 4> A;
  Eigen::Matrix3d R = R_ctrl[0];
  for (int j = 1; j < 4; ++j) {
    d[j] = logSO3(R_ctrl[j - 1].transpose() * R_ctrl[j]);
    A[j] = expSO3(B.cb[j] * d[j]);
    R = R * A[j];
  }
  const Eigen::Vector3d r = logSO3(R.transpose() * R_meas);
  if (J == nullptr) return r;

  // R = R0 A1 A2 A3; a right increment η of A_j moves R by ε = S_j^T η with S_j = A_{j+1}..A_3,
  // and a change Δd_j of d_j gives η = Jr(cb_j d_j) cb_j Δd_j. Control increments change
  // d_j = Log(R_{j-1}^T R_j) by Jr^{-1}(d_j) δ_j - Jl^{-1}(d_j) δ_{j-1}.
  std::array<Eigen::Matrix3d, 4> S;
  S[3].setIdentity();
  for (int j = 2; j >= 0; --j) S[j] = A[j + 1] * S[j + 1];
  std::array<Eigen::Matrix3d, 4> G;
  for (int j = 1; j < 4; ++j) {
    G[j] = S[j].transpose() * rightJacobianSO3(B.cb[j] * d[j]) * B.cb[j];
  }
  std::array<Eigen::Matrix3d, 4> dEps;
  dEps[0] = S[0].transpose() - G[1] * leftJacobianInvSO3(d[1]);
  for (int m = 1; m < 3; ++m) {
    dEps[m] = G[m] * rightJacobianInvSO3(d[m]) - G[m + 1] * leftJacobianInvSO3(d[m + 1]);
  }
  dEps[3] = G[3] * rightJacobianInvSO3(d[3]);
  // r' = Log(Exp(-ε) Exp(r)) ≈ r - Jl^{-1}(r) ε.
  const Eigen::Matrix3d dr_deps = -leftJacobianInvSO3(r);
  for (int m = 0; m < 4; ++m) (*J)[m] = dr_deps * dEps[m];
  return r;
}

HeldControls findHeldControls(const SplineLayout& layout, const std::vector<StampedPose>& poses) {
  const int n = layout.numControls();
  HeldControls out;
  out.held.assign(n, 0);
  out.p_IinG.assign(n, Eigen::Vector3d::Zero());
  out.R_ItoG.assign(n, Eigen::Matrix3d::Identity());
  auto before = [](const StampedPose& p, TimeNs t) { return p.t_ns < t; };
  for (int j = 0; j < n; ++j) {
    // Support of control j: knots j-3 .. j+1. Include one sample beyond each end so that the
    // pose is known to be constant over the whole support, not just at the samples inside.
    auto lo = std::lower_bound(poses.begin(), poses.end(), layout.knotNs(j - 3), before);
    auto hi = std::lower_bound(poses.begin(), poses.end(), layout.knotNs(j + 1) + 1, before);
    if (lo != poses.begin()) --lo;
    if (hi != poses.end()) ++hi;
    if (hi - lo < 2) continue;
    const bool constant =
        std::all_of(lo, hi, [&](const StampedPose& p) { return samePose(p.pose, lo->pose); });
    if (!constant) continue;
    out.held[j] = 1;
    out.p_IinG[j] = lo->pose.p_IinG;
    out.R_ItoG[j] = toRot(lo->pose.q_ItoG);
  }
  return out;
}

std::vector<Eigen::Vector3d> fitPositions(const SplineLayout& layout,
                                          const std::vector<StampedPose>& poses,
                                          const HeldControls& held) {
  const int n = layout.numControls();
  BandedSpdSystem sys(n, 3, 3);
  for (const StampedPose& sp : poses) {
    int seg = 0;
    double u = 0.0;
    layout.locate(sp.t_ns, &seg, &u);
    const CubicBasis B = cubicBasis(u);
    for (int a = 0; a < 4; ++a) {
      for (int b = a; b < 4; ++b) sys.addSym(seg + a, seg + b, B.b[a] * B.b[b]);
      sys.rhs().row(seg + a) += B.b[a] * sp.pose.p_IinG.transpose();
    }
  }
  // Second-difference prior: c_{j-1} - 2 c_j + c_{j+1} ≈ 0 (acceleration, vanishing weight).
  const double lambda = priorWeight(layout, poses.size());
  const double e[3] = {1.0, -2.0, 1.0};
  for (int j = 1; j + 1 < n; ++j) {
    for (int a = 0; a < 3; ++a) {
      for (int b = a; b < 3; ++b) sys.addSym(j - 1 + a, j - 1 + b, lambda * e[a] * e[b]);
    }
  }
  for (int j = 0; j < n; ++j) {
    if (held.held[j]) sys.pin(j, held.p_IinG[j].transpose());
  }
  Eigen::MatrixXd X;
  std::vector<Eigen::Vector3d> c(n, Eigen::Vector3d::Zero());
  if (!sys.solve(&X)) return c;  // cannot happen with the prior; caller checks finiteness
  for (int j = 0; j < n; ++j) c[j] = X.row(j).transpose();
  return c;
}

namespace {

std::vector<Eigen::Matrix3d> initialRotations(const SplineLayout& layout,
                                              const std::vector<StampedPose>& poses) {
  const int n = layout.numControls();
  std::vector<Eigen::Matrix3d> R(n);
  auto before = [](const StampedPose& p, TimeNs t) { return p.t_ns < t; };
  for (int j = 0; j < n; ++j) {
    const TimeNs t = std::clamp(layout.knotNs(j - 1), poses.front().t_ns, poses.back().t_ns);
    auto it = std::lower_bound(poses.begin(), poses.end(), t, before);
    if (it == poses.begin() || it->t_ns == t) {
      R[j] = toRot(it->pose.q_ItoG);
      continue;
    }
    const StampedPose& a = *(it - 1);
    const StampedPose& b = *it;
    const double s = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    R[j] = toRot(a.pose.q_ItoG.normalized().slerp(s, b.pose.q_ItoG.normalized()));
  }
  return R;
}

}  // namespace

std::vector<Eigen::Matrix3d> fitRotations(const SplineLayout& layout,
                                          const std::vector<StampedPose>& poses,
                                          const HeldControls& held) {
  const int n = layout.numControls();
  std::vector<Eigen::Matrix3d> R = initialRotations(layout, poses);
  for (int j = 0; j < n; ++j) {
    if (held.held[j]) R[j] = held.R_ItoG[j];
  }
  std::vector<int> seg(poses.size());
  std::vector<double> u(poses.size());
  std::vector<Eigen::Matrix3d> R_meas(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    layout.locate(poses[k].t_ns, &seg[k], &u[k]);
    R_meas[k] = toRot(poses[k].pose.q_ItoG);
  }
  const double lambda = priorWeight(layout, poses.size());
  const double damping = 1e-3 * lambda;
  for (int iter = 0; iter < kMaxGaussNewtonIterations; ++iter) {
    BandedSpdSystem sys(3 * n, 11, 1);  // 4 neighbouring 3×3 blocks: half-width 3·3 + 2
    auto addBlock = [&](int ca, int cb, const Eigen::Matrix3d& M) {  // H(ca, cb) block, ca <= cb
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          if (ca == cb && c < r) continue;
          sys.addSym(3 * ca + r, 3 * cb + c, M(r, c));
        }
      }
    };
    std::array<Eigen::Matrix3d, 4> J;
    for (size_t k = 0; k < poses.size(); ++k) {
      const int s = seg[k];
      const std::array<Eigen::Matrix3d, 4> Rc = {R[s], R[s + 1], R[s + 2], R[s + 3]};
      const Eigen::Vector3d r = rotationResidual(Rc, u[k], R_meas[k], &J);
      const double rn = r.norm();
      const double w = rn <= kHuberRad ? 1.0 : kHuberRad / rn;
      for (int a = 0; a < 4; ++a) {
        for (int b = a; b < 4; ++b) addBlock(s + a, s + b, w * J[a].transpose() * J[b]);
        sys.rhs().block<3, 1>(3 * (s + a), 0) -= w * J[a].transpose() * r;
      }
    }
    // Prior: e_j = d_j - d_{j-1} ≈ 0 with d_j = Log(R_j^T R_{j+1}).
    std::vector<Eigen::Vector3d> d(n - 1);
    for (int j = 0; j + 1 < n; ++j) d[j] = logSO3(R[j].transpose() * R[j + 1]);
    for (int j = 1; j + 1 < n; ++j) {
      const Eigen::Vector3d e = d[j] - d[j - 1];
      const std::array<Eigen::Matrix3d, 3> Je = {
          leftJacobianInvSO3(d[j - 1]), -leftJacobianInvSO3(d[j]) - rightJacobianInvSO3(d[j - 1]),
          rightJacobianInvSO3(d[j])};
      for (int a = 0; a < 3; ++a) {
        for (int b = a; b < 3; ++b)
          addBlock(j - 1 + a, j - 1 + b, lambda * Je[a].transpose() * Je[b]);
        sys.rhs().block<3, 1>(3 * (j - 1 + a), 0) -= lambda * Je[a].transpose() * e;
      }
    }
    for (int i = 0; i < 3 * n; ++i) sys.addSym(i, i, damping);
    for (int j = 0; j < n; ++j) {
      if (!held.held[j]) continue;
      for (int r = 0; r < 3; ++r) sys.pin(3 * j + r, Eigen::RowVectorXd::Zero(1));
    }
    Eigen::MatrixXd delta;
    if (!sys.solve(&delta)) break;
    double max_step = 0.0;
    for (int j = 0; j < n; ++j) {
      if (held.held[j]) continue;
      const Eigen::Vector3d dj = delta.block<3, 1>(3 * j, 0);
      R[j] = orthonormalize(R[j] * expSO3(dj));
      max_step = std::max(max_step, dj.norm());
    }
    if (max_step < 1e-12) break;
  }
  return R;
}

}  // namespace dsvio::sim::detail
