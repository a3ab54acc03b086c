// Kalibr camchain-imucam.yaml / imu.yaml reading and writing, and the dataset's loading order
// (see calibration_yaml.hpp).
#include <cmath>

#include "core/rotation.hpp"
#include "core/text_file.hpp"
#include "io/calibration_yaml.hpp"
#include "io/yaml_util.hpp"

namespace dsvio::io {
namespace {

constexpr double kMaxInconsistency_m = 1e-3;
constexpr double kMaxInconsistency_deg = 0.1;

Eigen::Isometry3d toIsometry(const Eigen::Matrix4d& T) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = T.topLeftCorner<3, 3>();
  iso.translation() = T.topRightCorner<3, 1>();
  return iso;
}

struct KalibrCamera {
  CameraIntrinsics intrinsics;
  std::optional<Eigen::Isometry3d> T_cam_imu;  // p_C = T_cam_imu * p_I
  std::optional<Eigen::Isometry3d> T_cn_cnm1;  // p_Cn = T_cn_cnm1 * p_Cn-1
  TimeNs timeshift_cam_imu_ns = 0;
};

Expected<KalibrCamera> readCamera(const yaml::Doc& doc, const std::string& name) {
  auto node = yaml::child(doc, doc.root, name, name);
  if (!node) return node.error();
  KalibrCamera cam;
  auto K = yaml::getIntrinsics(doc, *node, name + ".", "distortion_coeffs");
  if (!K) return K.error();
  cam.intrinsics = *K;
  for (const auto& [key, out] :
       {std::pair{"T_cam_imu", &cam.T_cam_imu}, std::pair{"T_cn_cnm1", &cam.T_cn_cnm1}}) {
    if (!yaml::has(*node, key)) continue;
    auto T = yaml::getMatrix4(doc, *node, key, name + "." + key);
    if (!T) return T.error();
    *out = toIsometry(*T);
  }
  if (yaml::has(*node, "timeshift_cam_imu")) {
    auto text = yaml::getString(doc, *node, "timeshift_cam_imu", name + ".timeshift_cam_imu");
    if (!text) return text.error();
    const auto ns = parseSecondsToNs(*text);  // exact for plain decimals
    if (!ns) {
      return makeError(doc.where, "'" + name + ".timeshift_cam_imu' is not a time in seconds");
    }
    cam.timeshift_cam_imu_ns = *ns;
  }
  return cam;
}

std::string row(const Eigen::Matrix4d& M, int r) {
  std::string s = "  - [";
  for (int c = 0; c < 4; ++c) s += (c ? ", " : "") + formatDoubleRoundTrip(M(r, c));
  return s + "]\n";
}

std::string matrixBlock(const std::string& key, const Eigen::Isometry3d& T) {
  std::string s = "  " + key + ":\n";
  for (int r = 0; r < 4; ++r) s += row(T.matrix(), r);
  return s;
}

std::string list(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + formatDoubleRoundTrip(v[i]);
  return s + "]";
}

// Kalibr (Python yaml.dump) writes keys sorted, matrices as lists of rows.
std::string cameraBlock(const std::string& name, const CameraIntrinsics& K,
                        const Eigen::Isometry3d& T_cam_imu, const Eigen::Isometry3d* T_cn_cnm1,
                        int overlap, TimeNs timeshift_ns) {
  int n_intrinsics = 0;
  const std::array<double, 6> f = kalibrIntrinsics(K, &n_intrinsics);
  std::string s = name + ":\n" + matrixBlock("T_cam_imu", T_cam_imu);
  if (T_cn_cnm1) s += matrixBlock("T_cn_cnm1", *T_cn_cnm1);
  s += "  cam_overlaps: [" + std::to_string(overlap) + "]\n";
  s += "  camera_model: " + toString(K.projection) + "\n";
  s += "  distortion_coeffs: " + list(K.coeffs.data(), distortionCoeffCount(K.distortion)) + "\n";
  s += "  distortion_model: " + toString(K.distortion) + "\n";
  s += "  intrinsics: " + list(f.data(), n_intrinsics) + "\n";
  s += "  resolution: [" + std::to_string(K.width) + ", " + std::to_string(K.height) + "]\n";
  s += "  rostopic: /" + name + "/image_raw\n";
  s += "  timeshift_cam_imu: " + formatDoubleRoundTrip(nsToSec(timeshift_ns)) + "\n";
  return s;
}

}  // namespace

