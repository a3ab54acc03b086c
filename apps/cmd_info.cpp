// `dsvio info`: what a EuRoC ASL dataset holds (stereo frames, IMU, ground truth, calibration) and
// what is wrong with it, as text or JSON on stdout. Reading and checks are io's; this file formats.
// `dsvio info --bag`: a ROS1 or ROS 2 bag's topics (types, counts, rates; for ROS 2 the topics a
// run would pick) and, with --calib, its stereo frames and IMU as `dsvio run --bag` would read
// them.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "io/dataset_summary.hpp"
#include "io/euroc_dataset.hpp"
#include "ros2bag/ros2_bag_sequence.hpp"
#ifdef DSVIO_HAVE_ROSBAG
#include "rosbag/bag_sequence.hpp"
#include "rosbag/bag_summary.hpp"
#endif

namespace dsvio::app {
namespace {

struct InfoArgs {
  std::filesystem::path dataset;
  std::filesystem::path bag;
  std::string cam0_topic, cam1_topic, imu_topic;  // empty: as dsvio run --bag chooses
  std::string gyro_topic, accel_topic;            // ROS 2: a split IMU
  std::filesystem::path calib;
  std::filesystem::path imu_calib;
  bool json = false;
};

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

nlohmann::ordered_json streamJson(const io::StreamSummary& s) {
  nlohmann::ordered_json j;
  j["count"] = s.count;
  j["start_ns"] = s.start_ns;
  j["end_ns"] = s.end_ns;
  j["span_s"] = s.span_s;
  j["rate_hz"] = s.rate_hz;
  j["max_gap_s"] = s.max_gap_s;
  return j;
}

nlohmann::ordered_json cameraJson(const io::CameraSummary& c) {
  nlohmann::ordered_json j;
  j["model"] = c.model;
  if (!c.model_params.empty()) j["model_params"] = c.model_params;
  j["distortion_model"] = c.distortion;
  j["resolution"] = {c.width, c.height};
  j["fx"] = c.fx;
  j["fy"] = c.fy;
  j["cx"] = c.cx;
  j["cy"] = c.cy;
  j["distortion_coeffs"] = c.coeffs;
  return j;
}

nlohmann::ordered_json toJson(const io::DatasetSummary& s) {
  nlohmann::ordered_json j;
  j["dataset"] = s.mav0_dir;
  j["stereo_frames"] = s.stereo.count;
  j["cam0_frames"] = s.cam0_frames;
  j["cam1_frames"] = s.cam1_frames;
  j["frames"] = streamJson(s.stereo);
  j["frames"]["dropped"] = s.dropped_frames;
  j["imu"] = streamJson(s.imu);
  j["imu"]["gaps_over_3_periods"] = s.imu_gaps;
  j["imu"]["covers_frames"] = s.imu_covers_frames;
  j["ground_truth"] = streamJson(s.ground_truth);
  j["ground_truth"]["rows"] = s.ground_truth.count;
  j["ground_truth"]["form"] = io::toString(s.ground_truth_form);
  j["ground_truth"]["file"] = s.ground_truth_file;
  j["ground_truth"]["covers_frames"] = s.ground_truth_covers_frames;
  nlohmann::ordered_json& c = j["calibration"];
  c["source"] = s.calibration_source;
  c["cam0"] = cameraJson(s.cam0);
  c["cam1"] = cameraJson(s.cam1);
  c["baseline_m"] = s.baseline_m;
  c["imu_rate_hz"] = s.imu_rate_calibrated_hz;
  c["gyroscope_noise_density"] = s.imu_noise.gyro_noise_density;
  c["gyroscope_random_walk"] = s.imu_noise.gyro_random_walk;
  c["accelerometer_noise_density"] = s.imu_noise.accel_noise_density;
  c["accelerometer_random_walk"] = s.imu_noise.accel_random_walk;
  c["timeshift_cam_imu_s"] = s.timeshift_cam_imu_s;
  j["problems"] = s.problems;
  return j;
}

std::string span(const io::StreamSummary& s) {
  return fmt("%.3f s", s.span_s) + " [" + formatNsAsSeconds(s.start_ns) + " .. " +
         formatNsAsSeconds(s.end_ns) + "]";
}

std::string cameraLine(const io::CameraSummary& c) {
  std::string line = c.model + "/" + c.distortion + " " + std::to_string(c.width) + "x" +
                     std::to_string(c.height) + "  fx " + fmt("%.3f", c.fx) + " fy " +
                     fmt("%.3f", c.fy) + " cx " + fmt("%.3f", c.cx) + " cy " + fmt("%.3f", c.cy);
  if (!c.model_params.empty()) {
    const char* names = c.model == "eucm" ? "alpha beta" : c.model == "ds" ? "xi alpha" : "xi";
    line += std::string("  ") + names;
    for (double v : c.model_params) line += " " + fmt("%.6g", v);
  }
  if (c.distortion != "none") {
    line += "  d [";
    for (size_t i = 0; i < c.coeffs.size(); ++i) line += (i ? ", " : "") + fmt("%.9g", c.coeffs[i]);
    line += "]";
  }
  return line;
}

std::string toText(const io::DatasetSummary& s) {
  std::ostringstream o;
  o << "dataset        " << s.mav0_dir << "\n";
  o << "stereo frames  " << s.stereo.count << " (cam0 " << s.cam0_frames << ", cam1 "
    << s.cam1_frames << "), " << fmt("%.2f Hz", s.stereo.rate_hz) << ", " << span(s.stereo) << "\n";
  o << "imu            " << s.imu.count << " samples, " << fmt("%.2f Hz", s.imu.rate_hz) << ", "
    << span(s.imu) << ", largest gap " << fmt("%.4f s", s.imu.max_gap_s) << ", "
    << (s.imu_covers_frames ? "covers" : "does NOT cover") << " the frames\n";
  if (s.ground_truth.count == 0) {
    o << "ground truth   none\n";
  } else {
    o << "ground truth   " << s.ground_truth.count << " rows (" << io::toString(s.ground_truth_form)
      << "), " << fmt("%.1f Hz", s.ground_truth.rate_hz) << ", " << span(s.ground_truth) << ", "
      << (s.ground_truth_covers_frames ? "covers" : "does NOT cover") << " the frames\n";
    o << "               " << s.ground_truth_file << "\n";
  }
  o << "calibration    " << s.calibration_source << "\n";
  o << "  cam0         " << cameraLine(s.cam0) << "\n";
  o << "  cam1         " << cameraLine(s.cam1) << "\n";
  o << "  baseline     " << fmt("%.4f m", s.baseline_m) << "\n";
  o << "  imu          " << fmt("%.1f Hz", s.imu_rate_calibrated_hz) << ", gyro noise "
    << fmt("%.4e", s.imu_noise.gyro_noise_density) << " rad/s/sqrt(Hz), gyro walk "
    << fmt("%.4e", s.imu_noise.gyro_random_walk) << " rad/s^2/sqrt(Hz), accel noise "
    << fmt("%.4e", s.imu_noise.accel_noise_density) << " m/s^2/sqrt(Hz), accel walk "
    << fmt("%.4e", s.imu_noise.accel_random_walk) << " m/s^3/sqrt(Hz)\n";
  o << "  timeshift    " << fmt("%.6f s", s.timeshift_cam_imu_s) << " (t_imu = t_cam + shift)\n";
  if (s.problems.empty()) {
    o << "problems       none found\n";
  } else {
    o << "problems       " << s.problems.size() << "\n";
    for (const std::string& p : s.problems) o << "  - " << p << "\n";
  }
  return o.str();
}

#ifdef DSVIO_HAVE_ROSBAG
int runBagInfo(const InfoArgs& args) {
  const auto summary = bag::summarizeBag(args.bag);
  if (!summary) {
    std::cerr << "dsvio: error: " << summary.message() << "\n";
    return 1;
  }
  nlohmann::ordered_json j;
  j["bag"] = args.bag.string();
  j["file_bytes"] = summary->file_bytes;
  j["version"] = summary->version;
  j["messages"] = summary->messages;
  j["start_ns"] = summary->first_ns;
  j["end_ns"] = summary->last_ns;
  j["topics"] = nlohmann::ordered_json::array();
  for (const bag::TopicSummary& t : summary->topics) {
    j["topics"].push_back({{"topic", t.topic},
                           {"type", t.datatype},
                           {"messages", t.messages},
                           {"start_ns", t.first_ns},
                           {"end_ns", t.last_ns}});
  }
  std::ostringstream o;
  o << "bag            " << args.bag.string() << " (" << fmt("%.1f MB", summary->file_bytes / 1e6)
    << ", v" << summary->version / 100 << "." << summary->version % 100 << ", " << summary->messages
    << " messages, " << fmt("%.3f s", nsToSec(summary->last_ns - summary->first_ns)) << ")\n";
  for (const bag::TopicSummary& t : summary->topics) {
    o << "  " << t.topic << "  " << t.datatype << "  " << t.messages << " messages, "
      << fmt("%.3f s", nsToSec(t.last_ns - t.first_ns)) << "\n";
  }
  if (!args.calib.empty()) {
    // What `dsvio run --bag` would read: the topics, paired frames and IMU, checked.
    bag::BagOpenOptions open;
    open.bag = args.bag;
    if (!args.cam0_topic.empty()) open.topics.cam0 = args.cam0_topic;
    if (!args.cam1_topic.empty()) open.topics.cam1 = args.cam1_topic;
    if (!args.imu_topic.empty()) open.topics.imu = args.imu_topic;
    open.calibration = {args.calib, args.imu_calib};
    const auto seq = bag::BagSequence::open(open);
    if (!seq) {
      std::cerr << "dsvio: error: " << seq.message() << "\n";
      return 1;
    }
    std::vector<TimeNs> frame_ns, imu_ns;
    for (std::size_t k = 0; k < (*seq)->size(); ++k) frame_ns.push_back((*seq)->frameTime(k));
    for (const ImuSample& s : (*seq)->imu()) imu_ns.push_back(s.t_ns);
    const io::StreamSummary frames = io::summarizeStream(frame_ns);
    const io::StreamSummary imu = io::summarizeStream(imu_ns);
    j["stereo_frames"] = streamJson(frames);
    j["stereo_frames"]["cam0_images"] = (*seq)->cam0Count();
    j["stereo_frames"]["cam1_images"] = (*seq)->cam1Count();
    j["imu"] = streamJson(imu);
    j["calibration"] = (*seq)->calibrationSource();
    j["problems"] = (*seq)->warnings();
    o << "stereo frames  " << frames.count << " (" << open.topics.cam0 << " " << (*seq)->cam0Count()
      << ", " << open.topics.cam1 << " " << (*seq)->cam1Count() << "), "
      << fmt("%.2f Hz", frames.rate_hz) << ", " << span(frames) << "\n";
    o << "imu            " << imu.count << " samples on " << open.topics.imu << ", "
      << fmt("%.2f Hz", imu.rate_hz) << ", " << span(imu) << ", largest gap "
      << fmt("%.4f s", imu.max_gap_s) << "\n";
    o << "calibration    " << (*seq)->calibrationSource() << "\n";
    o << "problems       "
      << ((*seq)->warnings().empty() ? "none found" : std::to_string((*seq)->warnings().size()))
      << "\n";
    for (const std::string& p : (*seq)->warnings()) o << "  - " << p << "\n";
  }
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.str();
  }
  return 0;
}
#endif

// The stereo frames and IMU a run reads from `seq` (ROS1 or ROS 2), as text lines and JSON.
template <typename Sequence>
void describeRunInput(const Sequence& seq, const std::string& cam0, const std::string& cam1,
                      const std::string& imu_topic, nlohmann::ordered_json& j,
                      std::ostringstream& o) {
  std::vector<TimeNs> frame_ns, imu_ns;
  for (std::size_t k = 0; k < seq.size(); ++k) frame_ns.push_back(seq.frameTime(k));
  for (const ImuSample& s : seq.imu()) imu_ns.push_back(s.t_ns);
  const io::StreamSummary frames = io::summarizeStream(frame_ns);
  const io::StreamSummary imu = io::summarizeStream(imu_ns);
  j["stereo_frames"] = streamJson(frames);
  j["stereo_frames"]["cam0_images"] = seq.cam0Count();
  j["stereo_frames"]["cam1_images"] = seq.cam1Count();
  j["imu"] = streamJson(imu);
  j["calibration"] = seq.calibrationSource();
  j["problems"] = seq.warnings();
  o << "stereo frames  " << frames.count << " (" << cam0 << " " << seq.cam0Count() << ", " << cam1
    << " " << seq.cam1Count() << "), " << fmt("%.2f Hz", frames.rate_hz) << ", " << span(frames)
    << "\n";
  o << "imu            " << imu.count << " samples on " << imu_topic << ", "
    << fmt("%.2f Hz", imu.rate_hz) << ", " << span(imu) << ", largest gap "
    << fmt("%.4f s", imu.max_gap_s) << "\n";
  o << "calibration    " << seq.calibrationSource() << "\n";
  o << "problems       "
    << (seq.warnings().empty() ? "none found" : std::to_string(seq.warnings().size())) << "\n";
  for (const std::string& p : seq.warnings()) o << "  - " << p << "\n";
}

int runRos2BagInfo(const InfoArgs& args) {
  auto opened = ros2::Ros2Bag::open(args.bag);
  if (!opened) {
    std::cerr << "dsvio: error: " << opened.message() << "\n";
    return 1;
  }
  const std::shared_ptr<const ros2::Ros2Bag> bag = std::move(*opened);
  std::size_t messages = 0;
  for (const ros2::Ros2Topic& t : bag->topics()) messages += t.messages;
  nlohmann::ordered_json j;
  j["bag"] = args.bag.string();
  j["storage"] = bag->storage();
  j["files"] = bag->files().size();
  j["file_bytes"] = bag->fileBytes();
  j["messages"] = messages;
  j["topics"] = nlohmann::ordered_json::array();
  std::ostringstream o;
  o << "bag            " << args.bag.string() << " (ROS 2, " << bag->storage() << ", "
    << bag->files().size() << " file(s), " << fmt("%.1f MB", bag->fileBytes() / 1e6) << ", "
    << messages << " messages)\n";
  for (const ros2::Ros2Topic& t : bag->topics()) {
    const double span_s = nsToSec(t.last_ns - t.first_ns);
    const double rate_hz = t.messages > 1 && span_s > 0 ? (t.messages - 1) / span_s : 0.0;
    j["topics"].push_back({{"topic", t.name},
                           {"type", t.type},
                           {"messages", t.messages},
                           {"start_ns", t.first_ns},
                           {"end_ns", t.last_ns},
                           {"rate_hz", rate_hz},
                           {"problem", t.problem}});
    o << "  " << t.name << "  " << t.type << "  " << t.messages << " messages, "
      << fmt("%.2f Hz", rate_hz) << ", " << fmt("%.3f s", span_s) << "\n";
    if (!t.problem.empty()) o << "    problem: " << t.problem << "\n";
  }
  const ros2::Ros2Topics requested = {args.cam0_topic, args.cam1_topic, args.imu_topic,
                                      args.gyro_topic, args.accel_topic};
  const auto chosen = ros2::chooseTopics(*bag, requested);
  if (chosen) {
    j["run_topics"] = {{"cam0", chosen->cam0}, {"cam1", chosen->cam1}};
    o << "run topics     --cam0-topic " << chosen->cam0 << " --cam1-topic " << chosen->cam1;
    if (chosen->splitImu()) {
      j["run_topics"]["gyro"] = chosen->gyro;
      j["run_topics"]["accel"] = chosen->accel;
      o << " --gyro-topic " << chosen->gyro << " --accel-topic " << chosen->accel << "\n";
    } else {
      j["run_topics"]["imu"] = chosen->imu;
      o << " --imu-topic " << chosen->imu << "\n";
    }
  } else {
    j["run_topics"] = nullptr;
    o << "run topics     none chosen: " << chosen.message() << "\n";
  }
  if (!args.calib.empty()) {
    ros2::Ros2OpenOptions open;
    open.bag = args.bag;
    open.topics = requested;
    open.calibration = {args.calib, args.imu_calib};
    const auto seq = ros2::Ros2BagSequence::open(bag, open);
    if (!seq) {
      std::cerr << "dsvio: error: " << seq.message() << "\n";
      return 1;
    }
    const ros2::Ros2Topics& t = (*seq)->topics();
    describeRunInput(**seq, t.cam0, t.cam1, ros2::imuSource(t), j, o);
  }
  if (args.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << o.str();
  }
  return 0;
}

int runInfo(const InfoArgs& args) {
  if (!args.bag.empty() && ros2::Ros2Bag::isRos2Path(args.bag)) return runRos2BagInfo(args);
  if (!args.bag.empty()) {
    if (!args.gyro_topic.empty() || !args.accel_topic.empty()) {
      std::cerr << "dsvio: error: " << args.bag.string()
                << ": --gyro-topic and --accel-topic are for ROS 2 bags; a ROS1 bag takes "
                   "--imu-topic\n";
      return 1;
    }
#ifdef DSVIO_HAVE_ROSBAG
    return runBagInfo(args);
#else
    std::cerr << "dsvio: error: " << args.bag.string()
              << ": this dsvio was built without ROS1 bag support (librosbag-storage-dev); ROS 2 "
                 "bags (a folder, .mcap or .db3) are read without it\n";
    return 1;
#endif
  }
  io::EurocOpenOptions options;
  options.calibration.camchain = args.calib;
  options.calibration.imu_yaml = args.imu_calib;
  const auto dataset = io::EurocDataset::open(args.dataset, options);
  if (!dataset) {
    std::cerr << "dsvio: error: " << dataset.message() << "\n";
    return 1;
  }
  const io::DatasetSummary summary = io::summarizeDataset(*dataset);
  if (args.json) {
    std::cout << toJson(summary).dump(2) << "\n";
  } else {
    std::cout << toText(summary);
  }
  return 0;
}

}  // namespace

