// EurocDataset's IMU and ground truth: read whole, or checked whole and then streamed
// (EurocOpenOptions::stream).
#include <system_error>

#include "io/euroc_dataset.hpp"
#include "io/euroc_rows.hpp"
#include "io/yaml_util.hpp"

namespace dsvio::io {
namespace {

namespace fs = std::filesystem;

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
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

// Motion-capture poses are of the marker frame S; the body (= IMU) pose is T_GS * T_BS^-1.
void markerToBody(const Eigen::Isometry3d& T_StoB, Pose* pose) {
  Eigen::Isometry3d T_StoG = Eigen::Isometry3d::Identity();
  T_StoG.linear() = pose->q_ItoG.toRotationMatrix();
  T_StoG.translation() = pose->p_IinG;
  const Eigen::Isometry3d T_BtoG = T_StoG * T_StoB.inverse();
  pose->q_ItoG = Eigen::Quaterniond(T_BtoG.linear()).normalized();
  pose->p_IinG = T_BtoG.translation();
}

}  // namespace

Status EurocDataset::openImuFile(const fs::path& csv) {
  if (!isFile(csv)) return makeError(csv.string(), "missing (IMU data)");
  if (!stream_) {
    auto imu = readEurocImu(csv, lenient_, &warnings_);
    if (!imu) return imu.error();
    imu_ = std::move(*imu);
    return Status::ok();
  }
  auto reader = EurocImuReader::open(csv, lenient_);
  if (!reader) return reader.error();
  ImuSample sample;
  for (bool done = false; !done;) DSVIO_RETURN_IF_ERROR((*reader)->next(&sample, &done));
  warnings_.insert(warnings_.end(), (*reader)->warnings().begin(), (*reader)->warnings().end());
  return Status::ok();
}

Status EurocDataset::openGroundTruthFile(const fs::path& csv, const char* source) {
  GroundTruthState first;
  if (stream_) {
    auto reader = EurocGroundTruthReader::open(csv);
    if (!reader) return reader.error();
    GroundTruthState row;
    for (bool done = false; !done;) {
      DSVIO_RETURN_IF_ERROR(reader->next(&row, &done));
      if (!done && reader->count() == 1) first = row;
    }
    ground_truth_rows_ = reader->count();
  } else {
    auto gt = readEurocGroundTruth(csv);
    if (!gt) return gt.error();
    ground_truth_ = std::move(*gt);
    ground_truth_rows_ = ground_truth_.size();
    first = ground_truth_.front();
  }
  ground_truth_file_ = csv;
  ground_truth_form_ = first.v_IinG ? GroundTruthForm::kFull : GroundTruthForm::kPoseOnly;
  auto T_BS = groundTruthTbs(csv.parent_path() / "sensor.yaml");
  if (!T_BS) return T_BS.error();
  if (T_BS->isApprox(Eigen::Isometry3d::Identity(), 1e-12)) return Status::ok();
  if (ground_truth_form_ == GroundTruthForm::kPoseOnly) {
    T_StoB_ = *T_BS;
    for (GroundTruthState& s : ground_truth_) markerToBody(*T_StoB_, &s.pose);
    warnings_.push_back(csv.string() + ": poses moved from the " + source +
                        " marker to the body frame with its sensor.yaml T_BS");
  } else {
    warnings_.push_back(csv.string() +
                        ": sensor.yaml T_BS is not identity and was not "
                        "applied to the 17-column states");
  }
  return Status::ok();
}

Expected<std::unique_ptr<ImuStream>> EurocDataset::openImu() const {
  if (!stream_) return std::unique_ptr<ImuStream>(std::make_unique<VectorImuStream>(imu_));
  auto reader = EurocImuReader::open(mav0_ / "imu0" / "data.csv", lenient_);
  if (!reader) return reader.error();
  return std::unique_ptr<ImuStream>(std::move(*reader));
}

Expected<std::vector<StampedPose>> EurocDataset::groundTruthPoses(
    const std::vector<TimeNs>& stamps) const {
  if (!stream_) return StereoSequence::groundTruthPoses(stamps);
  std::vector<StampedPose> out;
  if (ground_truth_rows_ == 0) return out;
  auto reader = EurocGroundTruthReader::open(ground_truth_file_);
  if (!reader) return reader.error();
  // One pass: a row is kept when it is the first at or after some stamp, its predecessor when
  // that stamp falls strictly between them; the first and last rows always.
  std::size_t k = 0;
  StampedPose previous;
  bool have_previous = false, previous_kept = false;
  const auto keep = [&out](const StampedPose& p) {
    if (out.empty() || out.back().t_ns < p.t_ns) out.push_back(p);
  };
  for (;;) {
    GroundTruthState row;
    bool done = false;
    DSVIO_RETURN_IF_ERROR(reader->next(&row, &done));
    if (done) break;
    StampedPose pose{row.t_ns, row.pose};
    if (T_StoB_ && ground_truth_form_ == GroundTruthForm::kPoseOnly)
      markerToBody(*T_StoB_, &pose.pose);
    bool keep_this = !have_previous, keep_previous = false;
    for (; k < stamps.size() && stamps[k] <= pose.t_ns; ++k) {
      keep_this = true;
      keep_previous = keep_previous || (have_previous && stamps[k] < pose.t_ns);
    }
    if (keep_previous && !previous_kept) keep(previous);
    if (keep_this) keep(pose);
    previous = pose;
    previous_kept = keep_this;
    have_previous = true;
  }
  if (have_previous) keep(previous);
  return out;
}

}  // namespace dsvio::io
