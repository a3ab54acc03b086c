#include "estimator/filter/chi2.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace dsvio::estimator {
namespace {

TEST(Chi2, QuantilesMatchTables) {
  // Standard χ² tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4), upper-tail 5 % points.
  struct Row {
    int dof;
    double x95;
  };
  for (const Row& r : {Row{1, 3.841}, Row{2, 5.991}, Row{3, 7.815}, Row{4, 9.488}, Row{5, 11.070},
                       Row{10, 18.307}, Row{20, 31.410}, Row{30, 43.773}, Row{100, 124.342}}) {
    EXPECT_NEAR(chi2Quantile(0.95, r.dof), r.x95, 1e-3) << "dof " << r.dof;
  }
  // Lower and two-sided points used by NEES bands.
  EXPECT_NEAR(chi2Quantile(0.05, 4), 0.711, 1e-3);
  EXPECT_NEAR(chi2Quantile(0.025, 30), 16.791, 1e-3);
  EXPECT_NEAR(chi2Quantile(0.975, 30), 46.979, 1e-3);
  EXPECT_NEAR(chi2Quantile(0.99, 1), 6.635, 1e-3);
  EXPECT_NEAR(chi2Quantile(0.95, 500), 553.127, 1e-2);
}

TEST(Chi2, ClosedFormsForSmallDof) {
  // dof 2: CDF = 1 - exp(-x/2); dof 1: CDF = erf(sqrt(x/2)).
  for (double x : {0.01, 0.5, 2.0, 7.0, 30.0}) {
    EXPECT_NEAR(chi2Cdf(x, 2), 1.0 - std::exp(-0.5 * x), 1e-13);
    EXPECT_NEAR(chi2Cdf(x, 1), std::erf(std::sqrt(0.5 * x)), 1e-13);
  }
  EXPECT_NEAR(chi2Quantile(0.95, 2), -2.0 * std::log(0.05), 1e-10);
}

TEST(Chi2, QuantileInvertsTheCdf) {
  for (int dof : {1, 3, 7, 37, 150, 400}) {
    for (double p : {0.01, 0.5, 0.95, 0.999}) {
      EXPECT_NEAR(chi2Cdf(chi2Quantile(p, dof), dof), p, 1e-11) << dof << " " << p;
    }
  }
}

TEST(Chi2, TableCachesAndRejectsBadInput) {
  Chi2Table t(0.95);
  EXPECT_NEAR(t.quantile(4), 9.488, 1e-3);
  EXPECT_NEAR(t.quantile(4), 9.488, 1e-3);
  EXPECT_NEAR(t.quantile(1), 3.841, 1e-3);
  EXPECT_TRUE(std::isnan(chi2Quantile(1.5, 3)));
  EXPECT_TRUE(std::isnan(chi2Quantile(0.5, 0)));
}

}  // namespace
}  // namespace dsvio::estimator
