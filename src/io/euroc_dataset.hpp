// A EuRoC ASL dataset folder (`mav0/cam0`, `cam1`, `imu0`, ground truth in
// `state_groundtruth_estimate0`, else `mocap0` or `vicon0`), read as the pipeline needs it.
//
// open() reads every CSV and the calibration, pairs left and right images by identical timestamp
// and checks that every listed image file exists (stat only). Images themselves are decoded
// lazily, one stereo pair at a time, by loadStereo(). Problems that do not stop a run (frames in
// only one camera, no ground truth) are collected in warnings().
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/types.hpp"
#include "io/calibration_yaml.hpp"
#include "io/image_file.hpp"
#include "io/stereo_sequence.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::io {

struct StereoFrame {
  TimeNs t_ns = 0;
  std::filesystem::path left;   // cam0 image file
  std::filesystem::path right;  // cam1 image file
};

// File names in one string (a long sequence lists tens of thousands).
class FileNames {
 public:
  void add(const std::string& name) {
    chars_ += name;
    end_.push_back(chars_.size());
  }
  std::string operator[](std::size_t i) const {
    const std::size_t begin = i == 0 ? 0 : end_[i - 1];
    return chars_.substr(begin, end_[i] - begin);
  }

 private:
  std::string chars_;
  std::vector<std::size_t> end_;
};

struct EurocOpenOptions {
  CalibrationFiles calibration;  // a Kalibr camchain here overrides the sensor.yaml files
  // For running on damaged logs (`dsvio run`): IMU rows that are not finite or not increasing are
  // kept for the odometry to skip and count, an incomplete last CSV row is left out, and a listed
  // image file that is missing stays in frames() (loadStereo then fails on it). Each is a warning.
  bool lenient = false;
  // For long runs: the IMU and ground-truth CSVs are checked whole at open() (the same errors and
  // warnings) but not held; imu() and groundTruth() stay empty, openImu() reads the IMU file again
  // as it is pulled and groundTruthPoses() picks the poses it needs from the file. Memory is then
  // flat in the sequence's length. The image list is then held compactly (frames() stays empty).
  bool stream = false;
};

class EurocDataset : public StereoSequence {
 public:
  // `dir` is the folder holding `mav0/`, or `mav0/` itself.
  static Expected<EurocDataset> open(const std::filesystem::path& dir);
  static Expected<EurocDataset> open(const std::filesystem::path& dir,
                                     const EurocOpenOptions& options);

  const std::filesystem::path& mav0Dir() const { return mav0_; }
  // Stereo pairs in time order (frames present in both cameras); empty when opened for streaming
  // (then size(), frameTime() and loadStereo() use a compact index).
  const std::vector<StereoFrame>& frames() const { return frames_; }
  std::size_t size() const override { return frame_t_ns_.size(); }
  TimeNs frameTime(std::size_t index) const override { return frame_t_ns_[index]; }
  std::string sourceName() const override { return mav0_.parent_path().string(); }
  std::size_t cam0Count() const { return cam0_count_; }  // rows of cam0/data.csv
  std::size_t cam1Count() const { return cam1_count_; }
  std::size_t cam0OnlyCount() const { return cam0_only_; }  // left out of frames()
  std::size_t cam1OnlyCount() const { return cam1_only_; }

  const std::vector<ImuSample>& imu() const override { return imu_; }
  // Empty when the dataset has none (then warnings() says so).
  const std::vector<GroundTruthState>& groundTruth() const override { return ground_truth_; }
  Expected<std::unique_ptr<ImuStream>> openImu() const override;
  bool hasGroundTruth() const override { return ground_truth_rows_ > 0; }
  std::size_t groundTruthRows() const override { return ground_truth_rows_; }
  Expected<std::vector<StampedPose>> groundTruthPoses(
      const std::vector<TimeNs>& stamps) const override;
  GroundTruthForm groundTruthForm() const { return ground_truth_form_; }
  const std::filesystem::path& groundTruthFile() const { return ground_truth_file_; }

  const StereoRigCalibration& calibration() const override { return calibration_; }
  const std::string& calibrationSource() const override { return calibration_source_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Decodes pair `index` as 8-bit grayscale. Errors name the file: missing, corrupt, or a size
  // that differs from the calibration's resolution.
  Expected<StereoImages> loadStereo(std::size_t index) const override;

 private:
  EurocDataset() = default;
  Status openImuFile(const std::filesystem::path& csv);
  Status openGroundTruthFile(const std::filesystem::path& csv, const char* source);

  std::filesystem::path mav0_;
  std::vector<StereoFrame> frames_;
  std::vector<TimeNs> frame_t_ns_;
  FileNames frame_names_[2];  // cam0, cam1 file names when streaming (frames_ is empty)
  std::size_t cam0_count_ = 0, cam1_count_ = 0, cam0_only_ = 0, cam1_only_ = 0;
  std::vector<ImuSample> imu_;
  std::vector<GroundTruthState> ground_truth_;
  bool stream_ = false, lenient_ = false;
  std::size_t ground_truth_rows_ = 0;
  std::optional<Eigen::Isometry3d> T_StoB_;  // applied to pose-only ground truth (motion capture)
  GroundTruthForm ground_truth_form_ = GroundTruthForm::kNone;
  std::filesystem::path ground_truth_file_;
  StereoRigCalibration calibration_;
  std::string calibration_source_;
  std::vector<std::string> warnings_;
};

}  // namespace dsvio::io
