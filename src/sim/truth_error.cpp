#include "sim/truth_error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/rotation.hpp"
#include "io/csv.hpp"
#include "sim/calibration_error.hpp"
#include "sim/texture.hpp"

namespace dsvio::sim {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double unit(std::uint64_t seed, int axis, int term, std::uint64_t tag) {
  return static_cast<double>(hashCell(seed, axis, term, tag) >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

TruthError::TruthError(const TruthErrorConfig& c)
    : active_(c.position_rms_m > 0.0 || c.rotation_rms_rad > 0.0),
      t0_ns_(c.t0_ns),
      reference_speed_mps_(c.reference_speed_mps),
      reference_rate_radps_(c.reference_rate_radps) {
  const double log_lo = std::log(c.min_frequency_hz), log_hi = std::log(c.max_frequency_hz);
  auto draw = [&](Axis& axis, double rms, int a, std::uint64_t tag) {
    double power = 0.0;
    for (int k = 0; k < kTerms; ++k) {
      axis.omega_radps[k] = kTwoPi * std::exp(log_lo + (log_hi - log_lo) * unit(c.seed, a, k, tag));
      axis.phase[k] = kTwoPi * unit(c.seed, a, k, tag + 1);
      // Amplitudes in [0.5, 1.5) so no single term dominates; then scaled to the RMS.
      axis.amplitude[k] = 0.5 + unit(c.seed, a, k, tag + 2);
      power += 0.5 * axis.amplitude[k] * axis.amplitude[k];
    }
    const double scale = power > 0.0 ? rms / std::sqrt(power) : 0.0;
    for (double& amp : axis.amplitude) amp *= scale;
  };
  for (int a = 0; a < 3; ++a) {
    draw(position_[a], c.position_rms_m, a, 0x7E11);
    draw(rotation_[a], c.rotation_rms_rad, a, 0x7E21);
  }
}

double TruthError::eval(const Axis& axis, double t_s) {
  double v = 0.0;
  for (int k = 0; k < kTerms; ++k) {
    v += axis.amplitude[k] * std::sin(axis.omega_radps[k] * t_s + axis.phase[k]);
  }
  return v;
}

Eigen::Vector3d TruthError::positionError(TimeNs t_ns) const {
  const double t_s = nsToSec(t_ns - t0_ns_);
  return {eval(position_[0], t_s), eval(position_[1], t_s), eval(position_[2], t_s)};
}

Eigen::Vector3d TruthError::rotationError(TimeNs t_ns) const {
  const double t_s = nsToSec(t_ns - t0_ns_);
  return {eval(rotation_[0], t_s), eval(rotation_[1], t_s), eval(rotation_[2], t_s)};
}

Pose TruthError::apply(TimeNs t_ns, const KinematicState& truth) const {
  if (!active_) return truth.pose;
  const auto scale = [](double motion, double reference) {
    return reference > 0.0 ? std::min(1.0, motion / reference) : 1.0;
  };
  const double s_p = scale(truth.v_IinG.norm(), reference_speed_mps_);
  const double s_r = scale(truth.w_IinI.norm(), reference_rate_radps_);
  Pose p;
  p.p_IinG = truth.pose.p_IinG + s_p * positionError(t_ns);
  p.q_ItoG =
      (truth.pose.q_ItoG * Eigen::Quaterniond(expSO3(s_r * rotationError(t_ns)))).normalized();
  return p;
}

namespace {

// Replaces fields 1..7 of one data row (no line end) by the pose moved by the error; the problem
// if the row does not parse, empty otherwise.
std::string perturbRow(std::string* row, const Trajectory& traj, const TruthError& error) {
  const std::vector<std::string> f = io::splitCsvLine(*row, io::CsvSeparator::kComma);
  if (f.size() < 8) return "fewer than 8 columns";
  long long t_ns = 0;
  if (!io::parseInt64(f[0], &t_ns)) return "bad timestamp '" + f[0] + "'";
  double v[7];
  for (int k = 0; k < 7; ++k) {
    if (!io::parseDouble(f[k + 1], &v[k]) || !std::isfinite(v[k])) {
      return "bad number '" + f[k + 1] + "'";
    }
  }
  KinematicState truth = traj.evaluate(std::clamp<TimeNs>(t_ns, traj.startNs(), traj.endNs()));
  truth.pose.p_IinG = Eigen::Vector3d(v[0], v[1], v[2]);
  truth.pose.q_ItoG = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
  const Pose moved = error.apply(t_ns, truth);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", moved.p_IinG.x(),
                moved.p_IinG.y(), moved.p_IinG.z(), moved.q_ItoG.w(), moved.q_ItoG.x(),
                moved.q_ItoG.y(), moved.q_ItoG.z());
  // The stamp and the columns after the pose stay byte for byte.
  const std::size_t first = row->find(',');
  std::size_t tail = first;
  for (int c = 1; c < 8 && tail != std::string::npos; ++c) tail = row->find(',', tail + 1);
  *row = row->substr(0, first + 1) + buf + (tail == std::string::npos ? "" : row->substr(tail));
  return "";
}

}  // namespace

Expected<std::string> perturbTruthRows(const std::string& csv, const Trajectory& traj,
                                       const TruthError& error, const std::string& file) {
  std::string out;
  out.reserve(csv.size() + csv.size() / 4);
  std::size_t line_no = 0;
  for (std::size_t b = 0; b < csv.size();) {
    std::size_t e = csv.find('\n', b);
    e = e == std::string::npos ? csv.size() : e + 1;
    std::string line = csv.substr(b, e - b);
    b = e;
    ++line_no;
    std::size_t body = line.size();
    while (body > 0 && (line[body - 1] == '\n' || line[body - 1] == '\r')) --body;
    if (body == 0 || line[0] == '#' || !error.active()) {
      out += line;
      continue;
    }
    std::string row = line.substr(0, body);
    const std::string problem = perturbRow(&row, traj, error);
    if (!problem.empty()) return makeError(file, problem, static_cast<long>(line_no));
    out += row + line.substr(body);
  }
  return out;
}

Status parseTruthError(const std::string& text, double* deg, double* mm) {
  return parseDegMm(text, "--truth-error", "0.05,1", deg, mm);
}

}  // namespace dsvio::sim
