#include "io/euroc_dataset.hpp"

#include <system_error>

#include "core/log.hpp"
#include "io/csv.hpp"
#include "io/yaml_util.hpp"

namespace dsvio::io {
namespace {

namespace fs = std::filesystem;

struct ImageEntry {
  TimeNs t_ns = 0;
  fs::path file;
  long line = 0;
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

Expected<std::vector<ImageEntry>> readImageList(const fs::path& cam_dir, bool lenient,
                                                std::vector<std::string>* warnings) {
  const fs::path csv = cam_dir / "data.csv";
  if (!isFile(csv))
    return makeError(csv.string(), "missing (image list of " + cam_dir.string() + ")");
  auto reader = CsvReader::open(csv);
  if (!reader) return reader.error();
  const CsvTable* table = &reader->table();  // where and header; rows are streamed
  std::vector<ImageEntry> entries;
  entries.reserve(CsvReader::countLines(csv));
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
    if (!entries.empty() && *t_ns <= entries.back().t_ns) {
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
    entries.push_back(ImageEntry{*t_ns, file, row.line});
  }
  DSVIO_RETURN_IF_ERROR(reader->status());
  if (missing > 0) {
    warnings->push_back(table->where + ": " + std::to_string(missing) +
                        " listed image file(s) missing (those frames will be skipped)");
  }
  if (entries.empty()) return makeError(table->where, "lists no images");
  return entries;
}

std::string unpairedWarning(const fs::path& csv, const std::vector<const ImageEntry*>& unpaired,
                            const char* other) {
  return csv.string() + ": " + std::to_string(unpaired.size()) + " frame(s) have no " + other +
         " frame with the same timestamp and are left out (first at line " +
         std::to_string(unpaired.front()->line) + ", t=" + std::to_string(unpaired.front()->t_ns) +
         " ns)";
}

// Optional T_BS of a ground-truth source; identity when there is no sensor.yaml.
Expected<Eigen::Isometry3d> groundTruthTbs(const fs::path& sensor_yaml) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!isFile(sensor_yaml)) return T;
  auto doc = yaml::loadFile(sensor_yaml);
  if (!doc) return doc.error();
  if (!yaml::has(doc->root, "T_BS")) return T;
  try {
    auto M = yaml::getMatrix4(*doc, doc->root, "T_BS", "T_BS");
    if (!M) return M.error();
    T.linear() = M->topLeftCorner<3, 3>();
    T.translation() = M->topRightCorner<3, 1>();
  } catch (const YAML::Exception& e) {
    return makeError(doc->where, "unexpected YAML structure: " + e.msg, e.mark.line + 1);
  }
  return T;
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
  // Both lists are strictly increasing: pair by a merge on identical timestamps.
  std::vector<const ImageEntry*> left_only, right_only;
  size_t i = 0, j = 0;
  while (i < left->size() || j < right->size()) {
    if (j == right->size() || (i < left->size() && (*left)[i].t_ns < (*right)[j].t_ns)) {
      left_only.push_back(&(*left)[i++]);
    } else if (i == left->size() || (*right)[j].t_ns < (*left)[i].t_ns) {
      right_only.push_back(&(*right)[j++]);
    } else {
      ds.frames_.push_back(StereoFrame{(*left)[i].t_ns, (*left)[i].file, (*right)[j].file});
      ++i, ++j;
    }
  }
  ds.cam0_only_ = left_only.size();
  ds.cam1_only_ = right_only.size();
  if (!left_only.empty()) {
    ds.warnings_.push_back(unpairedWarning(ds.mav0_ / "cam0" / "data.csv", left_only, "cam1"));
  }
  if (!right_only.empty()) {
    ds.warnings_.push_back(unpairedWarning(ds.mav0_ / "cam1" / "data.csv", right_only, "cam0"));
  }
  if (ds.frames_.empty()) {
    return makeError(ds.mav0_.string(), "cam0 and cam1 share no timestamp: no stereo frames");
  }

