// Tiny EuRoC ASL datasets written from code into scratch folders (no big files in git), plus
// literal calibration texts as EuRoC and Kalibr print them.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "common/test_data.hpp"
#include "core/time.hpp"
#include "io/png_codec.hpp"

namespace dsvio::test {

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream f(path, std::ios::binary);
  f << text;
}

// An 8-bit gray or BGR cv::Mat as PNG, with the library's encoder: the tests do not link
// OpenCV's imgcodecs, whose ~140 shared libraries (GDAL...) every test process would map at start.
inline void writePngImage(const std::filesystem::path& path, const cv::Mat& img) {
  const Status s = io::writePng(path, img.data, img.cols, img.rows, img.channels(), img.step);
  ASSERT_TRUE(s.isOk()) << s.message();
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// EuRoC's published cam0 sensor.yaml (MH_01), optionally with another resolution/intrinsics.
inline std::string eurocCamYaml(int cam, const std::string& resolution = "[752, 480]",
                                const std::string& intrinsics = "") {
  const bool c0 = cam == 0;
  std::string s = "# General sensor definitions.\nsensor_type: camera\ncomment: VI-Sensor cam" +
                  std::to_string(cam) + " (MT9M034)\n\n# Sensor extrinsics wrt. the body-frame.\n";
  s += c0 ? "T_BS:\n  cols: 4\n  rows: 4\n"
            "  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n"
            "         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
            "        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n"
            "         0.0, 0.0, 0.0, 1.0]\n"
          : "T_BS:\n  cols: 4\n  rows: 4\n"
            "  data: [0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556,\n"
            "         0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024,\n"
            "        -0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038,\n"
            "         0.0, 0.0, 0.0, 1.0]\n";
  s += "\n# Camera specific definitions.\nrate_hz: 20\nresolution: " + resolution +
       "\ncamera_model: pinhole\n";
  if (intrinsics.empty()) {
    s += c0 ? "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
            : "intrinsics: [457.587, 456.134, 379.999, 255.238] #fu, fv, cu, cv\n";
  } else if (intrinsics != "omit") {
    s += "intrinsics: " + intrinsics + "\n";
  }
  s += "distortion_model: radial-tangential\n";
  s += c0 ? "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
          : "distortion_coefficients: [-0.28368365,  0.07451284, -0.00010473, -3.55590700e-05]\n";
  return s;
}

inline std::string eurocImuYaml() {
  return "#Default imu sensor yaml file\nsensor_type: imu\ncomment: VI-Sensor IMU (ADIS16448)\n\n"
         "# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n"
         "  data: [1.0, 0.0, 0.0, 0.0,\n         0.0, 1.0, 0.0, 0.0,\n"
         "         0.0, 0.0, 1.0, 0.0,\n         0.0, 0.0, 0.0, 1.0]\nrate_hz: 200\n\n"
         "# inertial sensor noise model parameters (static)\n"
         "gyroscope_noise_density: 1.6968e-04     # [ rad / s / sqrt(Hz) ]\n"
         "gyroscope_random_walk: 1.9393e-05       # [ rad / s^2 / sqrt(Hz) ]\n"
         "accelerometer_noise_density: 2.0000e-3  # [ m / s^2 / sqrt(Hz) ]\n"
         "accelerometer_random_walk: 3.0000e-3    # [ m / s^3 / sqrt(Hz) ]\n";
}

// EuRoC's calibration as Kalibr prints a camchain-imucam.yaml (T_cam_imu = T_BS^-1 of the
// sensor.yaml files above, computed independently of dsvio with Eigen and printed to 15 digits).
inline std::string kalibrCamchainEuroc(const std::string& cn_cnm1_tx = "-0.110073808127139") {
  return "cam0:\n"
         "  T_cam_imu:\n"
         "  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.0652229095355085]\n"
         "  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.0207063854927083]\n"
         "  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.00805460246002837]\n"
         "  - [0.0, 0.0, 0.0, 1.0]\n"
         "  cam_overlaps: [1]\n"
         "  camera_model: pinhole\n"
         "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
         "  distortion_model: radtan\n"
         "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
         "  resolution: [752, 480]\n"
         "  rostopic: /cam0/image_raw\n"
         "  timeshift_cam_imu: 0.0\n"
         "cam1:\n"
         "  T_cam_imu:\n"
         "  - [0.0125552670891, 0.999598781151, -0.0253898008918, -0.0449019806824887]\n"
         "  - [-0.999755099723, 0.0130119051815, 0.0179005838253, -0.0205697712589131]\n"
         "  - [0.0182237714554, 0.0251588363115, 0.999517347078, -0.00863813512603014]\n"
         "  - [0.0, 0.0, 0.0, 1.0]\n"
         "  T_cn_cnm1:\n"
         "  - [0.99999725647745, 0.00231206719242016, 0.000376008102350993, " +
         cn_cnm1_tx +
         "]\n"
         "  - [-0.00231713572328462, 0.999898048506528, 0.0140898358466973, "
         "0.000399121547014457]\n"
         "  - [-0.000343393120588828, -0.0140906684526704, 0.999900662638179, "
         "-0.000853702503351319]\n"
         "  - [0.0, 0.0, 0.0, 1.0]\n"
         "  cam_overlaps: [0]\n"
         "  camera_model: pinhole\n"
         "  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.5559070e-05]\n"
         "  distortion_model: radtan\n"
         "  intrinsics: [457.587, 456.134, 379.999, 255.238]\n"
         "  resolution: [752, 480]\n"
         "  rostopic: /cam1/image_raw\n"
         "  timeshift_cam_imu: 0.0\n";
}

inline std::string kalibrImuEuroc() {
  return "imu0:\n"
         "  T_i_b:\n  - [1.0, 0.0, 0.0, 0.0]\n  - [0.0, 1.0, 0.0, 0.0]\n"
         "  - [0.0, 0.0, 1.0, 0.0]\n  - [0.0, 0.0, 0.0, 1.0]\n"
         "  accelerometer_noise_density: 0.002\n"
         "  accelerometer_random_walk: 0.003\n"
         "  gyroscope_noise_density: 0.00016968\n"
         "  gyroscope_random_walk: 1.9393e-05\n"
         "  model: calibrated\n"
         "  rostopic: /imu0\n"
         "  time_offset: 0.0\n"
         "  update_rate: 200.0\n";
}

struct FixtureSpec {
  int frames = 6;
  int width = 40, height = 30;
  TimeNs t0_ns = 1'000'000'000'000;  // first image
  TimeNs frame_period_ns = 50'000'000;
  TimeNs imu_period_ns = 5'000'000;
  TimeNs imu_lead_ns = 100'000'000;  // IMU starts this long before the first image
  bool ground_truth = true;
};

// A small valid EuRoC folder (returns the folder holding mav0/). Images are a gradient with the
// frame index burnt in, so they are not blank.
inline std::filesystem::path writeFixtureDataset(const std::string& name,
                                                 const FixtureSpec& spec = {}) {
  const std::filesystem::path root = scratchDir("io_" + name);
  const std::filesystem::path mav0 = root / "mav0";
  const std::string res =
      "[" + std::to_string(spec.width) + ", " + std::to_string(spec.height) + "]";
  const std::string K = "[40.0, 40.0, " + std::to_string(spec.width / 2) + ".0, " +
                        std::to_string(spec.height / 2) + ".0]";
  for (int cam = 0; cam < 2; ++cam) {
    const auto dir = mav0 / ("cam" + std::to_string(cam));
    std::filesystem::create_directories(dir / "data");
    writeText(dir / "sensor.yaml", eurocCamYaml(cam, res, K));
    std::string csv = "#timestamp [ns],filename\n";
    for (int i = 0; i < spec.frames; ++i) {
      const TimeNs t = spec.t0_ns + i * spec.frame_period_ns;
      const std::string file = std::to_string(t) + ".png";
      csv += std::to_string(t) + "," + file + "\n";
      cv::Mat img(spec.height, spec.width, CV_8UC1);
      for (int y = 0; y < spec.height; ++y) {
        for (int x = 0; x < spec.width; ++x) {
          img.at<unsigned char>(y, x) =
              static_cast<unsigned char>((x * 5 + y * 3 + i * 7 + cam) % 256);
        }
      }
      writePngImage(dir / "data" / file, img);
    }
    writeText(dir / "data.csv", csv);
  }
  writeText(mav0 / "imu0" / "sensor.yaml", eurocImuYaml());
  std::string imu =
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  std::string gt =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
      "q_RS_y [], q_RS_z []\n";
  const TimeNs t_end = spec.t0_ns + (spec.frames - 1) * spec.frame_period_ns + spec.imu_lead_ns;
  char line[256];
  for (TimeNs t = spec.t0_ns - spec.imu_lead_ns; t <= t_end; t += spec.imu_period_ns) {
    const double s = nsToSec(t - spec.t0_ns);
    std::snprintf(line, sizeof(line), "%lld,%.6f,0.01,-0.02,9.81,0.1,%.6f\n",
                  static_cast<long long>(t), 0.1 * std::sin(s), 0.2 * std::cos(s));
    imu += line;
    std::snprintf(line, sizeof(line), "%lld,%.6f,1.0,0.5,1.0,0.0,0.0,0.0\n",
                  static_cast<long long>(t), 0.3 * s);
    gt += line;
  }
  writeText(mav0 / "imu0" / "data.csv", imu);
  if (spec.ground_truth) writeText(mav0 / "state_groundtruth_estimate0" / "data.csv", gt);
  return root;
}

// Replaces line `line_no` (1-based) of a text file.
inline void replaceLine(const std::filesystem::path& path, int line_no, const std::string& text) {
  std::ifstream in(path);
  std::string out, line;
  for (int i = 1; std::getline(in, line); ++i) out += (i == line_no ? text : line) + "\n";
  in.close();
  writeText(path, out);
}

inline bool isOneLine(const std::string& message) {
  return !message.empty() && message.find('\n') == std::string::npos;
}

}  // namespace dsvio::test
