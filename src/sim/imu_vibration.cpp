#include "sim/imu_vibration.hpp"

#include <cmath>
#include <random>
#include <string>

namespace dsvio::sim {
namespace {

constexpr int kWarmupSamples = 400;  // the resonators settle before the first sample

// y[n] = a1 y[n-1] + a2 y[n-2] + x[n], poles at r·e^{±iω0}, r = exp(-π B / fs).
struct Resonator {
  double a1 = 0.0, a2 = 0.0;
  double gain = 1.0;  // scales unit white input to the band's std
  double y1 = 0.0, y2 = 0.0;

  double step(double x) {
    const double y = a1 * y1 + a2 * y2 + gain * x;
    y2 = y1;
    y1 = y;
    return y;
  }
};

Resonator makeResonator(double centre_hz, double bandwidth_hz, double rate_hz, double diff_std) {
  Resonator r;
  const double rad = std::exp(-M_PI * bandwidth_hz / rate_hz);
  const double w0 = 2.0 * M_PI * centre_hz / rate_hz;
  r.a1 = 2.0 * rad * std::cos(w0);
  r.a2 = -rad * rad;
  // Stationary AR(2) (y = a1 y1 + a2 y2 + x): var = (1 - a2) / ((1 + a2)((1 - a2)² - a1²)) for
  // unit x, lag-1 correlation ρ1 = a1 / (1 - a2); successive differences have variance
  // 2 var (1 - ρ1).
  const double var = (1.0 - r.a2) / ((1.0 + r.a2) * ((1.0 - r.a2) * (1.0 - r.a2) - r.a1 * r.a1));
  const double rho1 = r.a1 / (1.0 - r.a2);
  const double diff_var_unit = 2.0 * var * (1.0 - rho1);
  r.gain = diff_std / std::sqrt(diff_var_unit);
  return r;
}

}  // namespace

ImuVibrationConfig eurocMavVibration() {
  // Fitted to the real MH_01 clip (0-10 s; the 12.4 s of IMU the clip's ground truth covers).
  // Std of successive differences, real IMU: gyro 0.0096 0.0072 0.0110 rad/s, accel 0.092 0.080
  // 0.058 m/s²; `dsvio sim --trajectory` along the clip's ground truth without vibration
  // (datasheet noise + the spline's motion): 0.0061 0.0065 0.0051, 0.051 0.052 0.065. Each axis
  // gets the missing sqrt(real² - synthetic²), split as the real differences' spectrum is: ~15 %
  // of the accelerometer's difference power (a few % of the gyro's) in a narrow resonance near
  // 65 Hz, the rest in a broad 9-21 Hz band (motion faster than the 0.1 s spline follows). The
  // synthetic z accelerometer already exceeds the real one: it only gets the 65 Hz line.
  ImuVibrationConfig c;
  VibrationBand low;
  low.centre_hz = 15.0;
  low.bandwidth_hz = 12.0;
  low.gyro_diff_std = Eigen::Vector3d(0.0072, 0.0027, 0.0096);
  low.accel_diff_std = Eigen::Vector3d(0.068, 0.052, 0.0);
  VibrationBand high;
  high.centre_hz = 65.0;
  high.bandwidth_hz = 8.0;
  high.gyro_diff_std = Eigen::Vector3d(0.0015, 0.0015, 0.0015);
  high.accel_diff_std = Eigen::Vector3d(0.035, 0.031, 0.020);
  c.bands = {low, high};
  return c;
}

Status addVibration(const ImuVibrationConfig& c, double rate_hz, std::vector<ImuSample>* imu,
                    const std::vector<Eigen::Matrix<double, 6, 1>>* axis_scale) {
  if (axis_scale != nullptr && axis_scale->size() != imu->size()) {
    return makeError("IMU vibration", "one axis scale per sample is needed");
  }
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0 && std::isfinite(c.scale) && c.scale >= 0.0)) {
    return makeError("IMU vibration", "rate and scale must be finite and positive");
  }
  std::vector<Resonator> filters;  // band-major, then gyro x y z, accel x y z
  for (const VibrationBand& b : c.bands) {
    if (!(b.centre_hz > 0.0 && b.centre_hz < 0.5 * rate_hz && b.bandwidth_hz > 0.0 &&
          std::isfinite(b.bandwidth_hz) && b.gyro_diff_std.allFinite() &&
          b.accel_diff_std.allFinite() && b.gyro_diff_std.minCoeff() >= 0.0 &&
          b.accel_diff_std.minCoeff() >= 0.0)) {
      return makeError("IMU vibration", "band at " + std::to_string(b.centre_hz) +
                                            " Hz is not below Nyquist or has a bad width or size");
    }
    for (int k = 0; k < 6; ++k) {
      const double s = c.scale * (k < 3 ? b.gyro_diff_std[k] : b.accel_diff_std[k - 3]);
      filters.push_back(makeResonator(b.centre_hz, b.bandwidth_hz, rate_hz, s));
    }
  }
  if (filters.empty() || imu->empty()) return Status::ok();
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int n = 0; n < kWarmupSamples; ++n) {
    for (Resonator& f : filters) f.step(n01(rng));
  }
  for (std::size_t n = 0; n < imu->size(); ++n) {
    ImuSample& s = (*imu)[n];
    for (std::size_t i = 0; i < filters.size(); ++i) {
      const int k = static_cast<int>(i % 6);
      // The filters run unscaled (same draws with or without an envelope); the output is scaled.
      const double v = filters[i].step(n01(rng)) * (axis_scale ? (*axis_scale)[n][k] : 1.0);
      if (k < 3) {
        s.w_radps[k] += v;
      } else {
        s.a_mps2[k - 3] += v;
      }
    }
  }
  return Status::ok();
}

Eigen::Matrix<double, 6, 1> successiveDifferenceStd(const std::vector<ImuSample>& imu,
                                                    std::size_t begin, std::size_t end) {
  end = std::min(end, imu.size());
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero(), sum2 = sum;
  std::size_t n = 0;
  for (std::size_t k = begin + 1; k < end; ++k) {
    Eigen::Matrix<double, 6, 1> d;
    d << imu[k].w_radps - imu[k - 1].w_radps, imu[k].a_mps2 - imu[k - 1].a_mps2;
    sum += d;
    sum2 += d.cwiseProduct(d);
    ++n;
  }
  if (n < 2) return Eigen::Matrix<double, 6, 1>::Zero();
  const Eigen::Matrix<double, 6, 1> mean = sum / static_cast<double>(n);
  return (sum2 / static_cast<double>(n) - mean.cwiseProduct(mean)).cwiseMax(0.0).cwiseSqrt();
}

}  // namespace dsvio::sim
