// `dsvio sim`: a simulated EuRoC ASL sequence (rendered stereo, exact IMU, 17-column ground truth,
// Kalibr calibration) along a TUM trajectory or a built-in motion profile. The work is
// sim::simulate(); this file parses options, reports progress on stderr and a summary on stdout.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "io/calibration_yaml.hpp"
#include "io/euroc_dataset.hpp"
#include "sim/calibration_error.hpp"
#include "sim/photometric.hpp"
#include "sim/profiles.hpp"
#include "sim/simulate.hpp"
#include "sim/truth_error.hpp"
#ifdef DSVIO_HAVE_ROSBAG
#include "rosbag/bag_writer.hpp"
#endif

namespace dsvio::app {
namespace {

struct SimArgs {
  std::filesystem::path output;
  std::filesystem::path bag;  // also as a ROS1 bag
  std::filesystem::path trajectory;
  std::string profile;
  double duration_s = 0.0;
  double start_s = 0.0;
  std::uint64_t seed = 0;
  std::string imu_noise = "euroc";
  std::string vibration = "fixed";
  std::string photometric;
  double resolution_scale = 1.0;
  std::filesystem::path replay;
  std::filesystem::path rig;  // Kalibr camchain of the cameras to render through
  double replay_knots_s = 0.0;
  double timeshift_ms = 0.0;
  std::string extrinsic_error;
  std::string truth_error;
  bool clean = false;
  bool overwrite = false;
  bool json = false;
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

// "euroc" -> 1, "none" -> 0, else a non-negative number.
bool parseImuNoise(const std::string& text, double* scale) {
  if (text == "euroc") {
    *scale = 1.0;
    return true;
  }
  if (text == "none") {
    *scale = 0.0;
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v < 0.0) {
    return false;
  }
  *scale = v;
  return true;
}

// Progress on stderr: one carriage-return-updated line on a terminal, else a line per 10 %.
class ProgressLine {
 public:
  ProgressLine() : tty_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}
  void update(std::size_t done, std::size_t total) {
    const int percent = static_cast<int>(100 * done / std::max<std::size_t>(total, 1));
    if (!tty_ && percent / 10 == last_decile_ && done != total) return;
    char line[128];
    std::snprintf(line, sizeof line, "dsvio sim: %zu/%zu frames (%d%%), %.1f frames/s", done, total,
                  percent, static_cast<double>(done) / std::max(seconds(), 1e-9));
    if (tty_) {
      std::cerr << "\r" << line << (done == total ? "\n" : "") << std::flush;
    } else if (percent / 10 != last_decile_) {
      std::cerr << line << "\n";
    }
    last_decile_ = percent / 10;
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool tty_;
  int last_decile_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// The finished ASL folder, read back and written as a ROS1 bag: the bag holds exactly what the
// folder's readers see (PNG pixels, CSV values), so both inputs give the same run.
Expected<std::size_t> writeSimBag(const SimArgs& args) {
#ifdef DSVIO_HAVE_ROSBAG
  auto dataset = io::EurocDataset::open(args.output);
  if (!dataset) return dataset.error();
  bag::BagWriteOptions options;
  options.overwrite = args.overwrite;
  auto written = bag::writeBag(*dataset, args.bag, options);
  if (!written) return written.error();
  return written->frames;
#else
  return makeError(args.bag.string(),
                   "this dsvio was built without ROS bag support (librosbag-storage-dev)");
#endif
}

int runSim(const SimArgs& args) {
#ifndef DSVIO_HAVE_ROSBAG
  if (!args.bag.empty()) return fail(writeSimBag(args).message());  // before simulating
#endif
  if (!args.bag.empty() && !args.overwrite && std::filesystem::exists(args.bag)) {
    return fail(args.bag.string() + ": exists (pass --overwrite to replace it)");
  }
  sim::SimConfig cfg;
  cfg.trajectory_file = args.trajectory;
  cfg.profile = args.profile.empty() ? "mav" : args.profile;
  cfg.duration_s = args.duration_s;
  cfg.start_s = args.start_s;
  cfg.seed = args.seed;
  cfg.overwrite = args.overwrite;
  cfg.clean = args.clean;
  cfg.imu_vibration_envelope = args.vibration;
  if (!parseImuNoise(args.imu_noise, &cfg.imu_noise_scale)) {
    return fail("--imu-noise: '" + args.imu_noise + "' is not euroc, none or a scale >= 0");
  }
  auto photometric = sim::parsePhotometric(args.photometric);
  if (!photometric) return fail(photometric.message());
  cfg.photometric = *photometric;
  if (!(args.resolution_scale >= 0.1 && args.resolution_scale <= 1.0)) {
    return fail("--resolution-scale must be in [0.1, 1]");
  }
  cfg.resolution_scale = args.resolution_scale;
  cfg.replay_dir = args.replay;
  if (!args.rig.empty()) {
    auto rig = io::readKalibrCamchain(args.rig);
    if (!rig) return fail(rig.message());
    cfg.camera_rig = *rig;
  }
  cfg.replay_knot_spacing_s = args.replay_knots_s;
  cfg.timeshift_ms = args.timeshift_ms;
  if (!args.extrinsic_error.empty()) {
    const Status parsed = sim::parseExtrinsicError(args.extrinsic_error, &cfg.extrinsic_error_deg,
                                                   &cfg.extrinsic_error_mm);
    if (!parsed) return fail(parsed.message());
    cfg.extrinsic_error_set = true;
  }
  if (!args.truth_error.empty()) {
    const Status parsed =
        sim::parseTruthError(args.truth_error, &cfg.truth_error_deg, &cfg.truth_error_mm);
    if (!parsed) return fail(parsed.message());
  }
  if (args.trajectory.empty() && args.replay.empty()) {
    const auto names = sim::profileNames();
    if (std::find(names.begin(), names.end(), cfg.profile) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      return fail("--profile: unknown profile '" + cfg.profile + "' (known: " + known + ")");
    }
  }

  ProgressLine progress;
  const auto summary = sim::simulate(
      cfg, args.output, [&](std::size_t done, std::size_t total) { progress.update(done, total); });
  if (!summary) return fail(summary.message());
  if (!args.bag.empty()) {
    auto bag_frames = writeSimBag(args);
    if (!bag_frames) return fail(bag_frames.message());
  }
  const double seconds = progress.seconds();
  if (args.json) {
    nlohmann::ordered_json j;
    j["output"] = args.output.string();
    if (!args.bag.empty()) j["bag"] = args.bag.string();
    j["frames"] = summary->frames;
    j["imu_samples"] = summary->imu_samples;
    j["ground_truth_rows"] = summary->ground_truth_rows;
    j["duration_s"] = summary->duration_s;
    j["first_stamp_ns"] = summary->t0_ns;
    j["resolution"] = {summary->width, summary->height};
    j["obstacles"] = summary->obstacles;
    j["seed"] = cfg.seed;
    j["seconds"] = seconds;
    j["frames_per_s"] = static_cast<double>(summary->frames) / std::max(seconds, 1e-9);
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf(
        "%s: %zu stereo frames, %zu IMU samples, %.2f s simulated in %.1f s (%.1f frames/s)\n",
        args.output.string().c_str(), summary->frames, summary->imu_samples, summary->duration_s,
        seconds, static_cast<double>(summary->frames) / std::max(seconds, 1e-9));
    if (!args.bag.empty())
      std::printf("%s: the same sequence as a ROS1 bag\n", args.bag.string().c_str());
  }
  return 0;
}

std::string footer() {
  std::string s =
      "Motion: --trajectory FILE (TUM 'timestamp tx ty tz qx qy qz qw' in seconds, columns after\n"
      "the 8th ignored, or a EuRoC ground-truth CSV), fitted with a C2 SE(3) B-spline (knots\n"
      "0.1 s apart) that is the ground truth; or a built-in --profile (default mav):\n";
  for (const auto& p : sim::profileInfos()) s += "  " + p.name + ": " + p.description + "\n";
  s +=
      "\nOutput (DIR.partial while running, renamed to DIR when complete):\n"
      "  DIR/mav0/cam0|cam1/{data.csv,data/<ns>.png,sensor.yaml}   752x480 8-bit at 20 Hz\n"
      "  DIR/mav0/imu0/{data.csv,sensor.yaml}                      200 Hz, ADIS16448 noise\n"
      "  DIR/mav0/state_groundtruth_estimate0/data.csv             17 columns: p q v b_w b_a\n"
      "  DIR/camchain-imucam.yaml, DIR/imu.yaml (Kalibr), DIR/simulation.txt\n"
      "  --bag FILE: also a ROS1 bag of the same data (/cam0/image_raw, /cam1/image_raw mono8,\n"
      "  /imu0; header stamps = bag time); run it with --bag FILE --calib "
      "DIR/camchain-imucam.yaml\n"
      "Rig: EuRoC MAV (pinhole + radtan, real intrinsics and extrinsics), or --rig CAMCHAIN: any\n"
      "Kalibr camera model (pinhole radtan/equidistant/fov/none, omni, ds, eucm), its resolution,\n"
      "intrinsics and extrinsics (the IMU stays EuRoC's or the recording's). Camera stamps lie on "
      "an\n"
      "exact 50 ms grid on IMU samples. The same options and seed give the same bytes.\n"
      "The written calibration is not exact: images are rendered with a true rig off by\n"
      "Kalibr-size errors drawn from the seed (intrinsics 0.04-0.1 px, stereo 0.008-0.018 deg /\n"
      "0.05-0.15 mm, camera-IMU 0.05-0.1 deg / 0.5-1 mm), recorded in simulation.txt and\n"
      "simulation_true_camchain-imucam.yaml; the synthetic IMU carries airframe vibration\n"
      "fitted to the real MH_01 IMU. --clean: exact calibration, no vibration, clean images.\n"
      "\n--replay DIR: a EuRoC ASL recording (no images needed: imu0, ground truth,\n"
      "cam0/cam1 data.csv, sensor.yaml). The rig flies DIR's ground truth (spline, 15 ms\n"
      "knots); OUT holds DIR's IMU rows byte for byte, its ground-truth rows with the\n"
      "--truth-error added to their poses (other columns as they are), images at DIR's\n"
      "camera stamps and DIR's calibration, inside the ground truth's span and the\n"
      "--start/--duration window (counted from the first ground-truth row).\n"
      "\n--photometric OPTIONS: ";
  s += sim::photometricHelp();
  s += "\n\n--imu-noise: euroc (ADIS16448 datasheet densities, random-walk biases, initial\n"
       "biases drawn with std 0.005 rad/s and 0.05 m/s^2), none (exact), or a scale on all.\n"
       "\nExamples:\n"
       "  dsvio sim --output sim_mav --duration 60\n"
       "  dsvio sim --output sim_mh01 --trajectory euroc_MH_01_easy.txt --start 10 --duration 60\n"
       "  dsvio sim --output sim_v203 --profile aggressive --photometric gain1=1.6,blur=0.005\n"
       "  dsvio sim --output replay_v201 --replay ../shared/data/euroc_sensors/V2_01_easy\n"
       "  dsvio sim --output fisheye_v201 --replay ../shared/data/euroc_sensors/V2_01_easy "
       "--rig config/rigs/fisheye_equidistant_camchain.yaml\n"
       "  dsvio sim --output shifted --profile mav --timeshift-ms 5 --extrinsic-error 0.5,2";
  return s;
}

}  // namespace

void addSimCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<SimArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sim",
      "Simulate a EuRoC ASL sequence: rendered stereo images, exact IMU with EuRoC noise and "
      "ground truth along a trajectory file or a built-in motion profile.");
  cmd->footer(footer());
  cmd->add_option("--output,-o", args->output, "Output folder DIR (must not exist)")->required();
  cmd->add_option("--bag", args->bag,
                  "Also write the sequence as a ROS1 bag FILE (needs the ROS bag layer)");
  CLI::Option* traj = cmd->add_option("--trajectory", args->trajectory,
                                      "TUM (or EuRoC CSV) trajectory to fly the rig along");
  cmd->add_option("--profile", args->profile,
                  "Built-in motion: static-start, mav, handheld, aggressive (default mav)")
      ->excludes(traj);
  CLI::Option* replay = cmd->add_option(
      "--replay", args->replay,
      "Replay a real EuRoC recording DIR: fly its ground truth, keep its IMU rows and camera "
      "stamps, write its calibration");
  replay->excludes(traj);
  cmd->get_option("--profile")->excludes(replay);
  cmd->add_option("--rig", args->rig,
                  "Kalibr camchain-imucam.yaml CAMCHAIN to render through (camera model, "
                  "resolution, intrinsics, camera-IMU extrinsics; --replay too); default EuRoC's");
  cmd->add_option("--replay-knots", args->replay_knots_s,
                  "Knot spacing in s of the replay's ground-truth fit (default 0.015)");
  cmd->add_option("--timeshift-ms", args->timeshift_ms,
                  "True camera-IMU time shift in ms (t_imu = t_cam + shift; written as 0)");
  cmd->add_option("--extrinsic-error", args->extrinsic_error,
                  "DEG,MM: written camera-IMU extrinsics off by DEG degrees and MM mm (axis from "
                  "the seed; stereo extrinsics unchanged)");
  cmd->add_option("--truth-error", args->truth_error,
                  "DEG,MM: a replay's written ground truth = the rig's path + a smooth error of "
                  "this RMS per axis, as real ground truth has (default 0.05,1; 0,0: DIR's rows "
                  "byte for byte)");
  cmd->add_flag("--clean", args->clean,
                "The clean world: exact calibration, no IMU vibration, and the old clean images "
                "(busy texture everywhere, fixed exposure, no blur, additive noise)");
  cmd->add_option("--duration", args->duration_s,
                  "Seconds to simulate (default: the rest of the file; 30 for a profile)");
  cmd->add_option("--start", args->start_s, "Seconds of the trajectory to skip (default 0)");
  cmd->add_option("--seed", args->seed, "Seed of noise, biases, scene and profile (default 0)");
  cmd->add_option("--imu-noise", args->imu_noise, "euroc (default), none, or a scale factor");
  cmd->add_option("--vibration", args->vibration,
                  "How the synthetic IMU's vibration follows the motion: handheld (the "
                  "real MH_01 rig carried), flying (rotors on), fixed (default: constant level)");
  cmd->add_option("--photometric", args->photometric,
                  "Gain/brightness/blur/noise options, e.g. gain1=1.6,brightness=ramp:0.6");
  cmd->add_option("--resolution-scale", args->resolution_scale,
                  "Render at this fraction of 752x480 (e.g. 0.5 for long runs; default 1)");
  cmd->add_flag("--overwrite", args->overwrite,
                "Replace an existing DIR (only once the new sequence is complete)");
  cmd->add_flag("--json", args->json, "Print the summary as JSON on stdout");
  cmd->callback([args, &action] { action = [args] { return runSim(*args); }; });
}

}  // namespace dsvio::app
