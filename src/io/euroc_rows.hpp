// Row-at-a-time readers of EuRoC's IMU and ground-truth CSVs, so that a long sequence is never
// held whole (30 min at 200 Hz: 360k rows of each). readEurocImu and readEurocGroundTruth
// (trajectory_io.hpp) are these readers run to the end; a run streams the IMU through ImuStream.
// Errors name the file and line, as the whole-file readers' do.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"
#include "io/csv.hpp"
#include "io/imu_stream.hpp"

namespace dsvio::io {

// imu0/data.csv, with readEurocImu's strict and lenient rules (trajectory_io.hpp): lenient keeps
// non-finite and non-increasing rows (counted) and leaves out an incomplete last row (a warning).
class EurocImuReader : public ImuStream {
 public:
  static Expected<std::unique_ptr<EurocImuReader>> open(const std::filesystem::path& csv,
                                                        bool lenient);
  Status next(ImuSample* sample, bool* done) override;
  // After the end: what lenient reading kept or left out (empty when nothing).
  const std::vector<std::string>& warnings() const { return warnings_; }
  std::size_t count() const { return count_; }
  const CsvTable& table() const { return reader_.table(); }

 private:
  explicit EurocImuReader(CsvReader reader, bool lenient)
      : reader_(std::move(reader)), lenient_(lenient) {}
  Status finish(bool* done);

  CsvReader reader_;
  bool lenient_ = false;
  bool ended_ = false;
  std::size_t count_ = 0, row_index_ = 0, kept_not_finite_ = 0, kept_not_increasing_ = 0;
  TimeNs last_ns_ = 0;
  std::vector<std::string> warnings_;
};

// EuRoC ground truth, 8 or 17 columns (the first row decides; optionals filled by 17).
class EurocGroundTruthReader {
 public:
  static Expected<EurocGroundTruthReader> open(const std::filesystem::path& csv);
  Status next(GroundTruthState* state, bool* done);
  std::size_t count() const { return count_; }

 private:
  explicit EurocGroundTruthReader(CsvReader reader) : reader_(std::move(reader)) {}

  CsvReader reader_;
  std::size_t columns_ = 0, count_ = 0;
  TimeNs last_ns_ = 0;
};

}  // namespace dsvio::io
