#include "sim/vibration_envelope.hpp"

#include <cmath>
#include <string>

namespace dsvio::sim {
namespace {

Vector6d v6(double a, double b, double c, double d, double e, double f) {
  Vector6d v;
  v << a, b, c, d, e, f;
  return v;
}

// Centred moving mean over 2·half + 1 samples (shorter at the ends).
std::vector<double> movingMean(const std::vector<double>& x, std::size_t half) {
  std::vector<double> prefix(x.size() + 1, 0.0);
  for (std::size_t k = 0; k < x.size(); ++k) prefix[k + 1] = prefix[k] + x[k];
  std::vector<double> out(x.size(), 0.0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::size_t lo = k >= half ? k - half : 0;
    const std::size_t hi = std::min(x.size(), k + half + 1);
    out[k] = (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
  }
  return out;
}

}  // namespace

VibrationEnvelopeConfig handheldEnvelope() {
  // Least squares over 0.5 s windows of the real MH_01 clip and MH_04's first 9.5 s (mean |jerk|
  // of the ground truth smoothed over 0.1 s, as the 0.1 s spline is); standing: the clip's
  // quietest windows (the held-out MH_01 window stands at ~0.06 m/s² on x).
  VibrationEnvelopeConfig c;
  c.moving_floor_diff_std = v6(0.0047, 0.0055, 0.0065, 0.068, 0.055, 0.043);
  // The simulator's 0.1 s spline has about 3× the jerk of that smoothed ground truth (the
  // rendered clip came out 1.2-1.8× too loud with these gains as fitted): gains / 3.
  c.gain_per_jerk = v6(0.00075, 0.00088, 0.00112, 0.0066, 0.0063, 0.0027) / 3.0;
  // Standing: MH_04's 2.5 s on the ground before its rotors start (the held-out MH_01 window
  // stands at ~0.06 m/s² on x); the gyro is then at its white noise.
  c.standing_diff_std = v6(0.0030, 0.0045, 0.0040, 0.080, 0.050, 0.045);
  // Set-down: MH_04's (1 m/s² on x over 0.5 s, 0.26 the next 0.5 s) and MH_01's (0.58 over 2 s).
  c.setdown_diff_std = v6(0.012, 0.035, 0.024, 0.60, 0.30, 0.35);
  return c;
}

VibrationEnvelopeConfig flyingEnvelope() {
  // In flight the rotors set the level; it does not follow the motion (correlation with jerk,
  // speed, acceleration or rate under 0.3 per axis): the mean of the three flights' windows.
  VibrationEnvelopeConfig c;
  c.moving_floor_diff_std = v6(0.027, 0.109, 0.052, 2.36, 0.79, 1.36);
  c.gain_per_jerk.setZero();
  c.standing_diff_std = v6(0.014, 0.016, 0.015, 0.32, 0.31, 0.20);
  c.setdown_diff_std = c.standing_diff_std;  // landing with rotors on: not measured
  // Rotor lines alias near Nyquist: real V2_01 in flight has 69 % of the accelerometer's
  // difference power at 80-100 Hz, 29 % at 30-80 Hz and 3 % below 30 Hz (the hand-held bands
  // put half of it at 10-30 Hz, where it integrates into velocity the filter cannot explain).
  VibrationBand rotor;
  rotor.centre_hz = 90.0;
  rotor.bandwidth_hz = 15.0;
  rotor.gyro_diff_std = Eigen::Vector3d(0.83, 0.83, 0.83);
  rotor.accel_diff_std = rotor.gyro_diff_std;
  VibrationBand mid;
  mid.centre_hz = 50.0;
  mid.bandwidth_hz = 25.0;
  mid.gyro_diff_std = Eigen::Vector3d(0.55, 0.55, 0.55);
  mid.accel_diff_std = mid.gyro_diff_std;
  c.bands = {rotor, mid};
  return c;
}

Expected<VibrationEnvelopeConfig> vibrationEnvelopeByName(const std::string& name) {
  if (name == "handheld") return handheldEnvelope();
  if (name == "flying") return flyingEnvelope();
  if (name == "fixed") {
    VibrationEnvelopeConfig c;
    c.enabled = false;
    return c;
  }
  return makeError("vibration envelope",
                   "unknown envelope '" + name + "' (handheld, flying or fixed)");
}

Expected<std::vector<Vector6d>> vibrationEnvelope(const VibrationEnvelopeConfig& c,
                                                  const std::vector<KinematicState>& motion,
                                                  double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0 && std::isfinite(c.window_s) && c.window_s > 0.0)) {
    return makeError("vibration envelope", "rate and window must be finite and positive");
  }
  const std::size_t n = motion.size();
  std::vector<double> speed(n), rate(n), jerk(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    speed[k] = motion[k].v_IinG.norm();
    rate[k] = motion[k].w_IinI.norm();
    if (k > 0) {
      const double dt_s = 1e-9 * static_cast<double>(motion[k].t_ns - motion[k - 1].t_ns);
      if (dt_s > 0.0) jerk[k] = (motion[k].a_IinG - motion[k - 1].a_IinG).norm() / dt_s;
    }
  }
  if (n > 1) jerk[0] = jerk[1];
  const auto half = static_cast<std::size_t>(std::lround(0.5 * c.window_s * rate_hz));
  const std::vector<double> speed_m = movingMean(speed, half);
  const std::vector<double> rate_m = movingMean(rate, half);
  const std::vector<double> jerk_m = movingMean(jerk, half);
  const auto setdown_samples = static_cast<std::size_t>(std::lround(c.setdown_s * rate_hz));
  std::vector<Vector6d> out(n);
  bool was_moving = false;
  std::size_t setdown_left = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const bool standing = speed_m[k] < c.standing_speed_mps && rate_m[k] < c.standing_rate_radps;
    if (standing && was_moving) setdown_left = setdown_samples;
    was_moving = !standing;
    if (!standing) {
      setdown_left = 0;
      out[k] = c.moving_floor_diff_std + c.gain_per_jerk * jerk_m[k];
    } else if (setdown_left > 0) {
      --setdown_left;
      out[k] = c.setdown_diff_std;
    } else {
      out[k] = c.standing_diff_std;
    }
  }
  return out;
}

