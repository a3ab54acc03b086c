#include "pipeline/sequence_feed.hpp"

#include <optional>

#include "core/log.hpp"
#include "io/stereo_prefetch.hpp"

namespace dsvio::pipeline {

Expected<FeedResult> feedSequence(const io::StereoSequence& dataset,
                                  const std::vector<OdometryRun*>& runs,
                                  const FeedProgress& progress, size_t prefetch_depth) {
  FeedResult f;
  Status write_status;
  const auto collect = [&] {
    for (OdometryRun* run : runs) {
      if (run->on_imu_pose) {
        for (const ImuRatePose& p : run->odometry.takeImuRatePoses()) {
          if (write_status) write_status = run->on_imu_pose(p);
        }
      }
      for (const OdometryOutput& out : run->odometry.takeOutputs()) {
        run->frontend_ms.push_back(out.frontend_ms);
        run->estimator_ms.push_back(out.estimator_ms);
        run->total_ms.push_back(out.frontend_ms + out.estimator_ms);
        run->frontend_cpu_ms.push_back(out.frontend_cpu_ms);
        run->estimator_cpu_ms.push_back(out.estimator_cpu_ms);
        run->total_cpu_ms.push_back(out.frontend_cpu_ms + out.estimator_cpu_ms);
        run->modes.push_back(out.mode);
        if (!out.initialized) continue;
        if (out.calib) run->calib_track.emplace_back(out.t_ns, *out.calib);
        const StampedPose pose{out.t_ns, out.pose};
        run->trajectory.push_back(pose);
        if (run->on_pose && write_status) write_status = run->on_pose(pose);
        if (run->on_output && write_status) write_status = run->on_output(out);
      }
    }
  };
  auto imu = dataset.openImu();  // streamed: a long sequence's IMU is not held
  if (!imu) return imu.error();
  ImuSample sample;
  bool imu_done = false;
  DSVIO_RETURN_IF_ERROR((*imu)->next(&sample, &imu_done));
  const auto push_imu_until = [&](std::optional<TimeNs> t_ns) -> Status {
    for (; !imu_done && (!t_ns || sample.t_ns <= *t_ns);) {
      for (OdometryRun* run : runs) (void)run->odometry.pushImu(sample);  // counted
      DSVIO_RETURN_IF_ERROR((*imu)->next(&sample, &imu_done));
    }
    return Status::ok();
  };
  const TimeNs shift = dataset.calibration().timeshift_cam_imu_ns;
  io::StereoPrefetcher prefetcher(dataset, prefetch_depth);
  for (size_t k = 0; k < dataset.size(); ++k) {
    DSVIO_RETURN_IF_ERROR(push_imu_until(dataset.frameTime(k) + shift));
    io::PrefetchedFrame frame = prefetcher.take();
    f.decode_ms.push_back(frame.decode_ms);
    f.wait_ms.push_back(frame.wait_ms);
    auto& images = frame.images;
    if (!images) {
      ++f.decode_failures;
      logger()->warn("{}: skipped", images.message());
    } else {
      for (size_t i = 0; i + 1 < runs.size(); ++i) (void)runs[i]->odometry.pushFrame(*images);
      if (!runs.empty()) (void)runs.back()->odometry.pushFrame(std::move(*images));
    }
    collect();
    if (!write_status) return write_status.error();
    if (progress) progress(k + 1, dataset.size());
  }
  DSVIO_RETURN_IF_ERROR(push_imu_until(std::nullopt));
  for (OdometryRun* run : runs) run->odometry.finish();
  collect();
  if (!write_status) return write_status.error();
  return f;
}

}  // namespace dsvio::pipeline
