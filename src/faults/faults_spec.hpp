// Fault specifications for `dsvio corrupt`: a short text list of faults to inject into a EuRoC ASL
// dataset (dropped frames, IMU gaps and bad rows, dark or corrupt images, truncated files), parsed
// into FaultSpec values. The dataset filter (faults_filter.hpp) applies them.
//
// SPEC = FAULT[,FAULT...], FAULT = KIND@START[:DURATION][=VALUE]; START and DURATION are seconds
// from the first stereo frame (camera clock). Without DURATION a fault hits one item: the first
// frame or IMU row at or after START. With DURATION it hits every item in [START, START+DURATION)
// (imu_gap: the rows strictly inside (START, START+DURATION), so consecutive samples end up
// DURATION apart). faultSpecHelp() lists the kinds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace dsvio::faults {

enum class FaultKind {
  kDropFrames,    // stereo frames removed (both images, both CSV rows)
  kDropRight,     // right image removed (cam1 row and file); VALUE "file": file only, row kept
  kImuGap,        // IMU rows removed (DURATION required)
  kImuDuplicate,  // IMU rows written twice
  kImuSwap,       // adjacent IMU rows swapped (out of order), pairs from START
  kJitter,        // frame stamps moved by a uniform offset in [-VALUE, VALUE] ms (default 2)
  kNanImu,        // one value of the row (seeded column) set to nan
  kInfImu,        // one value of the row set to +inf or -inf
  kBlack,         // both images all 0 (lens cap)
  kSaturate,      // both images all 255 (light into the lens)
  kBrightness,    // both images scaled by VALUE (no DURATION: to the end)
  kTruncatePng,   // left PNG file cut to half its length
  kCorruptPng,    // left PNG file with 16 bytes of its middle replaced (seeded)
  kTruncateCsv,   // a CSV cut in the middle of the row at START; VALUE imu (default), cam0, cam1
};

struct FaultSpec {
  FaultKind kind = FaultKind::kDropFrames;
  double start_s = 0.0;
  std::optional<double> duration_s;  // none: one item
  std::string value;                 // as written after '=' (empty: the kind's default)
  std::string text;                  // the fault as written, for reports
};

// The kind's spec name ("drop_frames", ...).
std::string toString(FaultKind kind);

// Parses SPEC; errors name the fault and what is wrong ("fault 'imu_gap@3': imu_gap needs a
// DURATION (imu_gap@START:DURATION)"). An empty SPEC is an error.
Expected<std::vector<FaultSpec>> parseFaultSpec(const std::string& spec);

// The SPEC grammar and the kinds, for --help.
std::string faultSpecHelp();

}  // namespace dsvio::faults
