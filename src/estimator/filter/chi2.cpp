#include "estimator/filter/chi2.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dsvio::estimator {
namespace {

constexpr double kEps = 1e-15;
constexpr int kMaxIter = 500;

// log of the common prefactor x^a e^-x / Γ(a).
double logPrefactor(double a, double x) { return a * std::log(x) - x - std::lgamma(a); }

double seriesP(double a, double x) {
  // γ(a,x)/Γ(a) = x^a e^-x / Γ(a+1) · Σ x^n / ((a+1)...(a+n)).
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxIter; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEps) break;
  }
  return sum * std::exp(logPrefactor(a, x));
}

double continuedFractionQ(double a, double x) {
  // Γ(a,x)/Γ(a) by the modified Lentz method on the standard continued fraction.
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxIter; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return std::exp(logPrefactor(a, x)) * h;
}

double chi2Pdf(double x, int dof) {
  const double k = 0.5 * dof;
  if (x <= 0) return 0.0;
  return std::exp((k - 1.0) * std::log(x) - 0.5 * x - k * std::log(2.0) - std::lgamma(k));
}

}  // namespace

double regularizedLowerGamma(double a, double x) {
  if (!(a > 0) || !(x >= 0)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return 0.0;
  if (x < a + 1.0) return seriesP(a, x);
  return 1.0 - continuedFractionQ(a, x);
}

double chi2Cdf(double x, int dof) {
  if (x <= 0) return 0.0;
  return regularizedLowerGamma(0.5 * dof, 0.5 * x);
}

double chi2Quantile(double p, int dof) {
  if (!(p > 0 && p < 1) || dof < 1) return std::numeric_limits<double>::quiet_NaN();
  // Bracket [lo, hi] with CDF(lo) <= p <= CDF(hi).
  double lo = 0.0;
  double hi = std::max(1.0, static_cast<double>(dof));
  while (chi2Cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
  }
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double f = chi2Cdf(x, dof) - p;
    if (f < 0) {
      lo = x;
    } else {
      hi = x;
    }
    const double pdf = chi2Pdf(x, dof);
    double next = pdf > 0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    if (std::abs(next - x) <= 1e-14 * std::max(1.0, x) || hi - lo <= 1e-14 * std::max(1.0, x)) {
      return next;
    }
    x = next;
  }
  return x;
}

double Chi2Table::quantile(int dof) {
  if (dof < 1) return 0.0;
  if (static_cast<int>(cache_.size()) <= dof) cache_.resize(dof + 1, 0.0);
  if (cache_[dof] == 0.0) cache_[dof] = chi2Quantile(p_, dof);
  return cache_[dof];
}

}  // namespace dsvio::estimator
