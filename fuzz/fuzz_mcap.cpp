// libFuzzer target: ROS 2 bags in MCAP (ros2bag/mcap_reader: records, chunks, lz4/zstd), their CDR
// messages (ros2bag/ros2_messages) and image conversions (ros2bag/ros2_image), through
// ros2bag/ros2_bag as `dsvio run --bag` opens them. Every image the index accepts is read back and
// converted; whatever decodes must have the size its head says.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "ros2bag/ros2_bag.hpp"
#include "ros2bag/ros2_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dsvio::fuzz::asFile(data, size);
  if (path.empty()) return 0;
  auto bag = dsvio::ros2::Ros2Bag::open(path);
  if (!bag) return 0;
  (void)(*bag)->describeTopics();
  (void)dsvio::ros2::chooseTopics(**bag, {});
  for (const dsvio::ros2::Ros2Topic& t : (*bag)->topics()) {
    for (const dsvio::ros2::Ros2ImageEntry& e : t.images) {
      auto bytes = (*bag)->read(e.ref);
      if (!bytes) continue;
      auto image = dsvio::ros2::imageToGray(e.head, bytes->data(), bytes->size(), "fuzz");
      if (!image) continue;
      if (e.head.kind == dsvio::ros2::ImageKind::kRaw &&
          (image->width != static_cast<int>(e.head.width) ||
           image->height != static_cast<int>(e.head.height))) {
        std::abort();
      }
      if (image->pixels.size() != static_cast<std::size_t>(image->width) * image->height) {
        std::abort();
      }
    }
  }
  return 0;
}
