// Replay of a real EuRoC ASL recording (`dsvio sim --replay DIR`): the rendered rig flies DIR's
// ground truth, the IMU is DIR's real one, images come at DIR's real camera stamps. DIR needs
// mav0/imu0/data.csv, a ground truth (state_groundtruth_estimate0, else mocap0 or vicon0) in the
// 8- or 17-column form, mav0/cam0|cam1/data.csv (image files need not exist) and the EuRoC
// sensor.yaml files.
//
// What is copied, and how: the IMU rows and ground-truth rows whose stamps lie in the window are
// copied byte for byte (line ends included), the camera stamps in the window are rendered and
// listed as they are (gaps kept; each camera at its own stamps), and the calibration written is
// DIR's. The window is [GT start + start, + duration) inside the ground truth's span (the whole
// span without a duration). Only the rendered poses come from a fit: the SE(3) spline of
// trajectory.hpp through the ground-truth poses, knots kReplayKnotSpacingS apart (its deviation
// from the samples is measured and recorded in simulation.txt).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"
#include "core/types.hpp"
#include "sim/sequence_plan.hpp"
#include "sim/trajectory.hpp"

namespace dsvio::sim {

// Knots of the replay fit: the largest spacing that keeps the fit within 1 mm and 0.05 deg of
// every ground-truth sample of the whole V2_01_easy and V1_03_difficult sequences, with margin
// (the fit's deviation against the spacing: docs/simulator.md). The residual keeps falling with
// the spacing (EuRoC's 17-column ground truth is a smoothed estimate, not raw mocap), so what
// limits it is the motion, not noise; 15 ms still averages three samples per knot, so a single
// bad sample is not followed. (The MH_01 clip's re-published ground truth has 5-6 mm one-sample
// steps, which the fit does not follow.)
constexpr double kReplayKnotSpacingS = 0.015;

// A text table of the recording kept as bytes: the lines before the first data row, and each
// data row with its own line end, so that copies are byte-identical.
struct RawTable {
  std::filesystem::path file;
  std::string header;
  std::vector<TimeNs> t_ns;  // first field of each data row
  std::vector<std::string> rows;

  // Header plus the rows with begin <= t <= end (a last row without a line end gets one).
  std::string slice(TimeNs begin_ns, TimeNs end_ns, std::size_t* rows_out) const;
};

struct ReplaySource {
  std::filesystem::path mav0;
  StereoRigCalibration rig;  // DIR's sensor.yaml files
  double camera_rate_hz = 20.0;
  RawTable imu, truth;
  std::vector<StampedPose> truth_poses;  // parsed truth rows (same order as truth.rows)
  bool truth_full = false;               // 17 columns (velocity and biases)
  std::vector<TimeNs> camera_t_ns[2];    // cam0 / cam1 stamps, increasing
};

// Reads and checks DIR (the folder holding mav0/, or mav0/ itself). Errors (one line, naming the
// file): a missing IMU, ground-truth or camera table, a malformed row, or spans that do not
// overlap (no IMU row or no camera stamp inside the ground truth's span).
Expected<ReplaySource> readReplaySource(const std::filesystem::path& dir);

// Deviation of a fitted trajectory from ground-truth samples in [begin, end].
struct FitDeviation {
  std::size_t samples = 0;
  double rms_position_m = 0.0, max_position_m = 0.0;
  double rms_rotation_deg = 0.0, max_rotation_deg = 0.0;
};
FitDeviation fitDeviation(const Trajectory& traj, const std::vector<StampedPose>& samples,
                          TimeNs begin_ns, TimeNs end_ns);

struct ReplayOptions {
  double start_s = 0.0;     // after the first ground-truth sample
  double duration_s = 0.0;  // 0: to the end of the ground truth
  double knot_spacing_s = kReplayKnotSpacingS;
  TimeNs render_shift_ns = 0;  // images at stamp t show the pose at t + shift (kept inside the fit)
};

// The plan simulate() renders: fit, frames, verbatim IMU and ground-truth bytes, notes.
Expected<SequencePlan> planReplay(const ReplaySource& source, const ReplayOptions& options);

}  // namespace dsvio::sim
