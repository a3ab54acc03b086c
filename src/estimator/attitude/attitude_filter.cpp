#include "estimator/attitude/attitude_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace dsvio::estimator {
namespace {

constexpr const char* kWhere = "attitude filter";

// The exact JPL quaternion of exp(-[θ]×) (jplFromSmallAngle is first order in the angle).
QuatJpl jplFromRotationVector(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-12) return jplFromSmallAngle(theta);
  QuatJpl q;
  q.head<3>() = std::sin(0.5 * angle) / angle * theta;
  q(3) = std::cos(0.5 * angle);
  return q;
}

bool isCovariance(const Mat6& P) {
  return P.allFinite() && (P - P.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + P.norm()) &&
         P.ldlt().info() == Eigen::Success && P.diagonal().minCoeff() > 0;
}

}  // namespace

Status AttitudeFilterConfig::validate() const {
  if (!(imu_noise.gyro_noise_density > 0 && imu_noise.gyro_random_walk > 0 &&
        imu_noise.accel_noise_density > 0)) {
    return makeError(kWhere, "IMU noise densities must be positive");
  }
  if (!(gravity_mps2 > 0)) return makeError(kWhere, "gravity must be positive");
  return gravity.validate();
}

void attitudeTransition(const Eigen::Vector3d& omega_hat_radps, double h_s, const ImuNoise& noise,
                        Mat6* Phi, Mat6* Q) {
  const Eigen::Vector3d theta = omega_hat_radps * h_s;
  const double phi = theta.norm();
  const Eigen::Matrix3d K = skew(theta);
  // ∫₀¹ exp(-s K) ds = I - (1 - cos φ)/φ² K + (φ - sin φ)/φ³ K² (series below 1e-4 rad).
  double c1 = 0.5, c2 = 1.0 / 6.0;
  if (phi > 1e-4) {
    c1 = (1.0 - std::cos(phi)) / (phi * phi);
    c2 = (phi - std::sin(phi)) / (phi * phi * phi);
  }
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  Phi->setIdentity();
  Phi->topLeftCorner<3, 3>() = expSO3(-theta);
  Phi->topRightCorner<3, 3>() = -h_s * (I3 - c1 * K + c2 * K * K);
  const double sg2 = noise.gyro_noise_density * noise.gyro_noise_density;
  const double sw2 = noise.gyro_random_walk * noise.gyro_random_walk;
  Q->setZero();
  Q->topLeftCorner<3, 3>() = (sg2 * h_s + sw2 * h_s * h_s * h_s / 3.0) * I3;
  Q->topRightCorner<3, 3>() = -0.5 * sw2 * h_s * h_s * I3;
  Q->bottomLeftCorner<3, 3>() = Q->topRightCorner<3, 3>();
  Q->bottomRightCorner<3, 3>() = sw2 * h_s * I3;
}

Status AttitudeFilter::initialize(TimeNs t_ns, const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g,
                                  const Mat6& P) {
  DSVIO_RETURN_IF_ERROR(config_.validate());
  DSVIO_RETURN_IF_ERROR(setState(q_GtoI, b_g, P));
  t_ns_ = t_ns;
  have_rate_ = false;
  window_.clear();
  initialized_ = true;
  return Status::ok();
}

Status AttitudeFilter::setState(const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g, const Mat6& P) {
  if (!q_GtoI.allFinite() || q_GtoI.norm() < 0.5 || !b_g.allFinite()) {
    return makeError(kWhere, "setState: non-finite or non-unit orientation / bias");
  }
  if (!isCovariance(P)) return makeError(kWhere, "setState: covariance not symmetric PD");
  q_GtoI_ = jplNormalize(q_GtoI);
  b_g_ = b_g;
  P_ = 0.5 * (P + P.transpose());
  return Status::ok();
}

Status AttitudeFilter::setStateAt(TimeNs t_ns, const QuatJpl& q_GtoI, const Eigen::Vector3d& b_g,
                                  const Mat6& P) {
  if (initialized_ && t_ns < t_ns_) return makeError(kWhere, "setStateAt: before the filter time");
  DSVIO_RETURN_IF_ERROR(setState(q_GtoI, b_g, P));
  t_ns_ = t_ns;
  return Status::ok();
}

