#include "sim/replay.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "core/log.hpp"
#include "core/rotation.hpp"
#include "io/calibration_yaml.hpp"
#include "io/csv.hpp"
#include "io/trajectory_io.hpp"

namespace dsvio::sim {
namespace fs = std::filesystem;
namespace {

// Ground truth fitted beyond the window on each side, so that the spline's ends (less constrained)
// stay out of the rendered stretch.
constexpr TimeNs kFitMarginNs = 1'000'000'000;

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

fs::path mav0Of(const fs::path& dir) {
  if (dir.filename() == "mav0") return dir;
  if (dir.filename().empty() && dir.parent_path().filename() == "mav0") return dir.parent_path();
  return dir / "mav0";
}

std::string range(TimeNs a, TimeNs b) {
  return "[" + formatNsAsSeconds(a) + ", " + formatNsAsSeconds(b) + "] s";
}

// Splits the file into header lines and data rows, keeping line ends; the data rows' first field
// is their stamp. `expected_rows` (from the strict io reader that already checked the values)
// must match, so both views describe the same rows.
Expected<RawTable> readRawTable(const fs::path& path, std::size_t expected_rows) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path.string(), "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  RawTable table;
  table.file = path;
  std::size_t pos = 0;
  long line_no = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    const std::size_t next = eol == std::string::npos ? text.size() : eol + 1;
    const std::string line = text.substr(pos, next - pos);
    pos = next;
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
    const bool blank = first == std::string::npos;
    if (blank || line[first] == '#' || std::isalpha(static_cast<unsigned char>(line[first]))) {
      if (table.rows.empty()) table.header += line;  // comments after data are left out
      continue;
    }
    const std::size_t comma = line.find(',', first);
    std::string field =
        line.substr(first, comma == std::string::npos ? std::string::npos : comma - first);
    while (!field.empty() && (field.back() == ' ' || field.back() == '\t' || field.back() == '\r' ||
                              field.back() == '\n')) {
      field.pop_back();
    }
    long long t = 0;
    if (!io::parseInt64(field, &t)) {
      return makeError(path.string(), "'" + field + "' is not a timestamp in ns", line_no);
    }
    table.t_ns.push_back(t);
    table.rows.push_back(line);
  }
  if (table.rows.size() != expected_rows) {
    return makeError(path.string(), "has " + std::to_string(table.rows.size()) +
                                        " data lines but " + std::to_string(expected_rows) +
                                        " readable rows");
  }
  return table;
}

Expected<std::vector<TimeNs>> readCameraStamps(const fs::path& csv) {
  if (!isFile(csv)) return makeError(csv.string(), "missing (camera stamps)");
  auto table = io::readCsv(csv);
  if (!table) return table.error();
  std::vector<TimeNs> stamps;
  stamps.reserve(table->rows.size());
  for (const io::CsvRow& row : table->rows) {
    auto t = io::parseNsField(*table, row, 0, "timestamp [ns]");
    if (!t) return t.error();
    if (!stamps.empty() && *t <= stamps.back()) {
      return makeError(csv.string(),
                       "timestamp " + std::to_string(*t) + " is not after the previous one",
                       row.line);
    }
    stamps.push_back(*t);
  }
  if (stamps.empty()) return makeError(csv.string(), "no camera stamps");
  return stamps;
}

double rotationDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.normalized().conjugate() * b.normalized()).angle() * kRadToDeg;
}

}  // namespace

std::string RawTable::slice(TimeNs begin_ns, TimeNs end_ns, std::size_t* rows_out) const {
  std::string out = header;
  std::size_t n = 0;
  const auto lo = std::lower_bound(t_ns.begin(), t_ns.end(), begin_ns) - t_ns.begin();
  for (std::size_t k = static_cast<std::size_t>(lo); k < rows.size() && t_ns[k] <= end_ns; ++k) {
    out += rows[k];
    if (out.back() != '\n') out += '\n';
    ++n;
  }
  if (rows_out) *rows_out = n;
  return out;
}

