// Dataset filter for robustness tests: reads a EuRoC ASL folder (validated with io::EurocDataset)
// and writes a copy with faults injected (faults_spec.hpp), plus a report of exactly what was
// injected and what a reader of the copy should therefore count.
//
// The copy is made in OUT.partial and renamed to OUT when complete (the AslWriter convention), so
// a failed run never leaves a folder that looks finished. Files no fault touches are hard links to
// the input (a copy where linking fails); touched files are written anew, never through a link.
// Untouched CSV rows keep their bytes. Random choices (which IMU column turns nan, jitter offsets,
// corrupted bytes) come from std::mt19937_64(seed), drawn in fault order: same input, SPEC and
// seed give the same bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"
#include "faults/faults_spec.hpp"

namespace dsvio::faults {

struct CorruptOptions {
  std::filesystem::path input;   // folder holding mav0/ (or mav0/ itself)
  std::filesystem::path output;  // must not exist unless overwrite
  std::vector<FaultSpec> faults;
  std::uint64_t seed = 0;
  bool overwrite = false;
};

struct InjectedFault {
  FaultSpec spec;
  std::size_t count = 0;          // items hit
  std::string unit;               // "stereo frames", "IMU rows", "swapped pairs", ...
  std::vector<TimeNs> stamps_ns;  // original stamp of each item hit (file order)
};

// What a reader of the output sees, counted on the written files with the pipeline's rules (an
// IMU row is refused when not finite, else when not after the last accepted row).
struct ExpectedCounts {
  std::size_t stereo_frames = 0;        // timestamps listed in both cam CSVs (complete rows)
  std::size_t frames_removed = 0;       // input stereo frames no longer paired
  std::size_t cam0_only = 0;            // cam0 rows without a cam1 row of the same stamp
  std::size_t missing_image_files = 0;  // listed in a CSV, file absent
  std::size_t imu_rows = 0;             // complete rows in imu0/data.csv
  std::size_t imu_non_finite = 0;
  std::size_t imu_out_of_order = 0;    // duplicates and rows after a later one
  std::size_t frames_undecodable = 0;  // stereo frames with a truncated/corrupt PNG
  std::size_t frames_black = 0, frames_saturated = 0, frames_brightness = 0;
  std::size_t frames_jittered = 0;
  std::string truncated_csv;  // the file cut mid-row ("" if none), relative to mav0
};

struct CorruptionReport {
  std::filesystem::path input_mav0, output;
  TimeNs first_frame_ns = 0;  // START offsets are from this stamp
  std::size_t stereo_frames_in = 0, imu_rows_in = 0;
  std::vector<InjectedFault> faults;
  ExpectedCounts expected;
};

Expected<CorruptionReport> corruptDataset(const CorruptOptions& options);

}  // namespace dsvio::faults
