#!/usr/bin/env bash
# Installs everything dsvio needs to build and test on a bare Debian 12 machine (run as root).
# Debian packages only; nothing is downloaded at build or run time.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libopencv-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libpng-dev zlib1g-dev libdeflate-dev  # io/png_codec, io/png_gray8 (OpenCV imgcodecs is not linked)
  libzstd-dev liblz4-dev libsqlite3-dev libjpeg62-turbo-dev  # src/ros2bag: MCAP chunks, .db3, JPEG
  libgtest-dev libgmock-dev libbenchmark-dev
  libjxl-tools  # djxl, to unpack the real EuRoC subsets in ../shared/data
  clang libclang-rt-14-dev lld  # scripts/test_sanitizers.sh and scripts/fuzz.sh (ASan, UBSan, libFuzzer)
  # Optional ROS1 layer (src/rosbag, ros/): bag reading/writing, the node, and roscore for its test.
  librosbag-storage-dev libroscpp-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev ros-core
)
# Not installed: Debian's nodejs + npm (about 355 packages, 23 MB to download) for the one test
# fixture that writes MCAP bags with the public npm libraries (tests/ros2bag/npm_install.sh);
# without them those tests skip with the reason.
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
