#include "io/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/text_file.hpp"
#include "io/csv.hpp"

namespace dsvio::io {
namespace {

const char* const kEurocGtColumns[17] = {"timestamp [ns]",
                                         "p_x [m]",
                                         "p_y [m]",
                                         "p_z [m]",
                                         "q_w",
                                         "q_x",
                                         "q_y",
                                         "q_z",
                                         "v_x [m/s]",
                                         "v_y [m/s]",
                                         "v_z [m/s]",
                                         "b_w_x [rad/s]",
                                         "b_w_y [rad/s]",
                                         "b_w_z [rad/s]",
                                         "b_a_x [m/s^2]",
                                         "b_a_y [m/s^2]",
                                         "b_a_z [m/s^2]"};
const char* const kTumColumns[8] = {"timestamp [s]", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
const char* const kImuColumns[7] = {"timestamp [ns]", "w_x [rad/s]", "w_y [rad/s]", "w_z [rad/s]",
                                    "a_x [m/s^2]",    "a_y [m/s^2]", "a_z [m/s^2]"};

// Parses `n` consecutive finite doubles starting at column `first`.
Status parseDoubles(const CsvTable& table, const CsvRow& row, std::size_t first, std::size_t n,
                    const char* const* names, double* out) {
  for (std::size_t i = 0; i < n; ++i) {
    auto v = parseDoubleField(table, row, first + i, names[first + i]);
    if (!v) return v.error();
    out[i] = *v;
  }
  return Status::ok();
}

Status checkIncreasing(const CsvTable& table, const CsvRow& row, bool has_previous,
                       TimeNs previous_ns, TimeNs t_ns) {
  if (!has_previous || t_ns > previous_ns) return Status::ok();
  return makeError(table.where,
                   std::string("timestamp ") + std::to_string(t_ns) +
                       (t_ns == previous_ns ? " is duplicated (same as the previous row)"
                                            : " goes backwards (previous row is " +
                                                  std::to_string(previous_ns) + ")"),
                   row.line);
}

// Quaternions in files carry rounding; accept near-unit ones and normalize, reject the rest.
Expected<Eigen::Quaterniond> unitQuaternion(const CsvTable& table, const CsvRow& row, double w,
                                            double x, double y, double z) {
  Eigen::Quaterniond q(w, x, y, z);
  const double n = q.norm();
  if (std::fabs(n - 1.0) > 0.05) {
    return makeError(table.where, "quaternion is not unit (norm " + std::to_string(n) + ")",
                     row.line);
  }
  q.normalize();
  return q;
}

Status checkNotEmpty(const CsvTable& table, std::size_t n, const char* what) {
  if (n > 0) return Status::ok();
  return makeError(table.where, std::string("file holds no ") + what);
}

Expected<std::vector<StampedPose>> readTumTable(const CsvTable& table) {
  std::vector<StampedPose> poses;
  poses.reserve(table.rows.size());
  for (const CsvRow& row : table.rows) {
    if (row.fields.size() < 8) {
      return makeError(table.where,
                       "expected at least 8 columns (timestamp tx ty tz qx qy qz qw), found " +
                           std::to_string(row.fields.size()),
                       row.line);
    }
    auto t_ns = parseSecondsField(table, row, 0, kTumColumns[0]);
    if (!t_ns) return t_ns.error();
    double v[7];
    DSVIO_RETURN_IF_ERROR(parseDoubles(table, row, 1, 7, kTumColumns, v));
    DSVIO_RETURN_IF_ERROR(
        checkIncreasing(table, row, !poses.empty(), poses.empty() ? 0 : poses.back().t_ns, *t_ns));
    auto q = unitQuaternion(table, row, v[6], v[3], v[4], v[5]);
    if (!q) return q.error();
    poses.push_back(StampedPose{*t_ns, Pose{*q, Eigen::Vector3d(v[0], v[1], v[2])}});
  }
  DSVIO_RETURN_IF_ERROR(checkNotEmpty(table, poses.size(), "poses"));
  return poses;
}

// Streams the rows (a long sequence's ground truth is hundreds of MB as text).
Expected<std::vector<GroundTruthState>> readGroundTruthRows(CsvReader& reader) {
  const CsvTable& table = reader.table();
  std::vector<GroundTruthState> states;
  states.reserve(CsvReader::countLines(table.where));
  std::size_t columns = 0;
  CsvRow row;
  while (reader.next(&row)) {
    if (columns == 0) {
      DSVIO_RETURN_IF_ERROR(checkColumnCount(table, row, 8, 17));
      columns = row.fields.size();
    } else {
      DSVIO_RETURN_IF_ERROR(checkColumnCount(table, row, columns));
    }
    auto t_ns = parseNsField(table, row, 0, kEurocGtColumns[0]);
    if (!t_ns) return t_ns.error();
    double v[16];
    DSVIO_RETURN_IF_ERROR(parseDoubles(table, row, 1, columns - 1, kEurocGtColumns, v));
    DSVIO_RETURN_IF_ERROR(checkIncreasing(table, row, !states.empty(),
                                          states.empty() ? 0 : states.back().t_ns, *t_ns));
    auto q = unitQuaternion(table, row, v[3], v[4], v[5], v[6]);
    if (!q) return q.error();
    GroundTruthState s;
    s.t_ns = *t_ns;
    s.pose = Pose{*q, Eigen::Vector3d(v[0], v[1], v[2])};
    if (columns == 17) {
      s.v_IinG = Eigen::Vector3d(v[7], v[8], v[9]);
      s.b_g = Eigen::Vector3d(v[10], v[11], v[12]);
      s.b_a = Eigen::Vector3d(v[13], v[14], v[15]);
    }
    states.push_back(s);
  }
  DSVIO_RETURN_IF_ERROR(reader.status());
  DSVIO_RETURN_IF_ERROR(checkNotEmpty(table, states.size(), "ground-truth rows"));
  return states;
}

}  // namespace

Expected<std::vector<StampedPose>> readTum(const std::filesystem::path& path) {
  auto table = readCsv(path, CsvSeparator::kWhitespace);
  if (!table) return table.error();
  return readTumTable(*table);
}

std::string formatTumLine(const StampedPose& p) {
  const Eigen::Vector3d& t = p.pose.p_IinG;
  const Eigen::Quaterniond& q = p.pose.q_ItoG;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s %.9f %.9f %.9f %.12f %.12f %.12f %.12f",
                formatNsAsSeconds(p.t_ns).c_str(), t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

Status writeTum(const std::filesystem::path& path, const std::vector<StampedPose>& poses) {
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  text.reserve(text.size() + poses.size() * 120);
  for (const StampedPose& p : poses) text += formatTumLine(p) + "\n";
  return writeFileAtomically(path, text);
}

TumWriter::~TumWriter() { (void)close(); }

TumWriter::TumWriter(TumWriter&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)), where_(std::move(other.where_)) {}

TumWriter& TumWriter::operator=(TumWriter&& other) noexcept {
  if (this != &other) {
    (void)close();
    file_ = std::exchange(other.file_, nullptr);
    where_ = std::move(other.where_);
  }
  return *this;
}

Expected<TumWriter> TumWriter::open(const std::filesystem::path& path) {
  TumWriter w;
  w.where_ = path.string();
  w.file_ = std::fopen(path.c_str(), "wb");
  if (w.file_ == nullptr) return makeError(w.where_, "cannot create file");
  if (std::fputs("# timestamp tx ty tz qx qy qz qw\n", w.file_) < 0 || std::fflush(w.file_) != 0) {
    return makeError(w.where_, "write failed");
  }
  return w;
}

Status TumWriter::append(const StampedPose& pose) {
  if (file_ == nullptr) return makeError(where_.empty() ? "TUM writer" : where_, "not open");
  if (std::fprintf(file_, "%s\n", formatTumLine(pose).c_str()) <= 0 || std::fflush(file_) != 0) {
    return makeError(where_, "write failed");
  }
  return Status::ok();
}

Status TumWriter::close() {
  if (file_ == nullptr) return Status::ok();
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  return ok ? Status::ok() : Status(makeError(where_, "close failed"));
}

std::string toString(GroundTruthForm form) {
  switch (form) {
    case GroundTruthForm::kPoseOnly:
      return "pose-only";
    case GroundTruthForm::kFull:
      return "17-column";
    case GroundTruthForm::kNone:
      break;
  }
  return "none";
}

Expected<std::vector<GroundTruthState>> readEurocGroundTruth(const std::filesystem::path& csv) {
  auto reader = CsvReader::open(csv, CsvSeparator::kComma);
  if (!reader) return reader.error();
  return readGroundTruthRows(*reader);
}

Expected<std::vector<StampedPose>> readTrajectory(const std::filesystem::path& path) {
  bool comma_separated = false;
  {
    auto probe = CsvReader::open(path, CsvSeparator::kComma);
    if (!probe) return probe.error();
    CsvRow first;
    comma_separated = probe->next(&first) && first.fields.size() > 1;
  }
  if (!comma_separated) return readTum(path);
  auto reader = CsvReader::open(path, CsvSeparator::kComma);
  if (!reader) return reader.error();
  auto states = readGroundTruthRows(*reader);
  if (!states) return states.error();
  std::vector<StampedPose> poses;
  poses.reserve(states->size());
  for (const GroundTruthState& s : *states) poses.push_back(StampedPose{s.t_ns, s.pose});
  return poses;
}

Expected<std::vector<ImuSample>> readEurocImu(const std::filesystem::path& csv, bool lenient,
                                              std::vector<std::string>* warnings) {
  auto reader = CsvReader::open(csv, CsvSeparator::kComma);
  if (!reader) return reader.error();
  const CsvTable* table = &reader->table();  // where and header; rows are streamed
  std::vector<ImuSample> samples;
  samples.reserve(CsvReader::countLines(csv));
  std::size_t kept_not_finite = 0, kept_not_increasing = 0;
  CsvRow row;
  bool is_last = false;
  for (std::size_t i = 0; reader->next(&row, &is_last); ++i) {
    // A truncated file ends inside its last row: that row is left out when it does not parse.
    const bool may_be_truncated = lenient && is_last && i > 0 && table->last_row_unterminated;
    const auto truncated = [&](const Error& e) {
      if (!may_be_truncated) return false;
      if (warnings) {
        warnings->push_back(table->where + ":" + std::to_string(row.line) +
                            ": incomplete last row left out (truncated file?): " + e.message);
      }
      return true;
    };
    if (const Status st = checkColumnCount(*table, row, 7); !st) {
      if (truncated(st.error())) break;
      return st.error();
    }
    auto t_ns = parseNsField(*table, row, 0, kImuColumns[0]);
    if (!t_ns) {
      if (truncated(t_ns.error())) break;
      return t_ns.error();
    }
    double v[6];
    bool finite = true;
    Status values;
    for (std::size_t k = 0; k < 6 && values; ++k) {
      if (lenient && parseDouble(row.fields[1 + k], &v[k]) && !std::isfinite(v[k])) {
        finite = false;
        continue;
      }
      auto value = parseDoubleField(*table, row, 1 + k, kImuColumns[1 + k]);
      if (value) v[k] = *value;
      values = value.status();
    }
    if (!values) {
      if (truncated(values.error())) break;
      return values.error();
    }
    const Status increasing = checkIncreasing(*table, row, !samples.empty(),
                                              samples.empty() ? 0 : samples.back().t_ns, *t_ns);
    if (!increasing && !lenient) return increasing.error();
    kept_not_finite += finite ? 0 : 1;
    kept_not_increasing += increasing ? 0 : 1;
    samples.push_back(
        ImuSample{*t_ns, Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])});
  }
  DSVIO_RETURN_IF_ERROR(reader->status());
  DSVIO_RETURN_IF_ERROR(checkNotEmpty(*table, samples.size(), "IMU samples"));
  if (warnings && (kept_not_finite > 0 || kept_not_increasing > 0)) {
    warnings->push_back(table->where + ": " + std::to_string(kept_not_finite) +
                        " row(s) not finite and " + std::to_string(kept_not_increasing) +
                        " not after the previous row kept (the odometry skips them)");
  }
  return samples;
}

}  // namespace dsvio::io
