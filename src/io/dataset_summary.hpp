// What a EuRoC dataset holds and what is wrong with it, for `dsvio info` and for sanity checks
// before a run: frame/IMU/ground-truth counts, rates and spans, a calibration digest, and a list
// of problems (IMU not covering the images, IMU gaps, dropped or unpaired frames, ground truth
// missing or not covering the frames, unreadable first images, ...).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/time.hpp"
#include "core/types.hpp"
#include "io/euroc_dataset.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::io {

struct StreamSummary {
  std::size_t count = 0;
  TimeNs start_ns = 0, end_ns = 0;
  double span_s = 0;   // end - start
  double rate_hz = 0;  // (count - 1) / span
  double median_period_s = 0;
  double max_gap_s = 0;      // largest time between consecutive entries
  TimeNs max_gap_at_ns = 0;  // time of the entry that follows the largest gap
};

struct CameraSummary {
  std::string model = "pinhole";  // "pinhole", "omni", "ds", "eucm"
  std::string distortion;         // "radtan", "equidistant", "fov", "none"
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> model_params;  // omni: xi; ds: xi alpha; eucm: alpha beta; pinhole: none
  std::vector<double> coeffs;        // 4 (zeros for none), fov: 1
};

struct DatasetSummary {
  std::string mav0_dir;
  // Images
  StreamSummary stereo;  // paired frames
  std::size_t cam0_frames = 0, cam1_frames = 0;
  std::size_t dropped_frames = 0;  // stereo gaps longer than 1.5 median periods, in frames
  // IMU
  StreamSummary imu;
  std::size_t imu_gaps = 0;  // gaps longer than 3 median sample periods
  bool imu_covers_frames = false;
  // Ground truth
  StreamSummary ground_truth;
  GroundTruthForm ground_truth_form = GroundTruthForm::kNone;
  std::string ground_truth_file;
  bool ground_truth_covers_frames = false;
  // Calibration
  std::string calibration_source;
  CameraSummary cam0, cam1;
  double baseline_m = 0;
  ImuNoise imu_noise;
  double imu_rate_calibrated_hz = 0;
  double timeshift_cam_imu_s = 0;
  // Everything found wrong (the dataset's warnings first, then the checks here).
  std::vector<std::string> problems;
};

// Tolerance for "covers": ground truth may start or end up to this much inside the frame span
// (the 5 ms association tolerance of eval); the IMU up to one sample period.
constexpr double kGroundTruthCoverTolerance_s = 0.005;

// `check_first_pair` decodes the first stereo pair to check that it reads and has the
// calibrated size (cheap, one pair).
DatasetSummary summarizeDataset(const EurocDataset& dataset, bool check_first_pair = true);

// Summary statistics of a time-ordered list of timestamps.
StreamSummary summarizeStream(const std::vector<TimeNs>& t_ns);

}  // namespace dsvio::io
