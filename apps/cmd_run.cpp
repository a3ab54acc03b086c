// `dsvio run`: the odometry over a EuRoC ASL folder or a ROS1/ROS 2 bag. IMU samples and stereo
// frames are merged in time order into pipeline::Odometry; every pose is appended to a TUM file as
// it is produced (flushed per line, so a killed run leaves a valid prefix); --json writes the run's
// statistics; with ground truth in the dataset the ATE (se3 and posyaw alignment) is printed at the
// end.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "core/log.hpp"
#include "core/text_file.hpp"
#include "io/euroc_dataset.hpp"
#include "io/stereo_prefetch.hpp"
#include "io/trajectory_io.hpp"
#include "run_calibration.hpp"
#include "run_json.hpp"
#include "run_mcap_output.hpp"
#include "run_report.hpp"

namespace dsvio::app {

std::string formatAteLines(const RunResult& r) {
  if (!r.ate_se3) return "ATE: not computed (" + r.eval_problem + ")\n";
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "ATE RMSE (se3 alignment):    %.4f m over %zu poses (max %.4f m, rot %.2f deg)\n"
                "ATE RMSE (posyaw alignment): %.4f m (rot %.2f deg; tilt %.2f deg, no alignment)\n",
                r.ate_se3->report.ate_rmse_m, r.ate_se3->report.matched,
                r.ate_se3->report.ate_max_m, r.ate_se3->report.rot_rmse_deg,
                r.ate_posyaw->report.ate_rmse_m, r.ate_posyaw->report.rot_rmse_deg,
                r.ate_posyaw->report.tilt_rmse_deg);
  return buf;
}

Expected<std::unique_ptr<io::StereoSequence>> openInput(const RunOptions& o, bool stream) {
  if (!o.bag.bag.empty()) return openBagSequence(o.bag);
  io::EurocOpenOptions open_options;
  if (!o.calib.empty()) open_options.calibration.camchain = o.calib;
  open_options.lenient = true;  // a damaged log is run as far as it goes, with counts
  open_options.stream = stream;
  auto dataset = io::EurocDataset::open(o.dataset, open_options);
  if (!dataset) return dataset.error();
  for (const std::string& w : dataset->warnings()) logger()->warn("{}", w);
  return std::unique_ptr<io::StereoSequence>(
      std::make_unique<io::EurocDataset>(std::move(*dataset)));
}

Expected<pipeline::RunConfig> resolveRunConfig(const RunOptions& o) {
  return pipeline::resolveRunConfig(o.config, o.estimator);
}