Expected<ReplaySource> readReplaySource(const fs::path& dir) {
  ReplaySource src;
  src.mav0 = mav0Of(dir);
  std::error_code ec;
  if (!fs::is_directory(src.mav0, ec)) return makeError(src.mav0.string(), "no such folder");

  const fs::path imu_csv = src.mav0 / "imu0" / "data.csv";
  if (!isFile(imu_csv)) return makeError(imu_csv.string(), "missing (IMU data)");
  auto imu = io::readEurocImu(imu_csv);
  if (!imu) return imu.error();
  if (imu->empty()) return makeError(imu_csv.string(), "no IMU rows");
  auto imu_raw = readRawTable(imu_csv, imu->size());
  if (!imu_raw) return imu_raw.error();
  src.imu = std::move(*imu_raw);

  fs::path gt_csv;
  for (const char* source : {"state_groundtruth_estimate0", "mocap0", "vicon0"}) {
    if (isFile(src.mav0 / source / "data.csv")) {
      gt_csv = src.mav0 / source / "data.csv";
      break;
    }
  }
  if (gt_csv.empty()) {
    return makeError((src.mav0 / "state_groundtruth_estimate0" / "data.csv").string(),
                     "missing (ground truth; no mocap0 or vicon0 either)");
  }
  auto gt = io::readEurocGroundTruth(gt_csv);
  if (!gt) return gt.error();
  if (gt->size() < 2) return makeError(gt_csv.string(), "fewer than two ground-truth rows");
  auto gt_raw = readRawTable(gt_csv, gt->size());
  if (!gt_raw) return gt_raw.error();
  src.truth = std::move(*gt_raw);
  src.truth_full = gt->front().v_IinG.has_value();
  for (const GroundTruthState& s : *gt) src.truth_poses.push_back({s.t_ns, s.pose});

  for (int cam = 0; cam < 2; ++cam) {
    auto stamps = readCameraStamps(src.mav0 / (cam == 0 ? "cam0" : "cam1") / "data.csv");
    if (!stamps) return stamps.error();
    src.camera_t_ns[cam] = std::move(*stamps);
  }

  auto rig = io::readEurocCalibration(src.mav0);
  if (!rig) return rig.error();
  src.rig = *rig;
  auto cam0 = io::readEurocCameraSensor(src.mav0 / "cam0" / "sensor.yaml");
  if (!cam0) return cam0.error();
  src.camera_rate_hz = cam0->rate_hz;

  // Overlap: the replay needs IMU rows and camera stamps inside the ground truth's span.
  const TimeNs g0 = src.truth.t_ns.front(), g1 = src.truth.t_ns.back();
  const std::string gt_span =
      "the ground truth's span " + range(g0, g1) + " (" + gt_csv.string() + ")";
  const auto inside = [&](const std::vector<TimeNs>& t) {
    auto it = std::lower_bound(t.begin(), t.end(), g0);
    return it != t.end() && *it <= g1;
  };
  if (!inside(src.imu.t_ns)) {
    return makeError(imu_csv.string(), "no IMU row inside " + gt_span + "; IMU spans " +
                                           range(src.imu.t_ns.front(), src.imu.t_ns.back()));
  }
  for (int cam = 0; cam < 2; ++cam) {
    const auto& t = src.camera_t_ns[cam];
    if (!inside(t)) {
      return makeError(
          (src.mav0 / (cam == 0 ? "cam0" : "cam1") / "data.csv").string(),
          "no camera stamp inside " + gt_span + "; camera spans " + range(t.front(), t.back()));
    }
  }
  return src;
}

FitDeviation fitDeviation(const Trajectory& traj, const std::vector<StampedPose>& samples,
                          TimeNs begin_ns, TimeNs end_ns) {
  FitDeviation d;
  double sum_p = 0.0, sum_r = 0.0;
  for (const StampedPose& s : samples) {
    if (s.t_ns < begin_ns || s.t_ns > end_ns || s.t_ns < traj.startNs() || s.t_ns > traj.endNs()) {
      continue;
    }
    const Pose fit = traj.evaluate(s.t_ns).pose;
    const double dp = (fit.p_IinG - s.pose.p_IinG).norm();
    const double dr = rotationDeg(fit.q_ItoG, s.pose.q_ItoG);
    sum_p += dp * dp;
    sum_r += dr * dr;
    d.max_position_m = std::max(d.max_position_m, dp);
    d.max_rotation_deg = std::max(d.max_rotation_deg, dr);
    ++d.samples;
  }
  if (d.samples > 0) {
    d.rms_position_m = std::sqrt(sum_p / static_cast<double>(d.samples));
    d.rms_rotation_deg = std::sqrt(sum_r / static_cast<double>(d.samples));
  }
  return d;
}