std::vector<Vector6d> vibrationScales(const std::vector<Vector6d>& envelope,
                                      const Vector6d& base_diff_std,
                                      const ImuVibrationConfig& bands) {
  Vector6d band_var = Vector6d::Zero();
  for (const VibrationBand& b : bands.bands) {
    Vector6d s;
    s << b.gyro_diff_std, b.accel_diff_std;
    band_var += s.cwiseProduct(s);
  }
  const Vector6d band_std = (band_var * bands.scale * bands.scale).cwiseSqrt();
  std::vector<Vector6d> out(envelope.size(), Vector6d::Zero());
  for (std::size_t k = 0; k < envelope.size(); ++k) {
    for (int i = 0; i < 6; ++i) {
      if (!(band_std[i] > 0.0)) continue;
      const double missing2 = envelope[k][i] * envelope[k][i] - base_diff_std[i] * base_diff_std[i];
      out[k][i] = std::sqrt(std::max(missing2, 0.0)) / band_std[i];
    }
  }
  return out;
}

Vector6d whiteNoiseDiffStd(const ImuNoise& noise, double noise_scale, double rate_hz) {
  // Discrete white noise σ = density·√rate; a difference of two independent samples: ×√2.
  const double k = noise_scale * std::sqrt(2.0 * rate_hz);
  return v6(noise.gyro_noise_density, noise.gyro_noise_density, noise.gyro_noise_density,
            noise.accel_noise_density, noise.accel_noise_density, noise.accel_noise_density) *
         k;
}

}  // namespace dsvio::sim
