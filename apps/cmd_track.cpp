// `dsvio track`: runs the stereo frontend alone over a EuRoC ASL dataset and reports track
// statistics (features per frame, track length, stereo match rate, per-frame time without image
// decoding) and, when the dataset has ground truth, the track scoring of frontend/track_scoring
// (reprojection error against true-pose triangulation, epipolar error of the stereo matches).
// Reading is io's, tracking and figures are frontend's; this file sequences and formats.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "core/text_file.hpp"
#include "frontend/klt.hpp"
#include "frontend/stereo_tracker.hpp"
#include "frontend/track_drawing.hpp"
#include "frontend/track_scoring.hpp"
#include "frontend/track_statistics.hpp"
#include "io/euroc_dataset.hpp"
#include "pipeline/run_config.hpp"

namespace dsvio::app {
namespace {

struct TrackArgs {
  std::filesystem::path dataset;
  std::filesystem::path calib;
  std::filesystem::path json;
  std::filesystem::path video;
  std::filesystem::path config;
  long max_frames = 0;
  std::string photometric;  // empty: the configuration's (match_right_to_left by default)
  bool no_gyro = false;
  int threads = 1;
};

int fail(const std::string& message) {
  std::cerr << "dsvio: error: " << message << "\n";
  return 1;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

nlohmann::ordered_json toJson(const frontend::TrackStatistics& s,
                              const frontend::TrackStatisticsAccumulator& acc,
                              const std::optional<frontend::TrackScore>& score,
                              const std::vector<FeatureMeasurements>& measurements) {
  nlohmann::ordered_json j;
  j["frames"] = s.frames;
  j["features_per_frame"] = {{"median", s.features_median},
                             {"mean", s.features_mean},
                             {"min", s.features_min},
                             {"beyond_60deg_mean", s.features_beyond_60deg},
                             {"beyond_90deg_mean", s.features_beyond_90deg}};
  j["tracks"] = s.tracks;
  j["track_length"] = {{"median", s.track_length_median}, {"mean", s.track_length_mean}};
  j["stereo_match_rate"] = s.stereo_match_rate;
  j["track_ends_per_frame"] = {
      {"klt", s.lost_klt},       {"outside", s.lost_outside}, {"forward_backward", s.lost_fb},
      {"stereo", s.lost_stereo}, {"ransac", s.lost_ransac},   {"pruned", s.lost_pruned},
      {"renewed", s.renewed}};
  j["time_ms"] = {{"mean", s.time_mean_ms},
                  {"p50", s.time_p50_ms},
                  {"p99", s.time_p99_ms},
                  {"max", s.time_max_ms}};
  j["cpu_time_ms"] = {
      {"mean", s.cpu_mean_ms}, {"p50", s.cpu_p50_ms}, {"p99", s.cpu_p99_ms}, {"max", s.cpu_max_ms}};
  if (score) {
    j["scoring"] = {{"tracks_total", score->tracks_total},
                    {"tracks_scored", score->tracks_scored},
                    {"tracks_failed", score->tracks_failed},
                    {"observations", score->reprojection_px.size()},
                    {"reprojection_median_px", score->reprojection_median_px},
                    {"reprojection_mean_px", score->reprojection_mean_px},
                    {"reprojection_p90_px", score->reprojection_p90_px},
                    {"stereo_matches", score->epipolar_px.size()},
                    {"epipolar_median_px", score->epipolar_median_px},
                    {"epipolar_within_1px_pct", score->epipolar_within_1px_pct}};
    const frontend::EpipolarField& field = score->epipolar_field;
    j["scoring"]["epipolar_field_rms_px"] =
        field.fitted ? nlohmann::ordered_json(field.field_rms_px) : nlohmann::ordered_json();
    j["scoring"]["epipolar_per_match_median_px"] =
        field.fitted ? nlohmann::ordered_json(field.per_match_median_px) : nlohmann::ordered_json();
    nlohmann::ordered_json buckets = nlohmann::ordered_json::array();
    for (const auto& b : score->by_length) {
      buckets.push_back({{"min_frames", b.min_frames},
                         {"max_frames", b.max_frames},
                         {"tracks", b.tracks},
                         {"reprojection_median_px",
                          b.tracks > 0 ? nlohmann::ordered_json(b.reprojection_median_px)
                                       : nlohmann::ordered_json()}});
    }
    j["scoring"]["by_track_length"] = buckets;
  }
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (size_t k = 0; k < measurements.size(); ++k) {
    frames.push_back({{"t_ns", measurements[k].t_ns},
                      {"features", acc.featuresPerFrame()[k]},
                      {"time_ms", acc.frameTimesMs()[k]},
                      {"cpu_ms", acc.frameCpuMs()[k]}});
  }
  j["per_frame"] = std::move(frames);
  return j;
}

std::string summaryText(const frontend::TrackStatistics& s,
                        const std::optional<frontend::TrackScore>& score) {
  std::ostringstream os;
  os << "frames           " << s.frames << "\n";
  os << "features/frame   median " << fmt("%.1f", s.features_median) << ", min " << s.features_min
     << ", mean " << fmt("%.1f", s.features_mean) << " (beyond 60° off the axis "
     << fmt("%.1f", s.features_beyond_60deg) << ", beyond 90° "
     << fmt("%.1f", s.features_beyond_90deg) << ")\n";
  os << "tracks           " << s.tracks << ", length median " << fmt("%.1f", s.track_length_median)
     << ", mean " << fmt("%.2f", s.track_length_mean) << " frames\n";
  os << "stereo matches   " << fmt("%.1f", 100.0 * s.stereo_match_rate) << " % of attempts\n";
  os << "track ends/frame klt " << fmt("%.2f", s.lost_klt) << " (leaving the image "
     << fmt("%.2f", s.lost_outside) << "), forward-backward " << fmt("%.2f", s.lost_fb)
     << ", stereo " << fmt("%.2f", s.lost_stereo) << ", ransac " << fmt("%.2f", s.lost_ransac)
     << ", pruned " << fmt("%.2f", s.lost_pruned) << ", renewed " << fmt("%.2f", s.renewed) << "\n";
  os << "time/frame       mean " << fmt("%.3f", s.time_mean_ms) << " ms, p50 "
     << fmt("%.3f", s.time_p50_ms) << " ms, p99 " << fmt("%.3f", s.time_p99_ms) << " ms, max "
     << fmt("%.3f", s.time_max_ms) << " ms (image decode excluded)\n";
  os << "cpu/frame        mean " << fmt("%.3f", s.cpu_mean_ms) << " ms, p50 "
     << fmt("%.3f", s.cpu_p50_ms) << " ms, p99 " << fmt("%.3f", s.cpu_p99_ms) << " ms, max "
     << fmt("%.3f", s.cpu_max_ms) << " ms\n";
  if (score) {
    os << "reprojection     median " << fmt("%.3f", score->reprojection_median_px) << " px, mean "
       << fmt("%.3f", score->reprojection_mean_px) << " px, p90 "
       << fmt("%.3f", score->reprojection_p90_px) << " px (" << score->tracks_scored
       << " tracks triangulated with true poses, " << score->tracks_failed << " failed)\n";
    os << "epipolar         median " << fmt("%.3f", score->epipolar_median_px) << " px, "
       << fmt("%.2f", score->epipolar_within_1px_pct) << " % within 1 px\n";
    if (score->epipolar_field.fitted) {
      os << "epipolar split   smooth field (calibration) "
         << fmt("%.3f", score->epipolar_field.field_rms_px) << " px rms, per match median "
         << fmt("%.3f", score->epipolar_field.per_match_median_px) << " px\n";
    }
    os << "by track length  median reprojection";
    for (const auto& b : score->by_length) {
      os << ", " << b.min_frames << (b.max_frames > 0 ? "-" + std::to_string(b.max_frames) : "+")
         << ": " << (b.tracks > 0 ? fmt("%.3f", b.reprojection_median_px) + " px" : "-") << " ("
         << b.tracks << ")";
    }
    os << "\n";
  } else {
    os << "scoring          skipped (no ground truth)\n";
  }
  return os.str();
}

int runTrack(const TrackArgs& args) {
  io::EurocOpenOptions open_options;
  open_options.calibration.camchain = args.calib;
  const auto dataset = io::EurocDataset::open(args.dataset, open_options);
  if (!dataset) return fail(dataset.message());
  if (dataset->size() == 0) return fail(args.dataset.string() + ": no stereo frames");
  if (!args.video.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.video, ec);
    if (ec) return fail(args.video.string() + ": cannot create folder: " + ec.message());
  }

  frontend::TrackerConfig config;
  if (!args.config.empty()) {
    auto loaded = pipeline::loadOdometryConfig(args.config.string());
    if (!loaded) return fail(loaded.message());
    config = loaded->tracker;
  }
  if (!args.photometric.empty())
    config.photometric = *frontend::parsePhotometricMode(args.photometric);
  if (args.no_gyro) config.use_gyro_prediction = false;
  frontend::setOpenCvThreads(args.threads);
  const StereoRigCalibration& rig = dataset->calibration();
  auto tracker = frontend::StereoTracker::create(rig, config);
  if (!tracker) return fail(tracker.message());

  const size_t n = args.max_frames > 0
                       ? std::min(dataset->size(), static_cast<size_t>(args.max_frames))
                       : dataset->size();
  const auto& imu = dataset->imu();
  size_t imu_next = 0;
  frontend::TrackStatisticsAccumulator stats;
  frontend::TrackDrawer drawer(rig);
  std::vector<FeatureMeasurements> all;
  all.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const auto images = dataset->loadStereo(i);  // decoding stays outside the timed section
    if (!images) return fail(images.message());
    // IMU up to the first sample at or after the frame (so the rotation is interpolated, not
    // extrapolated, up to the frame time).
    const TimeNs t_imu = images->t_ns + rig.timeshift_cam_imu_ns;
    std::vector<ImuSample> batch;
    while (imu_next < imu.size()) {
      batch.push_back(imu[imu_next]);
      if (imu[imu_next++].t_ns >= t_imu) break;
    }
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    auto m = tracker->track(*images, batch);
    const auto t1 = std::chrono::steady_clock::now();
    const std::clock_t c1 = std::clock();
    if (!m) return fail(dataset->frames()[i].left.string() + ": " + m.message());
    stats.add(*m, tracker->lastStats(), std::chrono::duration<double, std::milli>(t1 - t0).count(),
              1e3 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC);
    if (!args.video.empty()) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06zu.png", i);
      const Status st = frontend::writePng(args.video / name, drawer.draw(*images, *m));
      if (!st) return fail(st.message());
    }
    all.push_back(std::move(*m));
  }