Expected<KalibrImu> readKalibrImu(const std::filesystem::path& imu_yaml) {
  auto doc = yaml::loadFile(imu_yaml);
  if (!doc) return doc.error();
  try {
    auto imu0 = yaml::child(*doc, doc->root, "imu0", "imu0");
    if (!imu0) return imu0.error();
    KalibrImu imu;
    const std::pair<const char*, double*> fields[] = {
        {"accelerometer_noise_density", &imu.noise.accel_noise_density},
        {"accelerometer_random_walk", &imu.noise.accel_random_walk},
        {"gyroscope_noise_density", &imu.noise.gyro_noise_density},
        {"gyroscope_random_walk", &imu.noise.gyro_random_walk},
        {"update_rate", &imu.update_rate_hz}};
    for (const auto& [key, out] : fields) {
      auto v = yaml::getDouble(*doc, *imu0, key, std::string("imu0.") + key);
      if (!v) return v.error();
      *out = *v;
    }
    if (yaml::has(*imu0, "T_i_b")) {
      auto T = yaml::getMatrix4(*doc, *imu0, "T_i_b", "imu0.T_i_b");
      if (!T) return T.error();
      imu.T_i_b = toIsometry(*T);
    }
    return imu;
  } catch (const YAML::Exception& e) {
    return makeError(doc->where, "unexpected YAML structure: " + e.msg, e.mark.line + 1);
  }
}

Expected<StereoRigCalibration> readKalibrCamchain(const std::filesystem::path& camchain_yaml) {
  auto doc = yaml::loadFile(camchain_yaml);
  if (!doc) return doc.error();
  try {
    auto cam0 = readCamera(*doc, "cam0");
    if (!cam0) return cam0.error();
    auto cam1 = readCamera(*doc, "cam1");
    if (!cam1) return cam1.error();
    if (!cam0->T_cam_imu) return makeError(doc->where, "missing key 'cam0.T_cam_imu'");
    if (!cam1->T_cam_imu && !cam1->T_cn_cnm1) {
      return makeError(doc->where, "missing key 'cam1.T_cam_imu' (or 'cam1.T_cn_cnm1')");
    }
    StereoRigCalibration rig;
    rig.cam0 = cam0->intrinsics;
    rig.cam1 = cam1->intrinsics;
    rig.T_C0toI = cam0->T_cam_imu->inverse();
    rig.timeshift_cam_imu_ns = cam0->timeshift_cam_imu_ns;
    // p_I = T_C0toI * T_cn_cnm1^-1 * p_C1
    std::optional<Eigen::Isometry3d> T_C1toI_chain;
    if (cam1->T_cn_cnm1) T_C1toI_chain = rig.T_C0toI * cam1->T_cn_cnm1->inverse();
    if (cam1->T_cam_imu) {
      rig.T_C1toI = cam1->T_cam_imu->inverse();
      if (T_C1toI_chain) {
        const Eigen::Isometry3d d = T_C1toI_chain->inverse() * rig.T_C1toI;
        const double dp_m = d.translation().norm();
        const double dr_deg = logSO3(d.linear()).norm() * kRadToDeg;
        if (dp_m > kMaxInconsistency_m || dr_deg > kMaxInconsistency_deg) {
          return makeError(doc->where,
                           "inconsistent calibration: cam1.T_cam_imu and cam1.T_cn_cnm1 * "
                           "cam0.T_cam_imu differ by " +
                               std::to_string(dp_m * 1e3) + " mm / " + std::to_string(dr_deg) +
                               " deg");
        }
      }
    } else {
      rig.T_C1toI = *T_C1toI_chain;
    }
    return rig;
  } catch (const YAML::Exception& e) {
    return makeError(doc->where, "unexpected YAML structure: " + e.msg, e.mark.line + 1);
  }
}