  const fs::path imu_csv = ds.mav0_ / "imu0" / "data.csv";
  if (!isFile(imu_csv)) return makeError(imu_csv.string(), "missing (IMU data)");
  auto imu = readEurocImu(imu_csv, options.lenient, &ds.warnings_);
  if (!imu) return imu.error();
  ds.imu_ = std::move(*imu);

  for (const char* source : {"state_groundtruth_estimate0", "mocap0", "vicon0"}) {
    const fs::path csv = ds.mav0_ / source / "data.csv";
    if (!isFile(csv)) continue;
    auto gt = readEurocGroundTruth(csv);
    if (!gt) return gt.error();
    ds.ground_truth_ = std::move(*gt);
    ds.ground_truth_file_ = csv;
    ds.ground_truth_form_ =
        ds.ground_truth_.front().v_IinG ? GroundTruthForm::kFull : GroundTruthForm::kPoseOnly;
    // Motion-capture poses are of the marker frame S; the body (= IMU) pose is T_GS * T_BS^-1.
    auto T_BS = groundTruthTbs(ds.mav0_ / source / "sensor.yaml");
    if (!T_BS) return T_BS.error();
    if (!T_BS->isApprox(Eigen::Isometry3d::Identity(), 1e-12)) {
      if (ds.ground_truth_form_ == GroundTruthForm::kPoseOnly) {
        const Eigen::Isometry3d T_StoB = *T_BS;
        for (GroundTruthState& s : ds.ground_truth_) {
          Eigen::Isometry3d T_StoG = Eigen::Isometry3d::Identity();
          T_StoG.linear() = s.pose.q_ItoG.toRotationMatrix();
          T_StoG.translation() = s.pose.p_IinG;
          const Eigen::Isometry3d T_BtoG = T_StoG * T_StoB.inverse();
          s.pose.q_ItoG = Eigen::Quaterniond(T_BtoG.linear()).normalized();
          s.pose.p_IinG = T_BtoG.translation();
        }
        ds.warnings_.push_back(csv.string() + ": poses moved from the " + source +
                               " marker to the body frame with its sensor.yaml T_BS");
      } else {
        ds.warnings_.push_back(csv.string() +
                               ": sensor.yaml T_BS is not identity and was not "
                               "applied to the 17-column states");
      }
    }
    break;
  }
  if (ds.ground_truth_.empty()) {
    ds.warnings_.push_back(ds.mav0_.string() +
                           ": no ground truth (no state_groundtruth_estimate0, mocap0 or vicon0 "
                           "data.csv)");
  }
  logger()->debug("opened {}: {} stereo frames, {} IMU samples, {} ground-truth rows",
                  ds.mav0_.string(), ds.frames_.size(), ds.imu_.size(), ds.ground_truth_.size());
  return ds;
}

Expected<StereoImages> EurocDataset::loadStereo(std::size_t index) const {
  if (index >= frames_.size()) {
    return makeError(mav0_.string(), "stereo frame " + std::to_string(index) + " out of range (" +
                                         std::to_string(frames_.size()) + " frames)");
  }
  const StereoFrame& f = frames_[index];
  StereoImages out;
  out.t_ns = f.t_ns;
  const std::pair<const fs::path*, const CameraIntrinsics*> cams[2] = {
      {&f.left, &calibration_.cam0}, {&f.right, &calibration_.cam1}};
  ImageU8* dest[2] = {&out.left, &out.right};
  for (int k = 0; k < 2; ++k) {
    auto img = readGrayImage(*cams[k].first);
    if (!img) return img.error();
    const CameraIntrinsics& K = *cams[k].second;
    if (img->width != K.width || img->height != K.height) {
      return makeError(cams[k].first->string(),
                       "image is " + std::to_string(img->width) + "x" +
                           std::to_string(img->height) + " but the calibration says " +
                           std::to_string(K.width) + "x" + std::to_string(K.height));
    }
    *dest[k] = std::move(*img);
  }
  return out;
}

}  // namespace dsvio::io
