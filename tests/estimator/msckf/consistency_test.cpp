// Monte-Carlo consistency of the MSCKF on synthetic measurements with the true noise, started at
// the truth plus an error drawn from its small initial covariance: the average NEES (ANEES) of
// orientation and position over runs must lie inside the two-sided 95 % band χ²(3M)/M for M runs,
// and the trajectory error stays small.
// DSVIO_EST_MC_RUNS / DSVIO_EST_MC_SECONDS enlarge the experiment, DSVIO_EST_MC_COMPARE=1 adds the
// same runs without OC-EKF for comparison (defaults keep CTest short).
#include <gtest/gtest.h>

#include <cstdlib>

#include "estimator/filter/chi2.hpp"
#include "sim_runner.hpp"

namespace dsvio::estimator {
namespace {

struct McSummary {
  double anees_orientation = 0, anees_position = 0;      // averaged over runs and frames
  double in_band_orientation = 0, in_band_position = 0;  // fraction of frames with ANEES in band
  double mean_ate = 0, max_ate = 0;
};

McSummary monteCarlo(int runs, double seconds, bool oc, double band_lo, double band_hi) {
  McSummary s;
  std::vector<double> o_per_frame, p_per_frame;
  for (int i = 0; i < runs; ++i) {
    test::SimConfig sc;
    sc.duration_s = seconds;
    sc.seed = 100 + i;
    const test::SimData sim = test::simulate(sc);
    MsckfConfig cfg = test::configFor(sim);
    cfg.observability_constraint = oc;
    const test::RunResult r = test::runOnSim(sim, cfg, test::smallInitialCovariance(), 1000 + i);
    EXPECT_EQ(r.failed_frames, 0);
    o_per_frame.resize(r.errors.size(), 0.0);
    p_per_frame.resize(r.errors.size(), 0.0);
    for (size_t f = 0; f < r.errors.size(); ++f) {
      o_per_frame[f] += r.errors[f].neesOrientation() / runs;
      p_per_frame[f] += r.errors[f].neesPosition() / runs;
    }
    s.mean_ate += r.ate_rmse_m / runs;
    s.max_ate = std::max(s.max_ate, r.ate_rmse_m);
  }
  const double n = static_cast<double>(o_per_frame.size());
  for (size_t f = 0; f < o_per_frame.size(); ++f) {
    s.anees_orientation += o_per_frame[f] / n;
    s.anees_position += p_per_frame[f] / n;
    s.in_band_orientation += (o_per_frame[f] >= band_lo && o_per_frame[f] <= band_hi) / n;
    s.in_band_position += (p_per_frame[f] >= band_lo && p_per_frame[f] <= band_hi) / n;
  }
  return s;
}

TEST(MsckfConsistency, MonteCarloNeesInsideTheBand) {
  const int runs = test::envInt("DSVIO_EST_MC_RUNS", 12);
  const double seconds = test::envInt("DSVIO_EST_MC_SECONDS", 25);
  const bool compare = test::envInt("DSVIO_EST_MC_COMPARE", 0) != 0;
  // ANEES of a 3-dof error over M runs: χ²(3M)/M.
  const double lo = chi2Quantile(0.025, 3 * runs) / runs;
  const double hi = chi2Quantile(0.975, 3 * runs) / runs;
  for (bool oc : {true, false}) {
    if (!oc && !compare) continue;
    const McSummary s = monteCarlo(runs, seconds, oc, lo, hi);
    std::cout << (oc ? "OC-EKF" : "plain EKF") << ", " << runs << " runs x " << seconds
              << " s: ANEES orientation " << s.anees_orientation << " position " << s.anees_position
              << " (band " << lo << " .. " << hi << "), frames in band " << s.in_band_orientation
              << " / " << s.in_band_position << ", ATE mean " << s.mean_ate << " max " << s.max_ate
              << " m\n";
    if (!oc) continue;
    EXPECT_GT(s.anees_orientation, lo);
    EXPECT_LT(s.anees_orientation, hi);
    EXPECT_GT(s.anees_position, lo);
    EXPECT_LT(s.anees_position, hi);
    EXPECT_GT(s.in_band_orientation, 0.6);
    EXPECT_GT(s.in_band_position, 0.6);
    EXPECT_LT(s.mean_ate, 0.05);
    EXPECT_LT(s.max_ate, 0.1);
  }
}

}  // namespace
}  // namespace dsvio::estimator
