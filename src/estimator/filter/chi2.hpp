// Chi-squared quantiles for Mahalanobis gating, computed here (no table copied from elsewhere):
// the CDF is the regularized lower incomplete gamma P(k/2, x/2) (series below a+1, Lentz continued
// fraction above), inverted by safeguarded Newton iterations inside a bracket.
#pragma once

#include <vector>

namespace dsvio::estimator {

// P(a, x) = γ(a, x) / Γ(a), a > 0, x >= 0.
double regularizedLowerGamma(double a, double x);
// CDF of χ²(dof) at x.
double chi2Cdf(double x, int dof);
// x with chi2Cdf(x, dof) = p, for 0 < p < 1 and dof >= 1 (relative accuracy ~1e-12).
double chi2Quantile(double p, int dof);

// Quantiles for one probability, cached per degree of freedom (owned by one estimator; no global
// state).
class Chi2Table {
 public:
  explicit Chi2Table(double p = 0.95) : p_(p) {}
  double probability() const { return p_; }
  double quantile(int dof);

 private:
  double p_;
  std::vector<double> cache_;  // index dof, 0 = not computed
};

}  // namespace dsvio::estimator
