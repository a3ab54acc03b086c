#include "io/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/text_file.hpp"
#include "io/csv.hpp"
#include "io/euroc_rows.hpp"

namespace dsvio::io {
namespace {

const char* const kTumColumns[8] = {"timestamp [s]", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};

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
    DSVIO_RETURN_IF_ERROR(parseDoubleFields(table, row, 1, 7, kTumColumns, v));
    DSVIO_RETURN_IF_ERROR(checkIncreasingTime(table, row, !poses.empty(),
                                              poses.empty() ? 0 : poses.back().t_ns, *t_ns));
    auto q = parseUnitQuaternion(table, row, v[6], v[3], v[4], v[5]);
    if (!q) return q.error();
    poses.push_back(StampedPose{*t_ns, Pose{*q, Eigen::Vector3d(v[0], v[1], v[2])}});
  }
  DSVIO_RETURN_IF_ERROR(checkHasRows(table, poses.size(), "poses"));
  return poses;
}

Expected<std::vector<GroundTruthState>> readGroundTruthRows(const std::filesystem::path& csv) {
  auto reader = EurocGroundTruthReader::open(csv);
  if (!reader) return reader.error();
  std::vector<GroundTruthState> states;
  states.reserve(CsvReader::countLines(csv));
  for (;;) {
    GroundTruthState s;
    bool done = false;
    DSVIO_RETURN_IF_ERROR(reader->next(&s, &done));
    if (done) return states;
    states.push_back(std::move(s));
  }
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

TumWriter::~TumWriter() {
  if (file_ != nullptr && !final_path_.empty()) {  // atomic and never closed: abandon
    std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(final_path_.string() + ".tmp", ec);
    return;
  }
  (void)close();
}

TumWriter::TumWriter(TumWriter&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      where_(std::move(other.where_)),
      final_path_(std::move(other.final_path_)) {}

TumWriter& TumWriter::operator=(TumWriter&& other) noexcept {
  if (this != &other) {
    (void)close();
    file_ = std::exchange(other.file_, nullptr);
    where_ = std::move(other.where_);
    final_path_ = std::move(other.final_path_);
  }
  return *this;
}

Expected<TumWriter> TumWriter::openAtomic(const std::filesystem::path& path) {
  TumWriter w;
  w.where_ = path.string();
  const std::string tmp = path.string() + ".tmp";
  w.file_ = std::fopen(tmp.c_str(), "wb");
  if (w.file_ == nullptr) return makeError(tmp, "cannot create file");
  w.final_path_ = path;
  if (std::fputs("# timestamp tx ty tz qx qy qz qw\n", w.file_) < 0) {
    return makeError(w.where_, "write failed");
  }
  return w;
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
  if (std::fprintf(file_, "%s\n", formatTumLine(pose).c_str()) <= 0 ||
      (final_path_.empty() && std::fflush(file_) != 0)) {
    return makeError(where_, "write failed");
  }
  return Status::ok();
}

Status TumWriter::close() {
  if (file_ == nullptr) return Status::ok();
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (final_path_.empty()) return ok ? Status::ok() : Status(makeError(where_, "close failed"));
  const std::filesystem::path tmp = final_path_.string() + ".tmp";
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, final_path_, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    return makeError(where_, "close failed");
  }
  return Status::ok();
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
  return readGroundTruthRows(csv);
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
  auto states = readGroundTruthRows(path);
  if (!states) return states.error();
  std::vector<StampedPose> poses;
  poses.reserve(states->size());
  for (const GroundTruthState& s : *states) poses.push_back(StampedPose{s.t_ns, s.pose});
  return poses;
}

Expected<std::vector<ImuSample>> readEurocImu(const std::filesystem::path& csv, bool lenient,
                                              std::vector<std::string>* warnings) {
  auto reader = EurocImuReader::open(csv, lenient);
  if (!reader) return reader.error();
  std::vector<ImuSample> samples;
  samples.reserve(CsvReader::countLines(csv));
  for (;;) {
    ImuSample sample;
    bool done = false;
    const Status st = (*reader)->next(&sample, &done);
    if (!st || done) {
      if (warnings) {
        const auto& w = (*reader)->warnings();
        warnings->insert(warnings->end(), w.begin(), w.end());
      }
      if (!st) return st.error();
      return samples;
    }
    samples.push_back(sample);
  }
}

}  // namespace dsvio::io
