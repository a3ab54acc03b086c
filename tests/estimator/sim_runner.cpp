#include "sim_runner.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "error_state.hpp"

namespace dsvio::estimator::test {

double FrameError::neesOrientation() const {
  return dtheta.dot(P.topLeftCorner<3, 3>().ldlt().solve(dtheta));
}

double FrameError::neesPosition() const {
  return dp.dot(P.bottomRightCorner<3, 3>().ldlt().solve(dp));
}

MsckfConfig configFor(const SimData& sim) {
  MsckfConfig c;
  c.imu_noise = sim.config.imu_noise;
  c.gravity_mps2 = sim.config.gravity_mps2;
  c.T_C0toI = sim.T_C0toI;
  c.T_C0toC1 = sim.T_C0toC1;
  c.feature_sigma = sim.sigma_normalized();
  return c;
}

Mat15 smallInitialCovariance() {
  Vec15 s;
  s << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.01, 0.01, 0.01;
  return s.cwiseProduct(s).asDiagonal();
}

RunResult runOnSim(const SimData& sim, const MsckfConfig& config, const Mat15& P0,
                   std::uint64_t init_seed) {
  RunResult out;
  MsckfEstimator est(config);
  ImuState x0 = truthImuState(sim, 0);
  if (init_seed != 0) {
    std::mt19937_64 rng(init_seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Vec15 z;
    for (int i = 0; i < 15; ++i) z(i) = n(rng);
    const Mat15 L = P0.llt().matrixL();
    x0 = boxplus(x0, L * z);
  }
  if (!est.initialize(x0.t_ns, x0.q_GtoI, x0.b_g, x0.v_IinG, x0.b_a, x0.p_IinG, P0).isOk()) {
    out.failed_frames = -1;
    return out;
  }
  const size_t per_frame = sim.imu.size() / std::max<size_t>(1, sim.frames.size() - 1);
  size_t f = 0;
  double se = 0.0;
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    (void)est.propagate(sim.imu[k]);
    while (f < sim.frames.size() && sim.frames[f].t_ns <= sim.imu[k].t_ns) {
      if (!est.processFrame(sim.frames[f]).isOk()) ++out.failed_frames;
      const ImuState truth = truthImuState(sim, k);
      FrameError e;
      e.t_ns = sim.frames[f].t_ns;
      e.dtheta = quatError(truth.q_GtoI, est.imuState().q_GtoI);
      e.dp = truth.p_IinG - est.imuState().p_IinG;
      e.P = est.poseCovariance();
      se += e.dp.squaredNorm();
      out.errors.push_back(e);
      ++f;
    }
  }
  (void)per_frame;
  out.stats = est.stats();
  if (!out.errors.empty()) {
    out.ate_rmse_m = std::sqrt(se / out.errors.size());
    out.final_position_error_m = out.errors.back().dp.norm();
  }
  return out;
}

}  // namespace dsvio::estimator::test
