// Internal to sim: what simulate() renders and writes, whoever planned it. The synthetic plan
// (simulate.cpp: trajectory or profile, synthetic IMU on an exact grid) and the replay plan
// (replay.hpp: a real recording's ground truth, IMU rows and camera stamps) both end here, so
// rendering, calibration errors and writing are one code path for both.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/time.hpp"
#include "core/types.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {

// One stereo instant to render: the camera stamp written, and which cameras have an image then.
struct FrameStamp {
  TimeNs t_ns = 0;
  bool camera[2] = {true, true};
};

struct SequencePlan {
  std::optional<Trajectory> traj;  // the motion the rig flies (always set by a planner)
  StereoRigCalibration rig;        // the nominal rig: the calibration that is written
  double camera_rate_hz = 20.0;
  std::vector<FrameStamp> frames;  // increasing stamps
  TimeNs t0_ns = 0;                // start of the sequence (first stamp)
  TimeNs t_end_ns = 0;             // end of the sequence (exclusive)
  // Synthetic sequences: rows to format. Replays: the bytes to copy verbatim (then the vectors
  // stay empty and the counts say how many rows the bytes hold).
  std::vector<ImuSample> imu;
  std::vector<GroundTruthState> truth;
  std::string imu_csv, truth_csv;
  std::size_t imu_rows = 0, truth_rows = 0;
  std::string notes;  // planner-specific lines for simulation.txt
};

}  // namespace dsvio::sim
