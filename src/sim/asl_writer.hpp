// Writes a simulated sequence as a EuRoC ASL folder that dsvio and other VIO tools read:
//
//   DIR/mav0/cam0|cam1/{data.csv, data/<t_ns>.png, sensor.yaml}
//   DIR/mav0/imu0/{data.csv, sensor.yaml}
//   DIR/mav0/state_groundtruth_estimate0/data.csv   (17 columns: p, q wxyz, v, b_w, b_a)
//   DIR/camchain-imucam.yaml, DIR/imu.yaml          (Kalibr)
//
// Everything goes into DIR.partial first and is renamed to DIR by finish(), so an interrupted or
// failed run never leaves a folder that looks complete (a writer destroyed unfinished removes its
// DIR.partial). PNGs are OpenCV's default encoding; text is formatted with fixed precision, so the
// same data always gives the same bytes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::sim {

class AslWriter {
 public:
  // Checks DIR (it must not exist unless `overwrite`) and creates DIR.partial with the mav0
  // layout, replacing a stale DIR.partial of an earlier interrupted run.
  static Expected<AslWriter> create(const std::filesystem::path& dir, bool overwrite);

  AslWriter(AslWriter&& other) noexcept;
  AslWriter& operator=(AslWriter&&) = delete;
  AslWriter(const AslWriter&) = delete;
  AslWriter& operator=(const AslWriter&) = delete;
  ~AslWriter();

  const std::filesystem::path& finalDir() const { return dir_; }
  const std::filesystem::path& partialDir() const { return partial_; }

  // Writes mav0/cam<camera>/data/<t_ns>.png and remembers the row for data.csv.
  Status writeImage(int camera, TimeNs t_ns, const ImageU8& image);

  // Replays: finish() writes these bytes as imu0/data.csv and the ground-truth data.csv instead
  // of formatting its `imu` and `truth` arguments (real rows copied byte for byte).
  void setVerbatimCsv(std::string imu_csv, std::string truth_csv);

  // Writes the CSV and YAML files, then renames DIR.partial to DIR (replacing an existing DIR
  // when created with `overwrite`). `notes` goes into DIR/simulation.txt (how it was made).
  Status finish(const StereoRigCalibration& rig, double camera_rate_hz,
                const std::vector<ImuSample>& imu, const std::vector<GroundTruthState>& truth,
                const std::string& notes);

 private:
  AslWriter() = default;

  std::filesystem::path dir_, partial_;
  bool overwrite_ = false;
  bool active_ = false;  // owns partial_ (removed on destruction unless finished)
  std::vector<TimeNs> stamps_[2];
  bool verbatim_ = false;
  std::string imu_csv_, truth_csv_;
};

}  // namespace dsvio::sim