void addInfoCommand(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "What a EuRoC ASL dataset holds (stereo frames, IMU rate and span, ground truth, "
      "calibration) and what is wrong with it.");
  cmd->footer(
      "Calibration: a Kalibr camchain-imucam.yaml given with --calib (its imu.yaml from\n"
      "--imu-calib or beside it), else the dataset's cam0/cam1/imu0 sensor.yaml files.\n"
      "Example: dsvio info --dataset MH_01_easy --calib camchain-imucam.yaml --json\n"
      "         dsvio info --bag MH_01_easy.bag --calib camchain-imucam.yaml");
  CLI::Option* dataset =
      cmd->add_option("--dataset,-d", args->dataset, "EuRoC ASL folder (holding mav0/, or mav0/)");
  CLI::Option* bag = cmd->add_option("--bag", args->bag,
                                     "ROS1 .bag or ROS 2 bag (folder, .mcap, .db3) instead of "
                                     "--dataset (topics; with --calib, "
                                     "the stereo frames and IMU as dsvio run reads them)");
  dataset->excludes(bag);
  cmd->add_option("--cam0-topic", args->cam0_topic, "Left image topic of --bag")->needs(bag);
  cmd->add_option("--cam1-topic", args->cam1_topic, "Right image topic of --bag")->needs(bag);
  cmd->add_option("--imu-topic", args->imu_topic, "IMU topic of --bag")->needs(bag);
  cmd->add_option("--gyro-topic", args->gyro_topic,
                  "Gyroscope Imu topic of a ROS 2 --bag with a split IMU (with --accel-topic)")
      ->needs(bag);
  cmd->add_option("--accel-topic", args->accel_topic,
                  "Accelerometer Imu topic (with --gyro-topic), interpolated to the gyroscope's "
                  "stamps")
      ->needs(bag);
  CLI::Option* calib = cmd->add_option("--calib", args->calib,
                                       "Kalibr camchain-imucam.yaml to use instead of sensor.yaml");
  cmd->add_option("--imu-calib", args->imu_calib, "Kalibr imu.yaml (with --calib)")->needs(calib);
  cmd->add_flag("--json", args->json, "Print the summary as JSON instead of text");
  cmd->callback([args, dataset, bag, &action] {
    if (dataset->count() == 0 && bag->count() == 0) {
      throw CLI::RequiredError("--dataset or --bag");
    }
    action = [args] { return runInfo(*args); };
  });
}

}  // namespace dsvio::app
