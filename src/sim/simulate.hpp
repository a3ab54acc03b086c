// The whole simulator run behind `dsvio sim`: trajectory (TUM/EuRoC file or built-in profile) ->
// SE(3) spline -> exact IMU with EuRoC noise -> scene around the path -> rendered stereo images ->
// EuRoC ASL folder (asl_writer.hpp). Or the replay of a real recording (replay.hpp): its ground
// truth fitted, its real IMU and camera stamps kept. Either way the images are rendered with a
// true rig that differs from the written calibration as a real one does (calibration_error.hpp)
// unless `clean`.
//
// Timing: the first camera/IMU stamp is the trajectory's start plus `start_s`, rounded up to a
// whole IMU period; images then come on an exact 1/camera_rate grid that falls on IMU samples
// (50 ms = 10 × 5 ms by default). Over `duration_s` seconds there are duration · rate frames and
// duration · imu_rate IMU samples (the half-open interval [t0, t0 + duration)), and one
// ground-truth row per IMU sample. Built-in profiles start at t = 1.6e18 ns, so stamps look like
// EuRoC's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "camera/rig_calibration.hpp"
#include "core/status.hpp"
#include "sim/look.hpp"
#include "sim/photometric.hpp"
#include "sim/scene.hpp"

namespace dsvio::sim {

// EuRoC's MAV rig as in MH_01's sensor.yaml files: cam0/cam1 752×480 pinhole + radtan with the
// real intrinsics, distortion and T_BS extrinsics (body = IMU), ADIS16448 noise, 200 Hz.
StereoRigCalibration eurocDefaultRig();

// The rig at a lower resolution: size × scale (rounded), focal lengths × scale, principal point
// scaled about pixel centres; distortion (on the normalized plane) and extrinsics unchanged.
StereoRigCalibration scaledRig(const StereoRigCalibration& rig, double scale);

constexpr TimeNs kProfileEpochNs = 1'600'000'000'000'000'000;
constexpr double kDefaultProfileDurationS = 30.0;

struct SimConfig {
  std::filesystem::path trajectory_file;  // TUM or EuRoC CSV; empty: the built-in profile
  std::string profile = "mav";
  double start_s = 0.0;          // skip this much of the trajectory
  double duration_s = 0.0;       // 0: the rest of a file, kDefaultProfileDurationS for a profile
  std::uint64_t seed = 0;        // IMU noise, biases, scene, textures, profile, sensor noise
  double imu_noise_scale = 1.0;  // × EuRoC datasheet densities and initial biases; 0: noise-free
  // × the airframe vibration fitted to the real MH_01 IMU (imu_vibration.hpp), also × the noise
  // scale; none when `clean`.
  double imu_vibration_scale = 1.0;
  // How the vibration's level follows the motion (vibration_envelope.hpp): "handheld" (the real
  // MH_01 rig carried), "flying" (rotors on) or "fixed" (the bands' constant level).
  std::string imu_vibration_envelope = "fixed";
  double initial_gyro_bias_std = 0.005;  // [rad/s] at noise scale 1
  double initial_accel_bias_std = 0.05;  // [m/s²] at noise scale 1
  double camera_rate_hz = 20.0;
  double imu_rate_hz = 200.0;
  StereoRigCalibration rig = eurocDefaultRig();
  PhotometricConfig photometric;
  SceneConfig scene;  // its seed is derived from `seed`
  // The clean world: exact calibration (no Kalibr-like errors), no IMU vibration and the old
  // clean look (busy texture everywhere, fixed exposure, additive noise); otherwise images have
  // the realistic look (look.hpp), tuned against real EuRoC.
  bool clean = false;
  RealisticLook look;
  bool overwrite = false;  // replace an existing output folder (only once the new one is done)
  // A real EuRoC ASL recording to replay (replay.hpp). Then trajectory_file, profile, the IMU
  // options and camera_rate_hz are unused, and `rig` is replaced by the recording's.
  std::filesystem::path replay_dir;
  double replay_knot_spacing_s = 0.0;  // knots of the replay's ground-truth fit; 0: the default
  // A replay renders the rig at the ground truth ⊕ a smooth error of this RMS per axis
  // (truth_error.hpp: real ground truth is not the true pose); none when `clean`.
  double truth_error_mm = 1.0;
  double truth_error_deg = 0.05;
  // The cameras to render through (`dsvio sim --rig CAMCHAIN`): both cameras' models, resolution
  // and intrinsics and their camera-IMU extrinsics replace those of `rig` or the recording's; the
  // IMU's noise and rate stay. None: the EuRoC rig or the recording's.
  std::optional<StereoRigCalibration> camera_rig;
  double resolution_scale = 1.0;     // render at this fraction of the rig's resolution (scaledRig)
  double timeshift_ms = 0.0;         // true timeshift_cam_imu (the written calibration says 0)
  bool extrinsic_error_set = false;  // camera-IMU extrinsics written off by exactly:
  double extrinsic_error_deg = 0.0;
  double extrinsic_error_mm = 0.0;
};

struct SimSummary {
  std::size_t frames = 0;  // stereo pairs
  std::size_t imu_samples = 0;
  std::size_t ground_truth_rows = 0;
  TimeNs t0_ns = 0;           // first stamp
  double duration_s = 0.0;    // frames / camera rate
  std::size_t obstacles = 0;  // boxes in the scene
  int width = 0, height = 0;  // rendered resolution
};

// Called after each stereo frame with (frames done, frames in total).
using SimProgress = std::function<void(std::size_t, std::size_t)>;

// Runs the simulation into `out` (see asl_writer.hpp for the layout and the DIR.partial rule).
// Errors (one line, naming the file) on an unreadable, empty, too short or non-monotonic
// trajectory, a start/duration outside it, a camera rate that is not a multiple of the IMU period,
// or write failures; no output folder that looks complete is left behind.
Expected<SimSummary> simulate(const SimConfig& config, const std::filesystem::path& out,
                              const SimProgress& progress = {});

}  // namespace dsvio::sim
