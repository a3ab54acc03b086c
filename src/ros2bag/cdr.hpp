// A reader of CDR, the byte layout ROS 2 serializes messages in: a 4-byte encapsulation header
// (00 01 little-endian, 00 00 big-endian; then two option bytes) and the fields in order, each
// primitive aligned to its own size (at most 8) relative to the first byte after the header;
// strings are a uint32 length counting the terminating NUL, then the bytes; sequences a uint32
// element count, then the elements. Every read checks the bounds: a short or garbled payload gives
// an error value, never a read past the end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/status.hpp"

namespace dsvio::ros2 {

class CdrReader {
 public:
  // Checks the encapsulation header of `size` bytes at `data` (not copied: they must outlive the
  // reader). `where` names the message in errors (e.g. "bag.mcap: topic /imu").
  static Expected<CdrReader> open(const std::uint8_t* data, std::size_t size, std::string where);

  Expected<std::uint8_t> readU8();
  Expected<std::uint32_t> readU32();
  Expected<std::int32_t> readI32();
  Expected<double> readF64();
  Expected<std::string> readString();
  // The element count of a sequence of bytes, leaving the reader at its first byte; the bytes are
  // checked to be there (skip them with skip() or take them with position()).
  Expected<std::uint32_t> readByteSequenceLength();
  Status skip(std::size_t bytes);

  // Offset of the next byte from the start of the buffer (header included).
  std::size_t position() const { return pos_; }
  std::size_t size() const { return size_; }
  const std::uint8_t* data() const { return data_; }

 private:
  CdrReader(const std::uint8_t* data, std::size_t size, bool little_endian, std::string where);
  Status align(std::size_t alignment);
  Status need(std::size_t bytes, const char* what);
  std::uint64_t readRaw(std::size_t bytes);  // after align and need

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 4;  // after the encapsulation header
  bool little_endian_;
  std::string where_;
};

}  // namespace dsvio::ros2
