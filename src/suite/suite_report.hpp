// The suite's tables and JSON document:
//   - the ablation table: a row per configuration, a column per sequence (ATE se3 / posyaw / ms
//     per frame), with the mean over the simulated sequences and the comparison with the
//     baseline (how many simulated sequences are worse, the worst ratio);
//   - the paper's table: a row per sequence, a column per system (our configurations, then the
//     other systems given with --estimates), one ATE figure per cell;
//   - the details: a row per sequence and system with every figure of a Cell.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "suite/suite_run.hpp"

namespace dsvio::suite {

struct ConfigurationSummary {
  double mean_sim_se3 = kNaN;   // over the simulated columns (NaN unless every one has a value)
  int sim_columns = 0;          // simulated columns with a value
  int worse_than_baseline = 0;  // simulated columns with a larger se3 ATE than the baseline's
  double worst_ratio = kNaN;    // max over simulated columns of ATE / the baseline's
  double mean_ms = kNaN;
};

// One per configuration; the baseline is the first configuration flagged `baseline` (none: no
// comparison).
std::vector<ConfigurationSummary> summarize(const SuiteResult& result);

std::string ablationTable(const SuiteResult& result,
                          const std::vector<ConfigurationSummary>& summary);

enum class AteMetric { kSe3, kPosYaw };
std::string paperTable(const SuiteResult& result, AteMetric metric);

std::string detailsTable(const SuiteResult& result);

// Every figure: configurations with their summaries, estimate sources, and per sequence its
// kind, path, frames and a result per configuration and per estimate source.
nlohmann::ordered_json suiteJson(const SuiteResult& result,
                                 const std::vector<ConfigurationSummary>& summary);

}  // namespace dsvio::suite
