// EuRoC sensor.yaml reading and writing (see calibration_yaml.hpp).
#include <cstdio>
#include <system_error>

#include "core/text_file.hpp"
#include "io/calibration_yaml.hpp"
#include "io/yaml_util.hpp"

namespace dsvio::io {
namespace {

Eigen::Isometry3d toIsometry(const Eigen::Matrix4d& T) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = T.topLeftCorner<3, 3>();
  iso.translation() = T.topRightCorner<3, 1>();
  return iso;
}

std::string commentOf(const yaml::Doc& doc) {
  if (!yaml::has(doc.root, "comment") || !doc.root["comment"].IsScalar()) return "";
  return doc.root["comment"].Scalar();
}

std::string eurocDistortionName(DistortionModel m) {
  return m == DistortionModel::kRadtan ? "radial-tangential" : toString(m);
}

std::string list(const double* v, int n, const char* separator = ", ") {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? separator : "") + formatDoubleRoundTrip(v[i]);
  return s + "]";
}

std::string tBsBlock(const Eigen::Isometry3d& T_BS) {
  const Eigen::Matrix4d M = T_BS.matrix();
  std::string s = "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      s += formatDoubleRoundTrip(M(r, c));
      if (r < 3 || c < 3) s += (c < 3) ? ", " : ",\n         ";
    }
  }
  return s + "]\n";
}

std::string oneLine(const std::string& text) {  // a comment must not break the YAML
  std::string s;
  for (char c : text) s += (c == '\n' || c == '\r') ? ' ' : c;
  return s;
}

}  // namespace

Expected<EurocCameraSensor> readEurocCameraSensor(const std::filesystem::path& sensor_yaml) {
  auto doc = yaml::loadFile(sensor_yaml);
  if (!doc) return doc.error();
  try {
    EurocCameraSensor cam;
    auto T = yaml::getMatrix4(*doc, doc->root, "T_BS", "T_BS");
    if (!T) return T.error();
    cam.T_BS = toIsometry(*T);
    if (yaml::has(doc->root, "rate_hz")) {
      auto rate = yaml::getDouble(*doc, doc->root, "rate_hz", "rate_hz");
      if (!rate) return rate.error();
      cam.rate_hz = *rate;
    }
    auto K = yaml::getIntrinsics(*doc, doc->root, "", "distortion_coefficients");
    if (!K) return K.error();
    cam.intrinsics = *K;
    cam.comment = commentOf(*doc);
    return cam;
  } catch (const YAML::Exception& e) {  // defensive: yaml-cpp throws on odd node shapes
    return makeError(doc->where, "unexpected YAML structure: " + e.msg, e.mark.line + 1);
  }
}

Expected<EurocImuSensor> readEurocImuSensor(const std::filesystem::path& sensor_yaml) {
  auto doc = yaml::loadFile(sensor_yaml);
  if (!doc) return doc.error();
  try {
    EurocImuSensor imu;
    auto T = yaml::getMatrix4(*doc, doc->root, "T_BS", "T_BS");
    if (!T) return T.error();
    imu.T_BS = toIsometry(*T);
    auto rate = yaml::getDouble(*doc, doc->root, "rate_hz", "rate_hz");
    if (!rate) return rate.error();
    imu.rate_hz = *rate;
    const std::pair<const char*, double*> fields[] = {
        {"gyroscope_noise_density", &imu.noise.gyro_noise_density},
        {"gyroscope_random_walk", &imu.noise.gyro_random_walk},
        {"accelerometer_noise_density", &imu.noise.accel_noise_density},
        {"accelerometer_random_walk", &imu.noise.accel_random_walk}};
    for (const auto& [key, out] : fields) {
      auto v = yaml::getDouble(*doc, doc->root, key, key);
      if (!v) return v.error();
      *out = *v;
    }
    imu.comment = commentOf(*doc);
    return imu;
  } catch (const YAML::Exception& e) {
    return makeError(doc->where, "unexpected YAML structure: " + e.msg, e.mark.line + 1);
  }
}

Expected<StereoRigCalibration> readEurocCalibration(const std::filesystem::path& cam0_yaml,
                                                    const std::filesystem::path& cam1_yaml,
                                                    const std::filesystem::path& imu0_yaml) {
  auto cam0 = readEurocCameraSensor(cam0_yaml);
  if (!cam0) return cam0.error();
  auto cam1 = readEurocCameraSensor(cam1_yaml);
  if (!cam1) return cam1.error();
  auto imu = readEurocImuSensor(imu0_yaml);
  if (!imu) return imu.error();
  StereoRigCalibration rig;
  rig.cam0 = cam0->intrinsics;
  rig.cam1 = cam1->intrinsics;
  // p_I = T_BS(imu)^-1 * p_B and p_B = T_BS(cam) * p_C.
  const Eigen::Isometry3d T_BtoI = imu->T_BS.inverse();
  rig.T_C0toI = T_BtoI * cam0->T_BS;
  rig.T_C1toI = T_BtoI * cam1->T_BS;
  rig.imu_noise = imu->noise;
  rig.imu_rate_hz = imu->rate_hz;
  rig.timeshift_cam_imu_ns = 0;
  DSVIO_RETURN_IF_ERROR(validate(
      rig, cam0_yaml.parent_path().parent_path().string() + " (cam0/cam1/imu0 sensor.yaml)"));
  return rig;
}

