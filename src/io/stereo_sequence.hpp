// A recorded stereo-inertial sequence as the odometry consumes it, whatever it is stored in (an
// EuRoC ASL folder, a ROS bag): the rig calibration, every IMU sample, the stereo frames' times
// (camera clock, increasing) with their images decoded on demand, and ground truth when present.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "io/imu_stream.hpp"

namespace dsvio::io {

class StereoSequence {
 public:
  virtual ~StereoSequence() = default;

  // Where the data comes from (a folder or file), for messages and reports.
  virtual std::string sourceName() const = 0;
  virtual const StereoRigCalibration& calibration() const = 0;
  virtual const std::string& calibrationSource() const = 0;

  virtual std::size_t size() const = 0;  // stereo frames
  virtual TimeNs frameTime(std::size_t index) const = 0;
  // Decodes frame `index` as 8-bit grayscale; errors name the file (or topic) and the problem.
  virtual Expected<StereoImages> loadStereo(std::size_t index) const = 0;

  virtual const std::vector<ImuSample>& imu() const = 0;
  // Empty when the sequence has none.
  virtual const std::vector<GroundTruthState>& groundTruth() const = 0;

  // What a run reads, without holding a long sequence (a sequence opened for streaming keeps
  // imu() and groundTruth() empty and overrides these; the defaults use the two above).
  // Every IMU sample in order, read as it is pulled.
  virtual Expected<std::unique_ptr<ImuStream>> openImu() const {
    return std::unique_ptr<ImuStream>(std::make_unique<VectorImuStream>(imu()));
  }
  virtual bool hasGroundTruth() const { return !groundTruth().empty(); }
  virtual std::size_t groundTruthRows() const { return groundTruth().size(); }
  // The ground-truth poses that the association of increasing `stamps` with ground truth uses
  // (eval/associate.hpp: for each stamp the first pose at or after it and the one before, and the
  // first and last poses); associating with them gives what associating with all of them does.
  // The default returns all of them.
  virtual Expected<std::vector<StampedPose>> groundTruthPoses(
      const std::vector<TimeNs>& stamps) const {
    (void)stamps;
    return allGroundTruthPoses();
  }
  // Every held ground-truth row as a pose of I in G.
  std::vector<StampedPose> allGroundTruthPoses() const {
    std::vector<StampedPose> poses;
    poses.reserve(groundTruth().size());
    for (const GroundTruthState& g : groundTruth()) poses.push_back({g.t_ns, g.pose});
    return poses;
  }
};

}  // namespace dsvio::io