  std::optional<frontend::TrackScore> score;
  if (!dataset->groundTruth().empty()) {
    std::vector<std::optional<Pose>> poses;
    poses.reserve(all.size());
    for (const auto& m : all) {
      poses.push_back(frontend::interpolateGroundTruth(dataset->groundTruth(), m.t_ns));
    }
    score = frontend::scoreTracks(all, poses, rig);
  }
  const frontend::TrackStatistics summary = stats.summary();
  if (!args.json.empty()) {
    const Status st =
        writeFileAtomically(args.json, toJson(summary, stats, score, all).dump(2) + "\n");
    if (!st) return fail(st.message());
  }
  std::cout << summaryText(summary, score);
  return 0;
}

}  // namespace

void addTrackCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand(
      "track",
      "Run the stereo KLT frontend alone over a EuRoC ASL dataset: track statistics and, with "
      "ground truth, reprojection error against true-pose triangulation.");
  cmd->footer(
      "Timing is per frame around the tracker only (image decoding excluded), on --threads "
      "OpenCV threads.\nExample: dsvio track --dataset MH_01_easy --json track.json --video "
      "frames/");
  cmd->add_option("--dataset,-d", args->dataset, "EuRoC ASL folder (holding mav0/, or mav0/)")
      ->required();
  cmd->add_option("--calib", args->calib,
                  "Kalibr camchain-imucam.yaml to use instead of the dataset's sensor.yaml files");
  cmd->add_option("--json", args->json, "Write all figures (and per-frame timing) as JSON to FILE");
  cmd->add_option("--video", args->video,
                  "Write one PNG per frame with the tracks drawn (left | right) into DIR");
  cmd->add_option("--max-frames", args->max_frames, "Process only the first N frames (0: all)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--config,-c", args->config,
                  "Pipeline configuration YAML (as for `dsvio run`); its tracker section is used");
  cmd->add_option("--photometric", args->photometric,
                  "Left/right photometric compensation before KLT: none, match_right_to_left, "
                  "equalize or clahe (default: the configuration's, match_right_to_left)")
      ->check([](const std::string& name) {
        return frontend::parsePhotometricMode(name) ? std::string()
                                                    : "not a photometric mode: " + name;
      });
  cmd->add_flag(
      "--no-gyro", args->no_gyro,
      "Do not seed temporal KLT with the gyro rotation (whatever the configuration says)");
  cmd->add_option("--threads", args->threads, "OpenCV worker threads")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runTrack(*args); }; });
}

}  // namespace dsvio::app