Expected<RunResult> runOdometryOnDataset(const RunOptions& o) {
  auto resolved = resolveRunConfig(o);  // first: a bad config fails before any data is read
  if (!resolved) return resolved.error();
  const pipeline::OdometryConfig config = std::move(resolved->config);
  // Streamed IMU and ground truth, except for --init groundtruth (the odometry holds it all).
  auto input = openInput(o, config.init != pipeline::InitMode::kGroundTruth);
  if (!input) return input.error();
  const io::StereoSequence* dataset = input->get();
  const double rss_after_open_mb = peakRssMb();  // io's CSV parsing peaks here on long files
  if (dataset->size() == 0) return makeError(dataset->sourceName(), "no stereo frames");
  std::vector<GroundTruthState> gt;
  if (config.init == pipeline::InitMode::kGroundTruth) {
    if (dataset->groundTruth().empty()) {
      return makeError(dataset->sourceName(), "--init groundtruth: the input has no ground truth");
    }
    gt = dataset->groundTruth();
  }
  // One thread: the per-frame figures are single-core ones and runs are sequential by design.
  frontend::setOpenCvThreads(1);
  auto odometry = pipeline::Odometry::create(dataset->calibration(), config, std::move(gt));
  if (!odometry) return odometry.error();
  io::TumWriter writer;
  if (!o.output.empty()) {
    if (o.output.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(o.output.parent_path(), ec);
    }
    auto w = io::TumWriter::open(o.output);
    if (!w) return w.error();
    writer = std::move(*w);
  }
  io::TumWriter imu_rate_writer;  // atomic: appears complete or not at all
  if (!o.imu_rate_output.empty()) {
    auto w = io::TumWriter::openAtomic(o.imu_rate_output);
    if (!w) return w.error();
    imu_rate_writer = std::move(*w);
    odometry->enableImuRatePoses(true);
  }
  std::unique_ptr<RunMcapOutput> mcap;  // atomic too
  if (!o.mcap_output.empty()) {
    McapOutputOptions mcap_options;
    mcap_options.path = o.mcap_output;
    mcap_options.image_every_poses = o.mcap_image_every;
    auto m = RunMcapOutput::open(mcap_options, dataset->calibration());
    if (!m) return m.error();
    mcap = std::move(*m);
    if (o.mcap_image_every > 0) odometry->enableTrackedFrames(true);
  }
  OdometryRun run(std::move(*odometry));
  if (mcap) run.on_output = [&mcap](const pipeline::OdometryOutput& out) { return mcap->add(out); };
  if (writer.isOpen()) run.on_pose = [&writer](const StampedPose& p) { return writer.append(p); };
  RunResult r;
  if (imu_rate_writer.isOpen()) {
    run.on_imu_pose = [&](const pipeline::ImuRatePose& p) {
      ++r.imu_rate_poses;
      return imu_rate_writer.append({p.t_ns, p.pose});
    };
  }

  r.dataset_frames = dataset->size();
  ProgressLine progress(o.progress_label);
  auto fed = pipeline::feedSequence(
      *dataset, {&run}, [&](size_t done, size_t total) { progress.update(done, total); },
      o.prefetch);
  if (!fed) return fed.error();
  if (writer.isOpen()) DSVIO_RETURN_IF_ERROR(writer.close());
  if (imu_rate_writer.isOpen()) DSVIO_RETURN_IF_ERROR(imu_rate_writer.close());
  if (mcap) {
    DSVIO_RETURN_IF_ERROR(mcap->close());
    r.mcap_messages = mcap->messages();
  }

  if (!o.frame_times.empty()) {
    std::string csv =
        "# frame,frontend_cpu_ms,estimator_cpu_ms,frontend_wall_ms,estimator_wall_ms,mode\n";
    for (size_t i = 0; i < run.frontend_cpu_ms.size(); ++i) {
      char line[160];
      std::snprintf(line, sizeof line, "%zu,%.4f,%.4f,%.4f,%.4f,%s\n", i, run.frontend_cpu_ms[i],
                    run.estimator_cpu_ms[i], run.frontend_ms[i], run.estimator_ms[i],
                    pipeline::toString(run.modes[i]));
      csv += line;
    }
    DSVIO_RETURN_IF_ERROR(writeFileAtomically(o.frame_times, csv));
  }
  r.decode_failures = fed->decode_failures;
  r.trajectory = std::move(run.trajectory);
  r.calibration = run.odometry.calibration();
  if (!o.calib_log.empty()) {
    DSVIO_RETURN_IF_ERROR(writeFileAtomically(o.calib_log, calibLogCsv(run.calib_track)));
  }
  if (!o.write_calib.empty()) {
    DSVIO_RETURN_IF_ERROR(
        writeRefinedCalibration(o.write_calib, dataset->calibration(), r.calibration));
  }
  r.wall_s = progress.seconds();
  r.odometry = run.odometry.stats();
  r.estimator = run.odometry.estimatorStats();
  r.frontend = summarizeTimes(run.frontend_ms);
  r.estimator_time = summarizeTimes(run.estimator_ms);
  r.total = summarizeTimes(run.total_ms);
  r.decode = summarizeTimes(fed->decode_ms);
  r.decode_wait = summarizeTimes(fed->wait_ms);
  r.frontend_cpu = summarizeTimes(run.frontend_cpu_ms);
  r.estimator_cpu = summarizeTimes(run.estimator_cpu_ms);
  r.total_cpu = summarizeTimes(run.total_cpu_ms);
  for (const pipeline::FrameMode mode :
       {pipeline::FrameMode::kVisual, pipeline::FrameMode::kMono, pipeline::FrameMode::kInertial,
        pipeline::FrameMode::kNoState}) {
    std::vector<double> ms;
    for (size_t i = 0; i < run.modes.size(); ++i) {
      if (run.modes[i] == mode) ms.push_back(run.total_cpu_ms[i]);
    }
    if (!ms.empty())
      r.total_cpu_per_mode.emplace_back(pipeline::toString(mode), summarizeTimes(ms));
  }
  r.process_cpu_s = processCpuSeconds();
  r.shared_libraries = mappedSharedLibraries();
  r.peak_rss_mb = peakRssMb();
  r.peak_rss_after_open_mb = rss_after_open_mb;
  r.rss_end_mb = procStatusMb("VmRSS:");
  if (o.evaluate) {
    TrajectoryScore a = evaluateTrajectory(*dataset, r.trajectory);
    r.ate_se3 = std::move(a.se3);
    r.ate_posyaw = std::move(a.posyaw);
    r.eval_problem = std::move(a.problem);
  }
  buildRunJson(o, config, *dataset, &r);
  return r;
}

