#include "frontend/epipolar_field.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace dsvio::frontend {
namespace {

constexpr int kTerms = 10;
// Huber weights first (convex: a safe start from least squares), then Tukey's biweight, which
// gives gross mismatches no weight at all (real matches are heavy-tailed: RMS about twice the
// median). Both constants give 95 % efficiency on Gaussian errors, in units of the robust scale.
constexpr int kHuberIterations = 4, kIterations = 10;
constexpr double kHuber = 1.345, kTukey = 4.685;

Eigen::Matrix<double, kTerms, 1> cubicTerms(const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  Eigen::Matrix<double, kTerms, 1> t;
  t << 1.0, x, y, x * x, x * y, y * y, x * x * x, x * x * y, x * y * y, y * y * y;
  return t;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

EpipolarField fitEpipolarField(const std::vector<EpipolarSample>& samples) {
  EpipolarField out;
  out.samples = samples.size();
  if (samples.size() < kMinEpipolarFieldSamples) return out;
  for (const auto& s : samples) {  // a NaN would also break the medians' ordering
    if (!std::isfinite(s.signed_px) || !s.xy0.allFinite()) return out;
  }

  std::vector<Eigen::Matrix<double, kTerms, 1>> terms;
  terms.reserve(samples.size());
  for (const auto& s : samples) terms.push_back(cubicTerms(s.xy0));
  std::vector<double> weight(samples.size(), 1.0), abs_residual(samples.size());
  Eigen::Matrix<double, kTerms, 1> coeff = Eigen::Matrix<double, kTerms, 1>::Zero();
  for (int it = 0; it < kIterations; ++it) {
    Eigen::Matrix<double, kTerms, kTerms> A = Eigen::Matrix<double, kTerms, kTerms>::Zero();
    Eigen::Matrix<double, kTerms, 1> b = Eigen::Matrix<double, kTerms, 1>::Zero();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      A.noalias() += weight[i] * terms[i] * terms[i].transpose();
      b += weight[i] * samples[i].signed_px * terms[i];
    }
    // A tiny ridge keeps matches from one image region (a degenerate design) solvable.
    A.diagonal().array() += 1e-9 * (A.trace() / kTerms + 1.0);
    coeff = A.ldlt().solve(b);
    for (std::size_t i = 0; i < samples.size(); ++i)
      abs_residual[i] = std::abs(samples[i].signed_px - coeff.dot(terms[i]));
    const double scale = 1.4826 * median(abs_residual);
    if (!(scale > 0.0)) break;  // an exact fit: every weight 1 is already right
    const bool huber = it < kHuberIterations;
    const double k = (huber ? kHuber : kTukey) * scale;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double r = abs_residual[i];
      if (huber) {
        weight[i] = r <= k ? 1.0 : k / r;
      } else {
        const double u = r / k;
        weight[i] = u < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
      }
    }
  }
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double f = coeff.dot(terms[i]);
    sum_sq += f * f;
    abs_residual[i] = std::abs(samples[i].signed_px - f);
  }
  out.fitted = true;
  out.field_rms_px = std::sqrt(sum_sq / static_cast<double>(samples.size()));
  out.per_match_median_px = median(abs_residual);
  return out;
}

}  // namespace dsvio::frontend
