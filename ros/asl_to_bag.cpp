// dsvio_asl_to_bag DIR FILE.bag [--calib camchain.yaml] [--lz4] [--overwrite]: a EuRoC ASL folder
// as a ROS1 bag (EuRoC topic names, mono8 images, header stamps = bag time), read through the
// same io::EurocDataset as `dsvio run --dataset`. Needs only the bag library, no ROS master.
#include <cstdio>
#include <string>

#include "io/euroc_dataset.hpp"
#include "rosbag/bag_writer.hpp"

int main(int argc, char** argv) {
  std::string dir, bag, calib;
  dsvio::bag::BagWriteOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--lz4") {
      options.lz4 = true;
    } else if (a == "--overwrite") {
      options.overwrite = true;
    } else if (a == "--calib" && i + 1 < argc) {
      calib = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: dsvio_asl_to_bag DIR FILE.bag [--calib camchain.yaml] [--lz4] "
          "[--overwrite]\n");
      return 0;
    } else if (dir.empty()) {
      dir = a;
    } else if (bag.empty()) {
      bag = a;
    } else {
      std::fprintf(stderr, "dsvio_asl_to_bag: error: unexpected argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (dir.empty() || bag.empty()) {
    std::fprintf(stderr, "dsvio_asl_to_bag: error: need DIR and FILE.bag (see --help)\n");
    return 2;
  }
  dsvio::io::EurocOpenOptions open;
  open.calibration.camchain = calib;
  const auto dataset = dsvio::io::EurocDataset::open(dir, open);
  if (!dataset) {
    std::fprintf(stderr, "dsvio_asl_to_bag: error: %s\n", dataset.message().c_str());
    return 1;
  }
  const auto written = dsvio::bag::writeBag(*dataset, bag, options);
  if (!written) {
    std::fprintf(stderr, "dsvio_asl_to_bag: error: %s\n", written.message().c_str());
    return 1;
  }
  std::printf("%s: %zu stereo frames, %zu IMU samples\n", bag.c_str(), written->frames,
              written->imu_samples);
  return 0;
}
