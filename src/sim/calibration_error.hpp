// The rig the images are rendered with against the calibration that is written. A real rig is
// never known exactly: after a careful Kalibr calibration the files still differ from the truth
// by a fraction of a pixel and a fraction of a millimetre. By default the simulator keeps the
// nominal rig (EuRoC's, or a replayed recording's) as the written calibration and renders with a
// true rig that differs from it by errors of that size, drawn from the seed:
//
//   intrinsics (each camera): fx, fy, cx, cy off by 0.04-0.1 px each (random sign); radtan
//     k1, k2 off by 0.5-2e-4 and p1, p2 by 0.5-2e-5 (up to ~0.2 px at the image corners);
//     in all ~0.15-0.3 px rms over the image between the true and the written model;
//   stereo (cam0 -> cam1): 0.008-0.018 deg about a random axis, 0.05-0.15 mm in a random direction;
//   camera-IMU (both cameras together, stereo unchanged): 0.05-0.1 deg, 0.5-1 mm (at cam0).
//
// These are the spreads Kalibr reports for a good camera/IMU calibration (reprojection error
// ~0.1-0.2 px, extrinsic std ~0.05 deg / ~1 mm) and the differences seen between independent
// calibrations of the EuRoC rig. The intrinsic and stereo ranges were narrowed twice from wider
// first choices, so that the median epipolar error of `dsvio track` on the replay of the real MH_01
// clip stays within 1.5x of the real images' (the steps and their figures: docs/simulator.md).
// Faults on demand replace or add to them: a camera-IMU error of a given size (`--extrinsic-error
// DEG,MM`, axis and direction from the seed) and a true camera-IMU time shift (`--timeshift-ms`,
// Kalibr's timeshift_cam_imu: t_imu = t_cam + shift) while the written calibration says 0. Errors
// are "written minus true"; `notes` records them all.
#pragma once

#include <cstdint>
#include <string>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "core/time.hpp"

namespace dsvio::sim {

struct CalibrationErrorConfig {
  bool kalibr_errors = true;  // false: exact calibration (`--clean`)
  // Camera-IMU error of exactly this size instead of the drawn one (when set).
  bool extrinsic_error_set = false;
  double extrinsic_error_deg = 0.0;
  double extrinsic_error_mm = 0.0;
  TimeNs timeshift_ns = 0;   // true timeshift_cam_imu; the written one is 0
  double pixel_scale = 1.0;  // rendered resolution / full resolution (pixel errors scale with it)
  std::uint64_t seed = 0;
};

struct RigTruth {
  StereoRigCalibration written;  // the calibration files
  StereoRigCalibration truth;    // the rendering rig (its timeshift is the true one)
  std::string notes;             // simulation.txt lines: every error and the true rig
};

// `nominal` is what gets written (its timeshift is set to 0). Errors on a non-finite or negative
// fault size or a true rig that fails validate().
Expected<RigTruth> drawRigTruth(const StereoRigCalibration& nominal,
                                const CalibrationErrorConfig& config);

// "DEG,MM" (two finite numbers >= 0); errors name `flag` and show `example`.
Status parseDegMm(const std::string& text, const std::string& flag, const std::string& example,
                  double* deg, double* mm);
// parseDegMm for --extrinsic-error.
Status parseExtrinsicError(const std::string& text, double* deg, double* mm);

}  // namespace dsvio::sim
