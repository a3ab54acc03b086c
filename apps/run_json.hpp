// `dsvio run --json`: the run's statistics as one JSON document (inputs, configuration, timing,
// memory, frames per mode and skipped, resets with their hand-over, the estimator's counters, the
// calibration block and the ATE when the dataset has ground truth).
#pragma once

#include "io/stereo_sequence.hpp"
#include "pipeline/odometry_config.hpp"
#include "run_report.hpp"

namespace dsvio::app {

// Fills r->json from the options, the configuration used, the input and the run's results.
void buildRunJson(const RunOptions& o, const pipeline::OdometryConfig& config,
                  const io::StereoSequence& dataset, RunResult* r);

}  // namespace dsvio::app