Expected<StereoRigCalibration> readKalibrCalibration(const std::filesystem::path& camchain_yaml,
                                                     const std::filesystem::path& imu_yaml) {
  auto rig = readKalibrCamchain(camchain_yaml);
  if (!rig) return rig.error();
  auto imu = readKalibrImu(imu_yaml);
  if (!imu) return imu.error();
  rig->imu_noise = imu->noise;
  rig->imu_rate_hz = imu->update_rate_hz;
  DSVIO_RETURN_IF_ERROR(validate(*rig, camchain_yaml.string()));
  return rig;
}

Status writeKalibrCamchain(const std::filesystem::path& path, const StereoRigCalibration& rig) {
  const Eigen::Isometry3d T_C0toC1 = rig.T_C0toC1();
  std::string s =
      cameraBlock("cam0", rig.cam0, rig.T_C0toI.inverse(), nullptr, 1, rig.timeshift_cam_imu_ns);
  s += cameraBlock("cam1", rig.cam1, rig.T_C1toI.inverse(), &T_C0toC1, 0, rig.timeshift_cam_imu_ns);
  return writeFileAtomically(path, s);
}

Status writeKalibrImu(const std::filesystem::path& path, const StereoRigCalibration& rig) {
  const ImuNoise& n = rig.imu_noise;
  std::string s = "imu0:\n";
  s += matrixBlock("T_i_b", Eigen::Isometry3d::Identity());
  s += "  accelerometer_noise_density: " + formatDoubleRoundTrip(n.accel_noise_density) + "\n";
  s += "  accelerometer_random_walk: " + formatDoubleRoundTrip(n.accel_random_walk) + "\n";
  s += "  gyroscope_noise_density: " + formatDoubleRoundTrip(n.gyro_noise_density) + "\n";
  s += "  gyroscope_random_walk: " + formatDoubleRoundTrip(n.gyro_random_walk) + "\n";
  s += "  model: calibrated\n  rostopic: /imu0\n  time_offset: 0.0\n";
  s += "  update_rate: " + formatDoubleRoundTrip(rig.imu_rate_hz) + "\n";
  return writeFileAtomically(path, s);
}

Expected<LoadedCalibration> loadCalibration(const std::filesystem::path& mav0_dir,
                                            const CalibrationFiles& files) {
  if (files.camchain.empty()) {
    auto rig = readEurocCalibration(mav0_dir);
    if (!rig) return rig.error();
    return LoadedCalibration{*rig, (mav0_dir / "{cam0,cam1,imu0}/sensor.yaml").string()};
  }
  std::filesystem::path imu_yaml = files.imu_yaml;
  if (imu_yaml.empty()) {
    const std::string name = files.camchain.filename().string();
    const std::string suffix = "camchain-imucam.yaml";
    std::vector<std::filesystem::path> candidates;
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      candidates.push_back(files.camchain.parent_path() /
                           (name.substr(0, name.size() - suffix.size()) + "imu.yaml"));
    }
    candidates.push_back(files.camchain.parent_path() / "imu.yaml");
    for (const auto& c : candidates) {
      if (std::filesystem::is_regular_file(c)) {
        imu_yaml = c;
        break;
      }
    }
  }
  if (!imu_yaml.empty()) {
    auto rig = readKalibrCalibration(files.camchain, imu_yaml);
    if (!rig) return rig.error();
    return LoadedCalibration{*rig, files.camchain.string() + " + " + imu_yaml.string()};
  }
  // No Kalibr imu.yaml: the dataset's own IMU noise model is the best remaining source.
  const std::filesystem::path imu_sensor = mav0_dir / "imu0" / "sensor.yaml";
  if (!std::filesystem::is_regular_file(imu_sensor)) {
    return makeError(files.camchain.string(),
                     "no IMU noise file: pass a Kalibr imu.yaml (none beside the camchain, no " +
                         imu_sensor.string() + ")");
  }
  auto rig = readKalibrCamchain(files.camchain);
  if (!rig) return rig.error();
  auto imu = readEurocImuSensor(imu_sensor);
  if (!imu) return imu.error();
  rig->imu_noise = imu->noise;
  rig->imu_rate_hz = imu->rate_hz;
  DSVIO_RETURN_IF_ERROR(validate(*rig, files.camchain.string()));
  return LoadedCalibration{*rig, files.camchain.string() + " + " + imu_sensor.string()};
}

}  // namespace dsvio::io