Expected<SequencePlan> planReplay(const ReplaySource& src, const ReplayOptions& o) {
  const std::string where = src.mav0.parent_path().string();
  if (!(o.start_s >= 0.0 && o.duration_s >= 0.0 && std::isfinite(o.start_s + o.duration_s))) {
    return makeError(where, "start and duration must be finite and not negative");
  }
  const TimeNs g0 = src.truth.t_ns.front(), g1 = src.truth.t_ns.back();
  const TimeNs begin = g0 + secToNs(o.start_s);
  const TimeNs end = o.duration_s > 0.0 ? begin + secToNs(o.duration_s) - 1 : g1;  // inclusive
  if (begin > g1 || end > g1) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "start %.3f s + duration %.3f s is outside the ground truth (%.3f s long)",
                  o.start_s, o.duration_s, nsToSec(g1 - g0));
    return makeError(src.truth.file.string(), msg);
  }

  // Fit the ground truth around the window.
  const TimeNs margin = kFitMarginNs + std::abs(o.render_shift_ns);
  std::vector<StampedPose> poses;
  for (const StampedPose& p : src.truth_poses) {
    if (p.t_ns >= begin - margin && p.t_ns <= end + margin) poses.push_back(p);
  }
  auto traj = Trajectory::fit(poses, o.knot_spacing_s);
  if (!traj) return makeError(src.truth.file.string(), traj.message());

  SequencePlan plan;
  plan.rig = src.rig;
  plan.camera_rate_hz = src.camera_rate_hz;
  // Frames: every stamp of either camera in the window whose rendered instant the fit covers.
  std::vector<TimeNs> stamps;
  for (int cam = 0; cam < 2; ++cam) {
    for (TimeNs t : src.camera_t_ns[cam]) {
      if (t >= begin && t <= end && t + o.render_shift_ns >= traj->startNs() &&
          t + o.render_shift_ns <= traj->endNs()) {
        stamps.push_back(t);
      }
    }
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  if (stamps.empty()) return makeError(where, "no camera stamp inside the replay window");
  for (TimeNs t : stamps) {
    FrameStamp f;
    f.t_ns = t;
    for (int cam = 0; cam < 2; ++cam) {
      f.camera[cam] =
          std::binary_search(src.camera_t_ns[cam].begin(), src.camera_t_ns[cam].end(), t);
    }
    plan.frames.push_back(f);
  }
  plan.t0_ns = begin;
  plan.t_end_ns = end + 1;
  plan.imu_csv = src.imu.slice(begin, end, &plan.imu_rows);
  plan.truth_csv = src.truth.slice(begin, end, &plan.truth_rows);
  if (plan.imu_rows == 0)
    return makeError(src.imu.file.string(), "no IMU row inside the replay window");

  const FitDeviation dev = fitDeviation(*traj, src.truth_poses, begin, end);
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "replay: %s\n"
                "replay_window_ns: %lld %lld\n"
                "replay_imu: %zu rows copied from %s\n"
                "replay_ground_truth: %zu rows (%s) copied from %s\n"
                "replay_knot_spacing_s: %.9g\n"
                "replay_fit_deviation: samples=%zu rms_position_mm=%.4f max_position_mm=%.4f "
                "rms_rotation_deg=%.5f max_rotation_deg=%.5f\n",
                where.c_str(), static_cast<long long>(begin), static_cast<long long>(end),
                plan.imu_rows, src.imu.file.string().c_str(), plan.truth_rows,
                src.truth_full ? "17 columns" : "8 columns", src.truth.file.string().c_str(),
                o.knot_spacing_s, dev.samples, 1e3 * dev.rms_position_m, 1e3 * dev.max_position_m,
                dev.rms_rotation_deg, dev.max_rotation_deg);
  plan.notes = buf;
  logger()->info(
      "replay fit ({} s knots): position rms {:.3f} max {:.3f} mm, rotation rms {:.4f} "
      "max {:.4f} deg over {} samples",
      o.knot_spacing_s, 1e3 * dev.rms_position_m, 1e3 * dev.max_position_m, dev.rms_rotation_deg,
      dev.max_rotation_deg, dev.samples);
  plan.traj = std::move(*traj);
  return plan;
}

}  // namespace dsvio::sim
