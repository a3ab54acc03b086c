// Internal to the fault filter (faults_filter.cpp): the dataset's CSV rows as text, the files to
// delete or replace, and writing the faulted copy through OUT.partial.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"
#include "faults/faults_filter.hpp"
#include "faults/faults_spec.hpp"
#include "io/euroc_dataset.hpp"

namespace dsvio::faults {

struct CamRowText {
  TimeNs t_ns = 0;     // as it will be written (jitter moves it)
  TimeNs orig_ns = 0;  // as read; faults select frames by it
  std::string file;    // name in camN/data/
  bool removed = false;
};

struct ImuRowText {
  TimeNs t_ns = 0;
  std::vector<std::string> fields;  // as read (untouched rows keep their text)
  bool non_finite = false;
};

struct CsvTruncation {
  std::string which;  // imu, cam0, cam1
  TimeNs at_ns = 0;   // the row cut in the middle
};

class FaultWork {
 public:
  static Expected<FaultWork> load(const io::EurocDataset& dataset, std::uint64_t seed);

  CamRowText* row(int cam, TimeNs orig_ns);
  const CamRowText* row(int cam, TimeNs orig_ns) const;
  void removeRow(int cam, CamRowText* r);         // row and file
  void deleteFile(int cam, const CamRowText& r);  // file only
  Status changePixels(int cam, const CamRowText& r, FaultKind kind, double brightness);
  Status damageBytes(int cam, const CamRowText& r, bool truncate);

  // What a reader of the written files sees (faults_filter.hpp).
  Expected<ExpectedCounts> count() const;
  Status write(const std::filesystem::path& input, const std::filesystem::path& output,
               bool overwrite, const std::string& notes) const;

  std::filesystem::path mav0;
  TimeNs t0 = 0;
  std::vector<TimeNs> frame_ns;  // input stereo frames
  std::vector<CamRowText> cam[2];
  std::string cam_header[2], imu_header;
  bool cam_changed[2] = {false, false};
  std::vector<ImuRowText> imu;
  bool imu_changed = false;
  std::optional<CsvTruncation> truncation;
  std::set<TimeNs> jittered, black, saturated, brightened;  // original frame stamps
  std::mt19937_64 rng;

 private:
  static std::filesystem::path imagePath(int cam, const CamRowText& r);  // relative to mav0
  Expected<std::vector<std::uint8_t>> currentBytes(const std::filesystem::path& rel) const;
  std::vector<std::string> csvLines(int which) const;  // 0,1 cams, 2 IMU; truncation applied

  std::map<TimeNs, std::size_t> index_[2];                                // orig_ns -> row
  std::map<std::filesystem::path, std::vector<std::uint8_t>> new_files_;  // relative to mav0
  std::set<std::filesystem::path> deleted_, damaged_;
};

}  // namespace dsvio::faults
