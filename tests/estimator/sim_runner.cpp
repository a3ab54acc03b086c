#include "sim_runner.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "error_state.hpp"

namespace dsvio::estimator::test {

double FrameError::neesOrientation() const {
  return dtheta.dot(P.topLeftCorner<3, 3>().ldlt().solve(dtheta));
}

double FrameError::neesPosition() const {
  return dp.dot(P.bottomRightCorner<3, 3>().ldlt().solve(dp));
}

double FrameError::neesCalib() const {
  if (calib_error.size() == 0) return 0.0;
  return calib_error.dot(calib_P.ldlt().solve(calib_error));
}

double FrameError::neesCalibBlock(int start, int n) const {
  const Eigen::VectorXd e = calib_error.segment(start, n);
  return e.dot(calib_P.block(start, start, n, n).ldlt().solve(e));
}

void AneesAccumulator::add(const RunResult& r) {
  const size_t n = r.errors.size();
  orientation_.resize(std::max(orientation_.size(), n), 0.0);
  position_.resize(orientation_.size(), 0.0);
  calib_.resize(orientation_.size(), 0.0);
  for (size_t f = 0; f < n; ++f) {
    orientation_[f] += r.errors[f].neesOrientation() / runs_;
    position_[f] += r.errors[f].neesPosition() / runs_;
    calib_[f] += r.errors[f].neesCalib() / runs_;
  }
}

double AneesAccumulator::overFrames(const std::vector<double>& per_frame) const {
  if (per_frame.empty()) return 0.0;
  double sum = 0.0;
  for (const double v : per_frame) sum += v;
  return sum / static_cast<double>(per_frame.size());
}

namespace {

// The true error of the filter's calibration states (calib_state.hpp order).
void calibError(const SimData& sim, const MsckfEstimator& est, FrameError* e) {
  const OnlineCalibration& calib = est.onlineCalibration();
  VariableList blocks;
  std::vector<double> err;
  if (calib.estimatesTime()) {
    blocks.push_back(calib.timeVariable());
    err.push_back(sim.config.timeshift_s - calib.mean().dt_s);
  }
  if (calib.estimatesExtrinsics()) {
    blocks.push_back(calib.extrinsicVariable());
    const CalibState truth = CalibState::fromExtrinsic(sim.T_C0toI_true);
    const Eigen::Vector3d dth = quatError(truth.q_ItoC0, calib.mean().q_ItoC0);
    const Eigen::Vector3d dp = truth.p_C0inI - calib.mean().p_C0inI;
    for (int i = 0; i < 3; ++i) err.push_back(dth(i));
    for (int i = 0; i < 3; ++i) err.push_back(dp(i));
  }
  const CameraCalibration& cam = est.cameraCalibrationStates();
  for (const auto& [v, truth] :
       {std::pair{cam.cam0(), &sim.config.cam0_dk}, std::pair{cam.cam1(), &sim.config.cam1_dk}}) {
    if (v == nullptr) continue;
    blocks.push_back(v);
    for (int i = 0; i < 4; ++i) err.push_back((*truth)(i)-v->dk(i));
  }
  if (cam.stereo() != nullptr) {
    blocks.push_back(cam.stereo());
    const Eigen::Vector3d dth =
        quatError(rotToJpl(sim.T_C0toC1_true.linear()), cam.stereo()->q_C0toC1);
    const Eigen::Vector3d dp = sim.T_C0toC1_true.translation() - cam.stereo()->p_C0inC1;
    for (int i = 0; i < 3; ++i) err.push_back(dth(i));
    for (int i = 0; i < 3; ++i) err.push_back(dp(i));
  }
  if (blocks.empty()) return;
  e->calib_error = Eigen::Map<const Eigen::VectorXd>(err.data(), static_cast<int>(err.size()));
  e->calib_P = est.state().marginalCovariance(blocks);
}

}  // namespace

RigModel rigFor(const SimData& sim) {
  RigModel r;
  r.imu_noise = sim.config.imu_noise;
  r.T_C0toI = sim.T_C0toI;
  r.T_C0toC1 = sim.T_C0toC1;
  r.focal_px = sim.config.focal_px;
  CameraIntrinsics K;  // the written pinhole lens (intrinsic states are corrections to it)
  K.width = sim.config.width_px;
  K.height = sim.config.height_px;
  K.fx = K.fy = sim.config.focal_px;
  K.cx = 0.5 * sim.config.width_px;
  K.cy = 0.5 * sim.config.height_px;
  r.cam0 = r.cam1 = K;
  return r;
}

MsckfConfig configFor(const SimData& sim) {
  MsckfConfig c;
  c.gravity_mps2 = sim.config.gravity_mps2;
  c.feature_sigma_px = sim.config.pixel_sigma_px;
  return c;
}

Mat15 smallInitialCovariance() {
  Vec15 s;
  s << 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.01, 0.01, 0.01;
  return s.cwiseProduct(s).asDiagonal();
}

RunResult runOnSim(const SimData& sim, const MsckfConfig& config, const RigModel& rig,
                   const Mat15& P0, std::uint64_t init_seed) {
  RunResult out;
  MsckfEstimator est(config, rig);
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
  size_t f = 0;
  double se = 0.0;
  const auto processFrame = [&] {
    if (!est.processFrame(sim.frames[f]).isOk()) ++out.failed_frames;
    // The truth at the state's time (the frame's IMU-clock time, off the IMU grid when a time
    // shift is estimated).
    const TimeNs t = est.timeNs();
    const TruthState x = lissajousTruth(nsToSec(t - sim.config.t0_ns), sim.config.speed_scale);
    FrameError e;
    e.t_ns = sim.frames[f].t_ns;
    e.dtheta = quatError(rotToJpl(x.R_ItoG.transpose()), est.imuState().q_GtoI);
    e.dp = x.p_IinG - est.imuState().p_IinG;
    e.P = est.poseCovariance();
    e.landmarks = static_cast<int>(est.landmarks().landmarks().size());
    calibError(sim, est, &e);
    se += e.dp.squaredNorm();
    out.errors.push_back(e);
    ++f;
  };
  for (size_t k = 0; k < sim.imu.size(); ++k) {
    // Frames between the previous sample and this one (a time-shifted frame time).
    while (k > 0 && f < sim.frames.size() && est.imuTimeOf(sim.frames[f].t_ns) < sim.imu[k].t_ns) {
      processFrame();
    }
    (void)est.propagate(sim.imu[k]);
    while (f < sim.frames.size() && est.imuTimeOf(sim.frames[f].t_ns) <= sim.imu[k].t_ns) {
      processFrame();
    }
  }
  out.stats = est.stats();
  out.calib = est.calibration();
  if (!out.errors.empty()) {
    out.ate_rmse_m = std::sqrt(se / out.errors.size());
    out.final_position_error_m = out.errors.back().dp.norm();
  }
  return out;
}

}  // namespace dsvio::estimator::test
