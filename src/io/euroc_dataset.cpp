#include "io/euroc_dataset.hpp"

#include <system_error>

#include "core/log.hpp"
#include "io/csv.hpp"
#include "io/stereo_pairing.hpp"

namespace dsvio::io {
namespace {

namespace fs = std::filesystem;

// One camera's image list, compact: a 30-min sequence lists 36k images per camera, and a
// filesystem::path each (with its parsed components) would cost ~40 MB.
struct ImageList {
  fs::path data_dir;  // camK/data
  std::vector<TimeNs> t_ns;
  std::vector<long> line;
  FileNames names;
  std::size_t size() const { return t_ns.size(); }
  fs::path file(std::size_t i) const { return data_dir / names[i]; }
};

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

Expected<fs::path> findMav0(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return makeError(dir.string(), "no such folder");
  if (!isDir(dir)) return makeError(dir.string(), "is not a folder");
  if (isDir(dir / "mav0")) return dir / "mav0";
  if (isDir(dir / "cam0") || dir.filename() == "mav0") return dir;
  return makeError(dir.string(), "not a EuRoC ASL folder (no mav0/ or cam0/ inside)");
}

Expected<ImageList> readImageList(const fs::path& cam_dir, bool lenient,
                                  std::vector<std::string>* warnings) {
  const fs::path csv = cam_dir / "data.csv";
  if (!isFile(csv))
    return makeError(csv.string(), "missing (image list of " + cam_dir.string() + ")");
  auto reader = CsvReader::open(csv);
  if (!reader) return reader.error();
  const CsvTable* table = &reader->table();  // where and header; rows are streamed
  ImageList entries;
  entries.data_dir = cam_dir / "data";
  const std::size_t lines = CsvReader::countLines(csv);
  entries.t_ns.reserve(lines);
  entries.line.reserve(lines);
  std::size_t missing = 0;
  CsvRow row;
  bool is_last = false;
  for (std::size_t i = 0; reader->next(&row, &is_last); ++i) {
    // A truncated file ends inside its last row: left out when incomplete or naming no file.
    const bool may_be_truncated = lenient && is_last && i > 0 && table->last_row_unterminated;
    if (may_be_truncated && (row.fields.size() != 2 || !isFile(cam_dir / "data" / row.fields[1]))) {
      warnings->push_back(table->where + ":" + std::to_string(row.line) +
                          ": incomplete last row left out (truncated file?)");
      break;
    }
    DSVIO_RETURN_IF_ERROR(checkColumnCount(*table, row, 2));
    auto t_ns = parseNsField(*table, row, 0, "timestamp [ns]");
    if (!t_ns) return t_ns.error();
    if (row.fields[1].empty()) {
      return makeError(table->where, "column 2 (filename) is empty", row.line);
    }
    if (!entries.t_ns.empty() && *t_ns <= entries.t_ns.back()) {
      return makeError(table->where,
                       "timestamp " + std::to_string(*t_ns) + " is not after the previous one",
                       row.line);
    }
    const fs::path file = cam_dir / "data" / row.fields[1];
    if (!isFile(file)) {
      if (!lenient) {
        return makeError(table->where, "image " + file.string() + " does not exist", row.line);
      }
      ++missing;
    }
    entries.t_ns.push_back(*t_ns);
    entries.line.push_back(row.line);
    entries.names.add(row.fields[1]);
  }
  DSVIO_RETURN_IF_ERROR(reader->status());
  if (missing > 0) {
    warnings->push_back(table->where + ": " + std::to_string(missing) +
                        " listed image file(s) missing (those frames will be skipped)");
  }
  if (entries.t_ns.empty()) return makeError(table->where, "lists no images");
  return entries;
}

std::string unpairedWarning(const fs::path& csv, const ImageList& list,
                            const std::vector<std::size_t>& unpaired, const char* other,
                            const char* what) {
  return csv.string() + ": " + std::to_string(unpaired.size()) + " frame(s) have no " + other +
         " frame with the same timestamp and are " + what + " (first at line " +
         std::to_string(list.line[unpaired.front()]) +
         ", t=" + std::to_string(list.t_ns[unpaired.front()]) + " ns)";
}

}  // namespace

Expected<EurocDataset> EurocDataset::open(const fs::path& dir) {
  return open(dir, EurocOpenOptions{});
}

Expected<EurocDataset> EurocDataset::open(const fs::path& dir, const EurocOpenOptions& options) {
  auto mav0 = findMav0(dir);
  if (!mav0) return mav0.error();
  EurocDataset ds;
  ds.mav0_ = *mav0;

  auto calib = loadCalibration(ds.mav0_, options.calibration);
  if (!calib) return calib.error();
  ds.calibration_ = calib->rig;
  ds.calibration_source_ = calib->source;

  auto left = readImageList(ds.mav0_ / "cam0", options.lenient, &ds.warnings_);
  if (!left) return left.error();
  auto right = readImageList(ds.mav0_ / "cam1", options.lenient, &ds.warnings_);
  if (!right) return right.error();
  ds.cam0_count_ = left->size();
  ds.cam1_count_ = right->size();
  const ImageList& L = *left;
  const ImageList& R = *right;
  const StereoPairing pairing = pairByStamp(L.t_ns, R.t_ns);
  for (const StereoPairing::Frame& f : pairing.frames) {
    const bool absent = f.right == StereoPairing::kAbsent;
    ds.frame_t_ns_.push_back(f.t_ns);
    if (options.stream) {
      ds.frame_names_[0].add(L.names[f.left]);
      ds.frame_names_[1].add(absent ? std::string() : R.names[f.right]);
    } else {
      ds.frames_.push_back(
          StereoFrame{f.t_ns, L.file(f.left), absent ? fs::path() : R.file(f.right)});
    }
  }
  ds.cam0_only_ = pairing.left_only.size();
  ds.cam1_only_ = pairing.right_only.size();
  if (!pairing.left_only.empty()) {
    ds.warnings_.push_back(unpairedWarning(ds.mav0_ / "cam0" / "data.csv", L, pairing.left_only,
                                           "cam1", "run on cam0 alone"));
  }
  if (!pairing.right_only.empty()) {
    ds.warnings_.push_back(
        unpairedWarning(ds.mav0_ / "cam1" / "data.csv", R, pairing.right_only, "cam0", "left out"));
  }
  if (ds.frame_t_ns_.empty()) {
    return makeError(ds.mav0_.string(), "cam0 lists no frames");
  }

  ds.stream_ = options.stream;
  ds.lenient_ = options.lenient;
  DSVIO_RETURN_IF_ERROR(ds.openImuFile(ds.mav0_ / "imu0" / "data.csv"));
  for (const char* source : {"state_groundtruth_estimate0", "mocap0", "vicon0"}) {
    const fs::path csv = ds.mav0_ / source / "data.csv";
    if (!isFile(csv)) continue;
    DSVIO_RETURN_IF_ERROR(ds.openGroundTruthFile(csv, source));
    break;
  }
  if (ds.ground_truth_rows_ == 0) {
    ds.warnings_.push_back(ds.mav0_.string() +
                           ": no ground truth (no state_groundtruth_estimate0, mocap0 or vicon0 "
                           "data.csv)");
  }
  logger()->debug("opened {}: {} stereo frames, {} IMU samples, {} ground-truth rows",
                  ds.mav0_.string(), ds.frame_t_ns_.size(), ds.imu_.size(), ds.ground_truth_rows_);
  return ds;
}

Expected<StereoImages> EurocDataset::loadStereo(std::size_t index) const {
  if (index >= size()) {
    return makeError(mav0_.string(), "stereo frame " + std::to_string(index) + " out of range (" +
                                         std::to_string(size()) + " frames)");
  }
  const StereoFrame f =
      frames_.empty()
          ? StereoFrame{frame_t_ns_[index], mav0_ / "cam0" / "data" / frame_names_[0][index],
                        frame_names_[1][index].empty()
                            ? fs::path()
                            : mav0_ / "cam1" / "data" / frame_names_[1][index]}
          : frames_[index];
  StereoImages out;
  out.t_ns = f.t_ns;
  const std::pair<const fs::path*, const CameraIntrinsics*> cams[2] = {
      {&f.left, &calibration_.cam0}, {&f.right, &calibration_.cam1}};
  ImageU8* dest[2] = {&out.left, &out.right};
  for (int k = 0; k < 2; ++k) {
    if (k == 1 && f.right.empty()) break;  // no right image: cam1 absent
    auto img = readGrayImage(*cams[k].first);
    Status st = img.status();
    const CameraIntrinsics& K = *cams[k].second;
    if (img && (img->width != K.width || img->height != K.height)) {
      st = makeError(cams[k].first->string(),
                     "image is " + std::to_string(img->width) + "x" + std::to_string(img->height) +
                         " but the calibration says " + std::to_string(K.width) + "x" +
                         std::to_string(K.height));
    }
    if (!st) {
      if (k == 0) return st.error();
      // A missing or corrupt right image: the frame goes on with cam1 absent.
      logger()->warn("{}: cam1 taken as absent", st.message());
      break;
    }
    *dest[k] = std::move(*img);
  }
  return out;
}

}  // namespace dsvio::io
