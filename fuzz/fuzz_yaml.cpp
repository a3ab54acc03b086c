// libFuzzer target: the YAML readers: EuRoC sensor.yaml (camera and IMU), Kalibr camchain and
// imu.yaml, and the pipeline configuration (config/euroc.yaml schema, its `mode` preset) on
// arbitrary bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "io/calibration_yaml.hpp"
#include "io/config_schema.hpp"
#include "pipeline/odometry_config.hpp"
#include "pipeline/run_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dsvio::fuzz::asFile(data, size);
  if (path.empty()) return 0;
  using namespace dsvio::io;
  (void)readEurocCameraSensor(path);
  (void)readEurocImuSensor(path);
  (void)readKalibrImu(path);
  (void)readKalibrCamchain(path);
  dsvio::pipeline::OdometryConfig config;
  const ConfigSchema schema = dsvio::pipeline::configSchema(&config);
  (void)readConfigText(std::string(reinterpret_cast<const char*>(data), size), "fuzz", schema);
  (void)dsvio::pipeline::loadOdometryConfig(path);  // the file's `mode` preset and the checks too
  return 0;
}
