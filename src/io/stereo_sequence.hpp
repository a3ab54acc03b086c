// A recorded stereo-inertial sequence as the odometry consumes it, whatever it is stored in (an
// EuRoC ASL folder, a ROS bag): the rig calibration, every IMU sample, the stereo frames' times
// (camera clock, increasing) with their images decoded on demand, and ground truth when present.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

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
};

}  // namespace dsvio::io
