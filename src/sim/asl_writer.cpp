#include "sim/asl_writer.hpp"

#include <cstdio>
#include <system_error>

#include "core/log.hpp"
#include "io/calibration_yaml.hpp"
#include "io/png_codec.hpp"

namespace dsvio::sim {
namespace fs = std::filesystem;
namespace {

constexpr const char* kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
constexpr const char* kTruthHeader =
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
    "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
    "b_a_RS_S_z [m s^-2]\n";

// A text file written with stdio (C locale formatting, so bytes never depend on the user's locale
// settings: the apps never call setlocale).
class TextFile {
 public:
  explicit TextFile(const fs::path& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {}
  ~TextFile() {
    if (f_) std::fclose(f_);
  }
  TextFile(const TextFile&) = delete;
  TextFile& operator=(const TextFile&) = delete;
  std::FILE* get() { return f_; }
  Status close() {
    if (f_ == nullptr) return makeError(path_.string(), "cannot create file");
    const bool ok = std::ferror(f_) == 0 && std::fclose(f_) == 0;
    f_ = nullptr;
    return ok ? Status::ok() : Status(makeError(path_.string(), "write failed"));
  }

 private:
  fs::path path_;
  std::FILE* f_;
};

Status writeCameraCsv(const fs::path& path, const std::vector<TimeNs>& stamps) {
  TextFile f(path);
  if (f.get()) {
    std::fputs("#timestamp [ns],filename\n", f.get());
    for (TimeNs t : stamps) {
      std::fprintf(f.get(), "%lld,%lld.png\n", static_cast<long long>(t),
                   static_cast<long long>(t));
    }
  }
  return f.close();
}

Status writeImuCsv(const fs::path& path, const std::vector<ImuSample>& imu) {
  TextFile f(path);
  if (f.get()) {
    std::fputs(kImuHeader, f.get());
    for (const ImuSample& s : imu) {
      std::fprintf(f.get(), "%lld,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                   static_cast<long long>(s.t_ns), s.w_radps.x(), s.w_radps.y(), s.w_radps.z(),
                   s.a_mps2.x(), s.a_mps2.y(), s.a_mps2.z());
    }
  }
  return f.close();
}

Status writeTruthCsv(const fs::path& path, const std::vector<GroundTruthState>& truth) {
  TextFile f(path);
  if (f.get()) {
    std::fputs(kTruthHeader, f.get());
    Eigen::Vector4d q_prev(1, 0, 0, 0);  // w x y z; rows keep a continuous quaternion sign
    for (const GroundTruthState& s : truth) {
      const Eigen::Quaterniond& qh = s.pose.q_ItoG;
      Eigen::Vector4d q(qh.w(), qh.x(), qh.y(), qh.z());
      q.normalize();
      if (q.dot(q_prev) < 0.0) q = -q;
      q_prev = q;
      const Eigen::Vector3d& p = s.pose.p_IinG;
      const Eigen::Vector3d v = s.v_IinG.value_or(Eigen::Vector3d::Zero());
      const Eigen::Vector3d bg = s.b_g.value_or(Eigen::Vector3d::Zero());
      const Eigen::Vector3d ba = s.b_a.value_or(Eigen::Vector3d::Zero());
      std::fprintf(f.get(),
                   "%lld,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f,%.9f,%.9f,%.9f,%.12g,%.12g,%.12g,"
                   "%.12g,%.12g,%.12g\n",
                   static_cast<long long>(s.t_ns), p.x(), p.y(), p.z(), q[0], q[1], q[2], q[3],
                   v.x(), v.y(), v.z(), bg.x(), bg.y(), bg.z(), ba.x(), ba.y(), ba.z());
    }
  }
  return f.close();
}

Status writeBytes(const fs::path& path, const std::string& bytes) {
  TextFile f(path);
  if (f.get()) std::fwrite(bytes.data(), 1, bytes.size(), f.get());
  return f.close();
}

Error errorFromCode(const fs::path& path, const std::string& what, const std::error_code& ec) {
  return makeError(path.string(), what + ": " + ec.message());
}

}  // namespace

Expected<AslWriter> AslWriter::create(const fs::path& dir_in, bool overwrite) {
  fs::path dir = dir_in.lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "out/" -> "out"
  if (dir.empty()) return makeError("output", "the output folder name is empty");
  std::error_code ec;
  if (fs::exists(dir, ec) && !overwrite) {
    return makeError(dir.string(), "already exists (remove it or allow overwriting)");
  }
  AslWriter w;
  w.dir_ = dir;
  w.partial_ = dir.parent_path() / (dir.filename().string() + ".partial");
  w.overwrite_ = overwrite;
  fs::remove_all(w.partial_, ec);  // a stale run's leftovers
  if (ec) return errorFromCode(w.partial_, "cannot remove the stale partial folder", ec);
  for (const char* sub :
       {"mav0/cam0/data", "mav0/cam1/data", "mav0/imu0", "mav0/state_groundtruth_estimate0"}) {
    fs::create_directories(w.partial_ / sub, ec);
    if (ec) return errorFromCode(w.partial_ / sub, "cannot create folder", ec);
  }
  w.active_ = true;
  return w;
}

AslWriter::AslWriter(AslWriter&& other) noexcept
    : dir_(std::move(other.dir_)),
      partial_(std::move(other.partial_)),
      overwrite_(other.overwrite_),
      active_(other.active_) {
  stamps_[0] = std::move(other.stamps_[0]);
  stamps_[1] = std::move(other.stamps_[1]);
  verbatim_ = other.verbatim_;
  imu_csv_ = std::move(other.imu_csv_);
  truth_csv_ = std::move(other.truth_csv_);
  other.active_ = false;
}

AslWriter::~AslWriter() {
  if (!active_) return;
  std::error_code ec;
  fs::remove_all(partial_, ec);
}

Status AslWriter::writeImage(int camera, TimeNs t_ns, const ImageU8& image) {
  if (!active_) return makeError(dir_.string(), "writer is finished");
  if ((camera != 0 && camera != 1) || image.empty()) {
    return makeError(dir_.string(), "bad camera index or empty image");
  }
  const fs::path path = partial_ / "mav0" / (camera == 0 ? "cam0" : "cam1") / "data" /
                        (std::to_string(t_ns) + ".png");
  DSVIO_RETURN_IF_ERROR(io::writePng(path, image));
  stamps_[camera].push_back(t_ns);
  return Status::ok();
}

void AslWriter::setVerbatimCsv(std::string imu_csv, std::string truth_csv) {
  verbatim_ = true;
  imu_csv_ = std::move(imu_csv);
  truth_csv_ = std::move(truth_csv);
}

Status AslWriter::finish(const StereoRigCalibration& rig, double camera_rate_hz,
                         const std::vector<ImuSample>& imu,
                         const std::vector<GroundTruthState>& truth, const std::string& notes) {
  if (!active_) return makeError(dir_.string(), "writer is finished");
  const fs::path mav0 = partial_ / "mav0";
  DSVIO_RETURN_IF_ERROR(writeCameraCsv(mav0 / "cam0" / "data.csv", stamps_[0]));
  DSVIO_RETURN_IF_ERROR(writeCameraCsv(mav0 / "cam1" / "data.csv", stamps_[1]));
  const fs::path imu_csv = mav0 / "imu0" / "data.csv";
  const fs::path truth_csv = mav0 / "state_groundtruth_estimate0" / "data.csv";
  if (verbatim_) {
    DSVIO_RETURN_IF_ERROR(writeBytes(imu_csv, imu_csv_));
    DSVIO_RETURN_IF_ERROR(writeBytes(truth_csv, truth_csv_));
  } else {
    DSVIO_RETURN_IF_ERROR(writeImuCsv(imu_csv, imu));
    DSVIO_RETURN_IF_ERROR(writeTruthCsv(truth_csv, truth));
  }
  DSVIO_RETURN_IF_ERROR(io::writeEurocCalibration(mav0, rig, camera_rate_hz));
  DSVIO_RETURN_IF_ERROR(io::writeKalibrCamchain(partial_ / "camchain-imucam.yaml", rig));
  DSVIO_RETURN_IF_ERROR(io::writeKalibrImu(partial_ / "imu.yaml", rig));
  {
    TextFile f(partial_ / "simulation.txt");
    if (f.get()) std::fputs(notes.c_str(), f.get());
    DSVIO_RETURN_IF_ERROR(f.close());
  }
  // Publish: DIR appears only now, complete. An old DIR is moved aside first and removed after.
  std::error_code ec;
  fs::path old;
  if (fs::exists(dir_, ec)) {
    if (!overwrite_) return makeError(dir_.string(), "appeared while simulating; not replaced");
    old = dir_.parent_path() / (dir_.filename().string() + ".old");
    fs::remove_all(old, ec);
    fs::rename(dir_, old, ec);
    if (ec) return errorFromCode(dir_, "cannot move the existing folder aside", ec);
  }
  fs::rename(partial_, dir_, ec);
  if (ec) return errorFromCode(dir_, "cannot rename the finished output into place", ec);
  active_ = false;
  if (!old.empty()) {
    fs::remove_all(old, ec);
    if (ec)
      logger()->warn("{}: could not remove the replaced folder: {}", old.string(), ec.message());
  }
  return Status::ok();
}

}  // namespace dsvio::sim
