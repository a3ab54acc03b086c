// Trajectory and IMU files at the boundary of dsvio.
//
// TUM: one pose per line, `timestamp tx ty tz qx qy qz qw`, seconds, space separated, `#`
// comments; the pose is the IMU/body frame I in the world G (p_IinG, Hamilton q_ItoG). Columns
// after the 8th are ignored on reading. EuRoC CSV: integer ns, comma separated; ground truth in the
// 17-column form (t, p, q wxyz, v, b_w, b_a) or the 8-column pose-only form (t, p, q wxyz); IMU as
// t, w xyz [rad/s], a xyz [m/s²]. Readers require strictly increasing, finite rows and report the
// first bad one as "FILE:LINE: ...".
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::io {

Expected<std::vector<StampedPose>> readTum(const std::filesystem::path& path);

// Full precision (9-decimal seconds, %.9f position, %.12f quaternion); written to
// "<path>.tmp" and renamed, so a failed write never leaves a file that looks complete.
Status writeTum(const std::filesystem::path& path, const std::vector<StampedPose>& poses);

// Streaming TUM writer for long runs: each append is flushed, so a killed run keeps every pose
// written so far. Not copyable; closes on destruction.
class TumWriter {
 public:
  TumWriter() = default;
  ~TumWriter();
  TumWriter(TumWriter&& other) noexcept;
  TumWriter& operator=(TumWriter&& other) noexcept;
  TumWriter(const TumWriter&) = delete;
  TumWriter& operator=(const TumWriter&) = delete;

  static Expected<TumWriter> open(const std::filesystem::path& path);
  // Atomic variant for high-rate streams: buffered writes into "<path>.tmp", renamed to path by
  // close(); destroyed without close() (a failed run) it removes the temporary file, so a
  // half-written file never looks complete.
  static Expected<TumWriter> openAtomic(const std::filesystem::path& path);
  Status append(const StampedPose& pose);
  Status close();
  bool isOpen() const { return file_ != nullptr; }

 private:
  std::FILE* file_ = nullptr;
  std::string where_;
  std::filesystem::path final_path_;  // atomic: renamed to this on close; empty: streaming
};

// One TUM line without the newline (shared by writeTum and TumWriter).
std::string formatTumLine(const StampedPose& pose);

enum class GroundTruthForm { kNone, kPoseOnly, kFull };  // none / 8 columns / 17 columns
std::string toString(GroundTruthForm form);              // "none", "pose-only", "17-column"

// EuRoC ground truth, 8 or 17 columns (one form per file); optionals filled by the 17-column form.
Expected<std::vector<GroundTruthState>> readEurocGroundTruth(const std::filesystem::path& csv);

// EuRoC CSV (comma separated, ns) or TUM (space separated, s), detected from the first data line.
Expected<std::vector<StampedPose>> readTrajectory(const std::filesystem::path& path);

// EuRoC imu0/data.csv. Strict (default): any bad row fails the read. Lenient (for running on
// damaged logs): rows with non-finite values or a time not after the previous row are kept, for
// the pipeline to refuse and count, and an incomplete last row (a truncated file) is dropped; one
// warning each is appended to `warnings`.
Expected<std::vector<ImuSample>> readEurocImu(const std::filesystem::path& csv,
                                              bool lenient = false,
                                              std::vector<std::string>* warnings = nullptr);

}  // namespace dsvio::io
