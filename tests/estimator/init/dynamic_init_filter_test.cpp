// The MSCKF started from the motion initializer's state and covariance, on the simulated world:
// it must stay consistent (average NEES of orientation and position not above the 95 % band:
// the suggested P0 is not overconfident) and accurate, with the truth expressed in the
// initializer's frame (its yaw and origin are arbitrary: the truth is moved onto them at the
// initialization time).
#include <gtest/gtest.h>

#include <cmath>

#include "error_state.hpp"
#include "estimator/init/dynamic_initializer.hpp"
#include "estimator/msckf/msckf_estimator.hpp"
#include "sim_runner.hpp"
#include "sim_world.hpp"

namespace dsvio::estimator {
namespace {

struct FilterRun {
  double anees_orientation = 0.0, anees_position = 0.0;  // over the frames after initialization
  double rmse_position_m = 0.0;
  double init_s = 0.0;
  int frames = 0;
};

FilterRun runFromDynamicInit(const test::SimData& sim) {
  FilterRun out;
  DynamicInitRig rig;
  rig.T_C0toI = sim.T_C0toI;
  rig.T_C0toC1 = sim.T_C0toC1;
  rig.imu_noise = sim.config.imu_noise;
  rig.gravity_mps2 = sim.config.gravity_mps2;
  DynamicInitializer init(DynamicInitConfig(), rig);
  size_t next = 0, first_frame = 0;
  Expected<DynamicInitResult> r = makeError("test", "no frames");
  for (size_t f = 0; f < sim.frames.size(); ++f) {
    for (; next < sim.imu.size() && sim.imu[next].t_ns <= sim.frames[f].t_ns; ++next) {
      EXPECT_TRUE(init.addImu(sim.imu[next]).isOk());
    }
    init.addFrame(sim.frames[f]);
    r = init.tryInitialize();
    if (r) {
      first_frame = f;
      break;
    }
  }
  EXPECT_TRUE(r.isOk()) << r.message();
  if (!r) return out;
  out.init_s = nsToSec(r->t_ns - sim.frames.front().t_ns);

  // The gauge: G' (the initializer's) from G by a yaw ψ and an offset fixed at t_init.
  const size_t k0 = next - 1;
  EXPECT_EQ(sim.imu[k0].t_ns, r->t_ns);
  const ImuState x0 = test::truthImuState(sim, k0);
  const Eigen::Matrix3d R_GptoG = jplToRot(x0.q_GtoI).transpose() * jplToRot(r->q_GtoI);
  const double yaw = std::atan2(R_GptoG(1, 0), R_GptoG(0, 0));
  const Eigen::Matrix3d R_GtoGp =
      Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto toGp = [&](ImuState x) {
    x.q_GtoI = rotToJpl(jplToRot(x.q_GtoI) * R_GtoGp.transpose());
    x.p_IinG = R_GtoGp * (x.p_IinG - x0.p_IinG) + r->p_IinG;
    x.v_IinG = R_GtoGp * x.v_IinG;
    return x;
  };

  MsckfEstimator est(test::configFor(sim), test::rigFor(sim));
  EXPECT_TRUE(
      est.initialize(r->t_ns, r->q_GtoI, r->b_g, r->v_IinG, r->b_a, r->p_IinG, r->P0).isOk());
  size_t f = first_frame;
  double se = 0.0;
  for (size_t k = k0; k < sim.imu.size(); ++k) {
    (void)est.propagate(sim.imu[k]);
    while (f < sim.frames.size() && sim.frames[f].t_ns <= sim.imu[k].t_ns) {
      EXPECT_TRUE(est.processFrame(sim.frames[f]).isOk());
      const ImuState truth = toGp(test::truthImuState(sim, k));
      const Eigen::Vector3d dtheta = test::quatError(truth.q_GtoI, est.imuState().q_GtoI);
      const Eigen::Vector3d dp = truth.p_IinG - est.imuState().p_IinG;
      const Mat6 P = est.poseCovariance();
      out.anees_orientation += dtheta.dot(P.topLeftCorner<3, 3>().ldlt().solve(dtheta));
      out.anees_position += dp.dot(P.bottomRightCorner<3, 3>().ldlt().solve(dp));
      se += dp.squaredNorm();
      ++out.frames;
      ++f;
    }
  }
  out.anees_orientation /= out.frames;
  out.anees_position /= out.frames;
  out.rmse_position_m = std::sqrt(se / out.frames);
  return out;
}

TEST(DynamicInitFilter, TheFilterStartedInMotionStaysConsistentAndAccurate) {
  const int runs = 6;
  double o = 0.0, p = 0.0, rmse = 0.0;
  for (int i = 0; i < runs; ++i) {
    test::SimConfig c;
    c.duration_s = 12.0;
    c.seed = 200 + i;
    c.speed_scale = 0.7 + 0.1 * i;
    const FilterRun run = runFromDynamicInit(test::simulate(c));
    ASSERT_GT(run.frames, 100);
    std::printf(
        "seed %d: initialized after %.2f s; ANEES orientation %.2f position %.2f, RMSE "
        "%.3f m over %d frames\n",
        200 + i, run.init_s, run.anees_orientation, run.anees_position, run.rmse_position_m,
        run.frames);
    o += run.anees_orientation / runs;
    p += run.anees_position / runs;
    rmse += run.rmse_position_m / runs;
  }
  std::printf("mean over %d runs: ANEES orientation %.2f, position %.2f (3 dof), RMSE %.3f m\n",
              runs, o, p, rmse);
  // The 95 % band of a 3-dof NEES averaged over 6 runs is [1.37, 5.2] (χ²(18)/6); the
  // frame-to-frame correlation makes the true band wider, so the lower end is loosened. (Before
  // the yaw gauge was taken out of the tilt-velocity Jacobian, orientation was at 20.)
  EXPECT_LT(o, 5.2);
  EXPECT_LT(p, 5.2);
  EXPECT_GT(o, 0.5);
  EXPECT_GT(p, 0.5);
  EXPECT_LT(rmse, 0.10);
}

}  // namespace
}  // namespace dsvio::estimator
