// Test helper: runs pipeline::Odometry over a EuRoC ASL folder the way `dsvio run` does (IMU and
// frames merged in time order) and collects the poses, so the pipeline tests need no CLI.
#pragma once

#include <filesystem>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "io/euroc_dataset.hpp"
#include "pipeline/odometry.hpp"

namespace dsvio::pipeline::test {

struct DatasetRun {
  std::vector<StampedPose> poses;         // initialized outputs
  std::vector<OdometryOutput> outputs;    // every output
  std::vector<StampedPose> ground_truth;  // the dataset's, as poses
  OdometryStats stats;
  estimator::EstimatorStats estimator;
};

Expected<DatasetRun> runOnDataset(const std::filesystem::path& dir, const OdometryConfig& config);

}  // namespace dsvio::pipeline::test
