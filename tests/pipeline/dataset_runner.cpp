#include "dataset_runner.hpp"

namespace dsvio::pipeline::test {

Expected<DatasetRun> runOnDataset(const std::filesystem::path& dir, const OdometryConfig& config) {
  auto dataset = io::EurocDataset::open(dir);
  if (!dataset) return dataset.error();
  std::vector<GroundTruthState> gt;
  if (config.init == InitMode::kGroundTruth) gt = dataset->groundTruth();
  auto odo = Odometry::create(dataset->calibration(), config, gt);
  if (!odo) return odo.error();
  DatasetRun run;
  const auto collect = [&] {
    for (const OdometryOutput& o : odo->takeOutputs()) {
      run.outputs.push_back(o);
      if (o.initialized) run.poses.push_back({o.t_ns, o.pose});
    }
  };
  const auto& imu = dataset->imu();
  size_t next = 0;
  for (size_t k = 0; k < dataset->size(); ++k) {
    const TimeNs t = dataset->frames()[k].t_ns + dataset->calibration().timeshift_cam_imu_ns;
    for (; next < imu.size() && imu[next].t_ns <= t; ++next)
      DSVIO_RETURN_IF_ERROR(odo->pushImu(imu[next]));
    auto images = dataset->loadStereo(k);
    if (!images) return images.error();
    DSVIO_RETURN_IF_ERROR(odo->pushFrame(std::move(*images)));
    collect();
  }
  for (; next < imu.size(); ++next) DSVIO_RETURN_IF_ERROR(odo->pushImu(imu[next]));
  odo->finish();
  collect();
  run.stats = odo->stats();
  run.estimator = odo->estimatorStats();
  for (const auto& g : dataset->groundTruth()) run.ground_truth.push_back({g.t_ns, g.pose});
  return run;
}

}  // namespace dsvio::pipeline::test
