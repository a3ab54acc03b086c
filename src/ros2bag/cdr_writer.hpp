// A writer of CDR, the byte layout ROS 2 serializes messages in, beside ros2bag/cdr.hpp's reader:
// little-endian with the 4-byte encapsulation header 00 01 00 00, each primitive aligned to its
// own size (at most 8) relative to the first byte after the header; strings as a uint32 length
// counting the terminating NUL, then the bytes and the NUL; sequences as a uint32 element count,
// then the elements; fixed-size arrays as their elements only.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace dsvio::ros2 {

class CdrWriter {
 public:
  CdrWriter();

  CdrWriter& u8(std::uint8_t v);
  CdrWriter& u32(std::uint32_t v);
  CdrWriter& i32(std::int32_t v);
  CdrWriter& f64(double v);
  CdrWriter& string(const std::string& s);
  // A sequence of bytes: the count, then the bytes.
  CdrWriter& bytes(const std::uint8_t* data, std::size_t size);
  // A sequence's element count (the elements follow, written by the caller).
  CdrWriter& sequenceLength(std::size_t count) { return u32(static_cast<std::uint32_t>(count)); }

  const std::vector<std::uint8_t>& data() const { return data_; }
  std::vector<std::uint8_t> take() { return std::move(data_); }

 private:
  void align(std::size_t alignment);
  void raw(std::uint64_t v, std::size_t bytes);

  std::vector<std::uint8_t> data_;
};

}  // namespace dsvio::ros2
