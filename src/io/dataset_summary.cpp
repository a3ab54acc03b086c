#include "io/dataset_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dsvio::io {
namespace {

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

CameraSummary summarizeCamera(const CameraIntrinsics& K) {
  CameraSummary c;
  c.model = toString(K.projection);
  c.distortion = toString(K.distortion);
  c.width = K.width, c.height = K.height;
  c.fx = K.fx, c.fy = K.fy, c.cx = K.cx, c.cy = K.cy;
  int n = 0;
  const auto values = kalibrIntrinsics(K, &n);
  c.model_params.assign(values.begin(), values.begin() + (n - 4));
  c.coeffs.assign(K.coeffs.begin(),
                  K.coeffs.begin() + (K.distortion == DistortionModel::kFov ? 1 : 4));
  return c;
}

template <typename T>
std::vector<TimeNs> stamps(const std::vector<T>& items) {
  std::vector<TimeNs> t;
  t.reserve(items.size());
  for (const T& x : items) t.push_back(x.t_ns);
  return t;
}

// Number of consecutive intervals longer than factor * median period, and the frames they miss.
std::pair<std::size_t, std::size_t> countGaps(const std::vector<TimeNs>& t, double period_s,
                                              double factor) {
  std::size_t gaps = 0, missing = 0;
  if (period_s <= 0) return {0, 0};
  for (size_t i = 1; i < t.size(); ++i) {
    const double dt_s = nsToSec(t[i] - t[i - 1]);
    if (dt_s > factor * period_s) {
      ++gaps;
      missing += static_cast<std::size_t>(std::lround(dt_s / period_s)) - 1;
    }
  }
  return {gaps, missing};
}

void checkCoverage(const StreamSummary& s, const StreamSummary& frames, double tolerance_s,
                   const std::string& what, bool* covers, std::vector<std::string>* problems) {
  const double late_s = nsToSec(s.start_ns - frames.start_ns);
  const double early_s = nsToSec(frames.end_ns - s.end_ns);
  *covers = late_s <= tolerance_s && early_s <= tolerance_s;
  if (late_s > tolerance_s) {
    problems->push_back(what + " starts " + fmt("%.3f", late_s) + " s after the first image");
  }
  if (early_s > tolerance_s) {
    problems->push_back(what + " ends " + fmt("%.3f", early_s) + " s before the last image");
  }
}

}  // namespace

StreamSummary summarizeStream(const std::vector<TimeNs>& t) {
  StreamSummary s;
  s.count = t.size();
  if (t.empty()) return s;
  s.start_ns = t.front();
  s.end_ns = t.back();
  s.span_s = nsToSec(s.end_ns - s.start_ns);
  if (t.size() < 2) return s;
  s.rate_hz = s.span_s > 0 ? static_cast<double>(t.size() - 1) / s.span_s : 0.0;
  std::vector<TimeNs> dt(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) {
    dt[i - 1] = t[i] - t[i - 1];
    if (nsToSec(dt[i - 1]) > s.max_gap_s) {
      s.max_gap_s = nsToSec(dt[i - 1]);
      s.max_gap_at_ns = t[i];
    }
  }
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  s.median_period_s = nsToSec(dt[dt.size() / 2]);
  return s;
}

DatasetSummary summarizeDataset(const EurocDataset& ds, bool check_first_pair) {
  DatasetSummary s;
  s.mav0_dir = ds.mav0Dir().string();
  s.problems = ds.warnings();

  const std::vector<TimeNs> frame_t = stamps(ds.frames());
  s.stereo = summarizeStream(frame_t);
  s.cam0_frames = ds.cam0Count();
  s.cam1_frames = ds.cam1Count();
  const auto [frame_gaps, dropped] = countGaps(frame_t, s.stereo.median_period_s, 1.5);
  s.dropped_frames = dropped;
  if (frame_gaps > 0) {
    s.problems.push_back(std::to_string(dropped) + " stereo frame(s) missing in " +
                         std::to_string(frame_gaps) + " gap(s) (largest " +
                         fmt("%.3f", s.stereo.max_gap_s) +
                         " s, before t=" + std::to_string(s.stereo.max_gap_at_ns) + " ns)");
  }

  const std::vector<TimeNs> imu_t = stamps(ds.imu());
  s.imu = summarizeStream(imu_t);
  s.imu_gaps = countGaps(imu_t, s.imu.median_period_s, 3.0).first;
  if (s.imu_gaps > 0) {
    s.problems.push_back(std::to_string(s.imu_gaps) +
                         " IMU gap(s) longer than 3 sample periods (largest " +
                         fmt("%.4f", s.imu.max_gap_s) +
                         " s, before t=" + std::to_string(s.imu.max_gap_at_ns) + " ns)");
  }
  checkCoverage(s.imu, s.stereo, s.imu.median_period_s, "IMU", &s.imu_covers_frames, &s.problems);

  const StereoRigCalibration& rig = ds.calibration();
  s.imu_rate_calibrated_hz = rig.imu_rate_hz;
  if (s.imu.rate_hz > 0 && std::fabs(s.imu.rate_hz / rig.imu_rate_hz - 1.0) > 0.05) {
    s.problems.push_back("IMU data rate " + fmt("%.1f", s.imu.rate_hz) +
                         " Hz differs from the calibrated " + fmt("%.1f", rig.imu_rate_hz) + " Hz");
  }

  s.ground_truth = summarizeStream(stamps(ds.groundTruth()));
  s.ground_truth_form = ds.groundTruthForm();
  s.ground_truth_file = ds.groundTruthFile().string();
  if (!ds.groundTruth().empty()) {
    checkCoverage(s.ground_truth, s.stereo, kGroundTruthCoverTolerance_s, "ground truth",
                  &s.ground_truth_covers_frames, &s.problems);
  }

  s.calibration_source = ds.calibrationSource();
  s.cam0 = summarizeCamera(rig.cam0);
  s.cam1 = summarizeCamera(rig.cam1);
  s.baseline_m = rig.T_C0toC1().translation().norm();
  s.imu_noise = rig.imu_noise;
  s.timeshift_cam_imu_s = nsToSec(rig.timeshift_cam_imu_ns);

  if (check_first_pair && ds.size() > 0) {
    auto pair = ds.loadStereo(0);
    if (!pair) s.problems.push_back("first stereo pair: " + pair.message());
  }
  return s;
}

}  // namespace dsvio::io