Status AttitudeFilter::propagate(const ImuSample& sample) {
  if (!initialized_) return makeError(kWhere, "propagate before initialize");
  if (!sample.w_radps.allFinite() || !sample.a_mps2.allFinite()) {
    ++stats_.rejected;
    return makeError(kWhere, "non-finite IMU sample");
  }
  if (!have_rate_ && sample.t_ns == t_ns_) {
    last_w_m_ = sample.w_radps;
    have_rate_ = true;
    return Status::ok();
  }
  if (sample.t_ns <= t_ns_) {
    ++stats_.rejected;
    return makeError(kWhere, "IMU sample not after the filter time");
  }
  const double h = 1e-9 * static_cast<double>(sample.t_ns - t_ns_);
  const Eigen::Vector3d w_prev = have_rate_ ? last_w_m_ : sample.w_radps;
  omega_hat_ = 0.5 * (w_prev + sample.w_radps) - b_g_;
  Mat6 Phi, Q;
  attitudeTransition(omega_hat_, h, config_.imu_noise, &Phi, &Q);
  q_GtoI_ = jplNormalize(jplMultiply(jplFromRotationVector(omega_hat_ * h), q_GtoI_));
  P_ = Phi * P_ * Phi.transpose() + Q;
  P_ = 0.5 * (P_ + P_.transpose());
  t_ns_ = sample.t_ns;
  last_w_m_ = sample.w_radps;
  last_dt_s_ = h;
  have_rate_ = true;
  ++stats_.propagations;
  return Status::ok();
}

Expected<bool> AttitudeFilter::updateGravity(const Eigen::Vector3d& a_m_mps2) {
  if (!initialized_) return makeError(kWhere, "update before initialize");
  const double g = config_.gravity_mps2;
  const std::optional<double> sigma2 = gravityMeasurementVariance(
      a_m_mps2, g, sensorVarianceFor(config_.imu_noise, 1.0 / last_dt_s_), config_.gravity);
  if (!sigma2) {
    ++stats_.gated;
    return false;
  }
  const Eigen::Vector3d r = a_m_mps2 - predictedGravityReading(jplToRot(q_GtoI_), g);
  DSVIO_RETURN_IF_ERROR(correct(r, *sigma2 * Eigen::Matrix3d::Identity()));
  return true;
}

Status AttitudeFilter::correct(const Eigen::Vector3d& r, const Eigen::Matrix3d& R) {
  Eigen::Matrix<double, 3, 6> H = Eigen::Matrix<double, 3, 6>::Zero();
  H.leftCols<3>() = gravityReadingJacobian(jplToRot(q_GtoI_), config_.gravity_mps2);
  const Eigen::Matrix3d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 3> K = P_ * H.transpose() * S.inverse();
  const Eigen::Matrix<double, 6, 1> dx = K * r;
  if (!dx.allFinite()) return makeError(kWhere, "non-finite gravity correction");
  const Mat6 IKH = Mat6::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();  // Joseph form
  P_ = 0.5 * (P_ + P_.transpose());
  q_GtoI_ = jplNormalize(jplMultiply(jplFromSmallAngle(dx.head<3>()), q_GtoI_));
  b_g_ += dx.tail<3>();
  ++stats_.updates;
  return Status::ok();
}

Expected<std::optional<WindowedGravity>> AttitudeFilter::propagateAndMeasure(
    const ImuSample& sample) {
  DSVIO_RETURN_IF_ERROR(propagate(sample));
  const std::uint64_t gated_before = window_.gated();
  std::optional<WindowedGravity> m = window_.add(sample, rGtoI(), b_a_);
  stats_.gated += window_.gated() - gated_before;
  return m;
}

Status AttitudeFilter::updateWindowed(const WindowedGravity& m) {
  if (!initialized_) return makeError(kWhere, "update before initialize");
  const Eigen::Vector3d r =
      m.z_mps2 - predictedGravityReading(jplToRot(q_GtoI_), config_.gravity_mps2) - b_a_;
  return correct(r, m.R);
}

Expected<bool> AttitudeFilter::processImu(const ImuSample& sample) {
  if (config_.gravity.window_s > 0) {
    const auto m = propagateAndMeasure(sample);
    if (!m) return m.error();
    if (!*m) return false;
    DSVIO_RETURN_IF_ERROR(updateWindowed(**m));
    return true;
  }
  DSVIO_RETURN_IF_ERROR(propagate(sample));
  if (samples_seen_++ % static_cast<std::uint64_t>(config_.gravity.every_n_samples) != 0) {
    return false;
  }
  return updateGravity(sample.a_mps2);
}

}  // namespace dsvio::estimator