Expected<StereoRigCalibration> readEurocCalibration(const std::filesystem::path& mav0_dir) {
  return readEurocCalibration(mav0_dir / "cam0" / "sensor.yaml", mav0_dir / "cam1" / "sensor.yaml",
                              mav0_dir / "imu0" / "sensor.yaml");
}

Status writeEurocSensorYaml(const std::filesystem::path& path, const EurocCameraSensor& camera) {
  const CameraIntrinsics& K = camera.intrinsics;
  int n_intrinsics = 0;
  const std::array<double, 6> f = kalibrIntrinsics(K, &n_intrinsics);
  // EuRoC's files always carry 4 distortion numbers (zeros for none); fov has its one.
  const int n_coeffs = K.distortion == DistortionModel::kFov ? 1 : 4;
  std::string s = "# General sensor definitions.\nsensor_type: camera\n";
  s += "comment: " + oneLine(camera.comment.empty() ? "camera" : camera.comment) + "\n\n";
  s += "# Sensor extrinsics wrt. the body-frame.\n" + tBsBlock(camera.T_BS) + "\n";
  s += "# Camera specific definitions.\n";
  s += "rate_hz: " + formatDoubleRoundTrip(camera.rate_hz) + "\n";
  s += "resolution: [" + std::to_string(K.width) + ", " + std::to_string(K.height) + "]\n";
  s += "camera_model: " + toString(K.projection) + "\n";
  s += "intrinsics: " + list(f.data(), n_intrinsics) +
       (K.projection == ProjectionModel::kPinhole ? " #fu, fv, cu, cv\n" : "\n");
  s += "distortion_model: " + eurocDistortionName(K.distortion) + "\n";
  s += "distortion_coefficients: " + list(K.coeffs.data(), n_coeffs) + "\n";
  return writeFileAtomically(path, s);
}

Status writeEurocSensorYaml(const std::filesystem::path& path, const EurocImuSensor& imu) {
  std::string s = "#Default imu sensor yaml file\nsensor_type: imu\n";
  s += "comment: " + oneLine(imu.comment.empty() ? "IMU" : imu.comment) + "\n\n";
  s += "# Sensor extrinsics wrt. the body-frame.\n" + tBsBlock(imu.T_BS);
  s += "rate_hz: " + formatDoubleRoundTrip(imu.rate_hz) + "\n\n";
  s += "# inertial sensor noise model parameters (static)\n";
  s += "gyroscope_noise_density: " + formatDoubleRoundTrip(imu.noise.gyro_noise_density) +
       "     # [ rad / s / sqrt(Hz) ]   ( gyro \"white noise\" )\n";
  s += "gyroscope_random_walk: " + formatDoubleRoundTrip(imu.noise.gyro_random_walk) +
       "       # [ rad / s^2 / sqrt(Hz) ] ( gyro bias diffusion )\n";
  s += "accelerometer_noise_density: " + formatDoubleRoundTrip(imu.noise.accel_noise_density) +
       "  # [ m / s^2 / sqrt(Hz) ]   ( accel \"white noise\" )\n";
  s += "accelerometer_random_walk: " + formatDoubleRoundTrip(imu.noise.accel_random_walk) +
       "    # [ m / s^3 / sqrt(Hz) ].  ( accel bias diffusion )\n";
  return writeFileAtomically(path, s);
}

Status writeEurocCalibration(const std::filesystem::path& mav0_dir, const StereoRigCalibration& rig,
                             double camera_rate_hz) {
  for (const char* sub : {"cam0", "cam1", "imu0"}) {
    std::error_code ec;
    std::filesystem::create_directories(mav0_dir / sub, ec);
    if (ec) return makeError((mav0_dir / sub).string(), "cannot create folder: " + ec.message());
  }
  EurocCameraSensor cam0{rig.cam0, rig.T_C0toI, camera_rate_hz, "cam0"};
  EurocCameraSensor cam1{rig.cam1, rig.T_C1toI, camera_rate_hz, "cam1"};
  EurocImuSensor imu{rig.imu_noise, Eigen::Isometry3d::Identity(), rig.imu_rate_hz, "imu0"};
  DSVIO_RETURN_IF_ERROR(writeEurocSensorYaml(mav0_dir / "cam0" / "sensor.yaml", cam0));
  DSVIO_RETURN_IF_ERROR(writeEurocSensorYaml(mav0_dir / "cam1" / "sensor.yaml", cam1));
  return writeEurocSensorYaml(mav0_dir / "imu0" / "sensor.yaml", imu);
}

}  // namespace dsvio::io