namespace {

struct RunArgs {
  RunOptions options;
  // Estimator choices by flag name without dashes (pipeline::estimatorChoiceNames); empty: not
  // given.
  std::map<std::string, std::string> choices;
  std::filesystem::path json;
  bool print_config = false;
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

// The effective configuration (defaults, or --config over them, then --mode and the estimator
// flags) as YAML on stdout, each value not at its default with where it came from.
int printConfig(const RunArgs& args) {
  auto config = resolveRunConfig(args.options);
  if (!config) return fail(config.message());
  std::cout << pipeline::configYamlWithOrigins(*config);
  return 0;
}

int runRun(const RunArgs& args) {
  if (args.print_config) return printConfig(args);
  if (args.options.dataset.empty() == args.options.bag.bag.empty()) {
    return fail("give one input: --dataset DIR or --bag FILE");
  }
  const auto result = runOdometryOnDataset(args.options);
  if (!result) return fail(result.message());
  const RunResult& r = *result;
  if (!args.json.empty()) {
    const Status st = writeFileAtomically(args.json, r.json.dump(2) + "\n");
    if (!st) return fail(st.message());
  }
  const auto& s = r.odometry;
  std::printf("%zu frames, %zu poses%s%s\n", r.dataset_frames, r.trajectory.size(),
              args.options.output.empty() ? "" : " written to ",
              args.options.output.string().c_str());
  if (s.initialized_at_ns && s.first_frame_ns) {
    std::printf(
        "initialized (%s) %.2f s after the first frame: %s\n",
        pipeline::toString(s.first_init_method.value_or(pipeline::InitMode::kStatic)).c_str(),
        nsToSec(*s.initialized_at_ns - *s.first_frame_ns), s.last_init_message.c_str());
  } else {
    std::printf("never initialized (%s): %s\n", r.json.at("init").get<std::string>().c_str(),
                s.last_init_message.c_str());
  }
  std::printf("resets: %llu\n", static_cast<unsigned long long>(s.resets));
  std::printf(
      "per frame [ms]: frontend mean %.2f p99 %.2f, estimator mean %.2f p99 %.2f, "
      "image decode mean %.2f (not included); peak RSS %.0f MB\n",
      r.frontend.mean_ms, r.frontend.p99_ms, r.estimator_time.mean_ms, r.estimator_time.p99_ms,
      r.decode.mean_ms, r.peak_rss_mb);
  std::cout << formatAteLines(r);
  if (r.json.at("calibration").at("online_calib") != "none") {
    const auto& c = r.json.at("calibration");
    std::printf(
        "calibration (%s): timeshift_cam_imu %.3f ms (std %.3f ms), cam0 moved %.3f deg / "
        "%.2f mm from the prior%s%s\n",
        c.at("online_calib").get<std::string>().c_str(), 1e3 * r.calibration.timeshift_cam_imu_s,
        1e3 * r.calibration.sigma_dt_s, c.at("cam0").at("change_rotation_deg").get<double>(),
        1e3 * c.at("cam0").at("change_translation_m").get<double>(),
        r.calibration.note.empty() ? "" : "; ", r.calibration.note.c_str());
    if (c.contains("cameras")) printCameraCalibration(c);
  }
  return 0;
}

}  // namespace

void addRunCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run the stereo VIO over a EuRoC ASL folder: TUM trajectory, statistics, ATE.");
  cmd->footer(
      "IMU samples and stereo frames are merged in time order (camera stamps moved onto the IMU\n"
      "clock with the calibration's timeshift). Each pose is appended to the TUM file as soon as\n"
      "it exists; frames before initialization give no pose.\n"
      "--init static waits for a still period detected from the IMU and confirmed by the images\n"
      "(features not moving); dynamic starts in motion (stereo frames against IMU\n"
      "preintegration); auto takes static when a still period is detected, else dynamic;\n"
      "groundtruth takes the first state from the dataset's ground truth (for evaluation; stated\n"
      "in the outputs).\n"
      "--mode smsckf = --attitude off --clone-policy smsckf --init static; --mode dsvio = the\n"
      "DS-VIO preset (README 'Ablation'; --print-config --mode dsvio shows what it sets).\n"
      "Precedence: defaults < the --config file (its 'mode:' preset, then its other keys) <\n"
      "--mode (which replaces the file's mode) < the explicit "
      "--attitude/--clone-policy/--init/...\n"
      "flags.\n"
      "Frames without a visual update (black or missing images) get the IMU-propagated pose;\n"
      "the JSON lists these inertial-only spans and the frames per mode. A failing filter\n"
      "(non-finite, covariance not positive semidefinite, position std above\n"
      "health.max_position_std_m) is reset and re-initialized; resets are counted.\n"
      "--config: a YAML file in the form of config/euroc.yaml (missing keys take the defaults,\n"
      "unknown keys are an error; 'mode' and 'init.mode' as --mode and --init). IMU noise comes\n"
      "from the calibration unless set there.\n"
      "Example: dsvio run --dataset MH_01_easy --output traj.txt --json stats.json");
  cmd->add_option("--dataset,-d", args->options.dataset,
                  "EuRoC ASL folder (holding mav0/); required");
  cmd->add_option("--config,-c", args->options.config, "Pipeline configuration YAML");
  cmd->add_option("--bag", args->options.bag.bag,
                  "Bag instead of --dataset: ROS1 .bag, or ROS 2 (rosbag2 folder, .mcap, .db3; "
                  "sensor_msgs Image/CompressedImage, Imu); needs --calib");
  cmd->add_option("--cam0-topic", args->options.bag.cam0_topic,
                  "Left image topic of --bag (default: /cam0/image_raw in ROS1 bags, the only "
                  "choice in ROS 2 bags)");
  cmd->add_option("--cam1-topic", args->options.bag.cam1_topic,
                  "Right image topic of --bag (default: /cam1/image_raw, or the only choice)");
  cmd->add_option("--imu-topic", args->options.bag.imu_topic,
                  "IMU topic of --bag (default: /imu0, or the only Imu topic)");
  cmd->add_option("--gyro-topic", args->options.bag.gyro_topic,
                  "Gyroscope Imu topic of a ROS 2 --bag whose IMU is split in two (RealSense); "
                  "with --accel-topic, merged onto its stamps (default: chosen when the bag has "
                  "exactly two Imu topics named gyro and accel)");
  cmd->add_option("--accel-topic", args->options.bag.accel_topic,
                  "Accelerometer Imu topic with --gyro-topic, linearly interpolated to the "
                  "gyroscope's stamps (gyroscope samples outside its span are dropped)");
  cmd->add_option("--calib", args->options.calib,
                  "Kalibr camchain-imucam.yaml (default: the dataset's sensor.yaml files)");
  cmd->add_option("--imu-calib", args->options.bag.imu_yaml,
                  "Kalibr imu.yaml for --bag (default: imu.yaml beside --calib)");
  cmd->add_option("--output,-o", args->options.output, "TUM trajectory file to write");
  cmd->add_option("--json", args->json, "Write the run statistics as JSON to FILE");
  cmd->add_option("--imu-rate-output", args->options.imu_rate_output,
                  "Also write the pose at every IMU sample as TUM to FILE: the filter's mean "
                  "propagated from the last frame (for control loops); written atomically");
  cmd->add_option("--mcap", args->options.mcap_output,
                  "Also write the outputs as a ROS 2 bag (MCAP, for Foxglove or ros2 bag play) to "
                  "FILE: /dsvio/odometry, /tf, /dsvio/path, /dsvio/track_image; written "
                  "atomically");
  cmd->add_option("--mcap-image-every", args->options.mcap_image_every,
                  "A track image in --mcap every N poses (0: none)")
      ->capture_default_str();
  // Each estimator choice is parsed by the pipeline (the ROS node's parameters the same way).
  const auto choice = [&](const char* flag, const std::string& help, const char* names) {
    const std::string name = std::string(flag).substr(2);
    return cmd->add_option(flag, args->choices[name], help)
        ->check(CLI::Validator(
            [name](std::string& value) {
              pipeline::EstimatorChoice scratch;
              const Status st = pipeline::setEstimatorChoice(&scratch, name, value);
              return st ? std::string() : st.message();
            },
            names));
  };
  choice("--mode",
         "Estimator preset: smsckf (S-MSCKF baseline: attitude off, smsckf clone policy, static "
         "init), dsvio (DS-VIO, the settings the ablation found best) or paper (DS-VIO as the "
         "paper writes it, errata fixed); overrides --config and its mode",
         "smsckf|dsvio|paper");
  choice("--attitude",
         "DS-VIO stage-1 coupling: off, cascade or joint (overrides --mode and --config)",
         "off|cascade|joint");
  choice("--clone-policy", "Clone removal: smsckf or keyframe (overrides --mode and --config)",
         "smsckf|keyframe");
  choice("--init",
         "Initialization: static, dynamic, auto or groundtruth (overrides --mode and --config; "
         "default: the mode's, static without one)",
         "static|dynamic|auto|groundtruth");
  cmd->add_option("--prefetch", args->options.prefetch,
                  "Stereo pairs decoded ahead on a second thread (0: decode on the frame thread); "
                  "the output is the same either way")
      ->capture_default_str();
  choice("--online-calib",
         "Estimate calibration in the filter: none, time (camera-IMU time shift), extrinsics "
         "(cam0-IMU), intrinsics (both cameras' intrinsics and the stereo extrinsic), "
         "time_extrinsics, or all of them (overrides --mode and --config; prior uncertainty: "
         "estimator.calib.*)",
         "none|time|extrinsics|intrinsics|time_extrinsics|all");
  cmd->add_option(
      "--frame-times", args->options.frame_times,
      "Write each frame's frontend and estimator time (CPU and wall, ms) as CSV to FILE "
      "(where a latency tail comes from)");
  choice("--imu-noise",
         "Propagation noise: measured (from the IMU stream, per axis over imu.noise_window_s, "
         "never below the calibration's densities; --mode dsvio's) or datasheet (the "
         "calibration's) (overrides --mode and --config)",
         "measured|datasheet");
  choice("--feature-noise",
         "Image noise of the updates: measured (the tracks' scatter about their triangulated "
         "points over estimator.feature_noise_window_frames, within 0.25-2x of "
         "estimator.feature_sigma_px) or configured (estimator.feature_sigma_px; the default, and "
         "--mode dsvio's) (overrides --mode and --config)",
         "measured|configured");
  cmd->add_option("--calib-log", args->options.calib_log,
                  "Write the online calibration estimates over time as CSV to FILE");
  cmd->add_option("--write-calib", args->options.write_calib,
                  "Write the refined calibration as a Kalibr camchain-imucam.yaml to FILE");
  cmd->add_flag("--print-config", args->print_config,
                "Print the configuration (defaults, --config, --mode and the flags over them) as "
                "YAML and exit; values not at their default end in '# from: <source>'");
  cmd->callback([args, &action] {
    args->options.bag.camchain = args->options.calib;
    // Values were checked by the validators.
    for (const auto& [name, value] : args->choices) {
      if (!value.empty()) (void)pipeline::setEstimatorChoice(&args->options.estimator, name, value);
    }
    action = [args] { return runRun(*args); };
  });
}

}  // namespace dsvio::app
