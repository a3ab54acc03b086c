#include "ros2bag/cdr.hpp"

#include <cstring>
#include <utility>

namespace dsvio::ros2 {
namespace {
constexpr std::size_t kHeaderBytes = 4;
}

CdrReader::CdrReader(const std::uint8_t* data, std::size_t size, bool little_endian,
                     std::string where)
    : data_(data), size_(size), little_endian_(little_endian), where_(std::move(where)) {}

Expected<CdrReader> CdrReader::open(const std::uint8_t* data, std::size_t size, std::string where) {
  if (size < kHeaderBytes) {
    return makeError(where, "CDR payload of " + std::to_string(size) +
                                " bytes is shorter than its 4-byte encapsulation header");
  }
  // Plain CDR (XCDR1) only: 00 00 big-endian, 00 01 little-endian.
  if (data[0] != 0 || data[1] > 1) {
    return makeError(where, "unknown CDR encapsulation " + std::to_string(data[0]) + " " +
                                std::to_string(data[1]) + " (expected 00 01 or 00 00)");
  }
  return CdrReader(data, size, data[1] == 1, std::move(where));
}

Status CdrReader::align(std::size_t alignment) {
  const std::size_t offset = (pos_ - kHeaderBytes) % alignment;
  if (offset == 0) return Status::ok();
  return skip(alignment - offset);
}

Status CdrReader::need(std::size_t bytes, const char* what) {
  if (bytes > size_ - pos_) {
    return makeError(where_, std::string("CDR payload ends inside ") + what + " (needs " +
                                 std::to_string(bytes) + " bytes at offset " +
                                 std::to_string(pos_) + " of " + std::to_string(size_) + ")");
  }
  return Status::ok();
}

Status CdrReader::skip(std::size_t bytes) {
  DSVIO_RETURN_IF_ERROR(need(bytes, "a field"));
  pos_ += bytes;
  return Status::ok();
}

std::uint64_t CdrReader::readRaw(std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) {
    const std::uint64_t b = data_[pos_ + i];
    v |= little_endian_ ? b << (8 * i) : b << (8 * (bytes - 1 - i));
  }
  pos_ += bytes;
  return v;
}

Expected<std::uint8_t> CdrReader::readU8() {
  DSVIO_RETURN_IF_ERROR(need(1, "a uint8"));
  return static_cast<std::uint8_t>(readRaw(1));
}

Expected<std::uint32_t> CdrReader::readU32() {
  DSVIO_RETURN_IF_ERROR(align(4));
  DSVIO_RETURN_IF_ERROR(need(4, "a uint32"));
  return static_cast<std::uint32_t>(readRaw(4));
}

Expected<std::int32_t> CdrReader::readI32() {
  auto u = readU32();
  if (!u) return u.error();
  return static_cast<std::int32_t>(*u);
}

Expected<double> CdrReader::readF64() {
  DSVIO_RETURN_IF_ERROR(align(8));
  DSVIO_RETURN_IF_ERROR(need(8, "a float64"));
  const std::uint64_t bits = readRaw(8);
  double v = 0;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

Expected<std::string> CdrReader::readString() {
  auto length = readU32();
  if (!length) return length.error();
  DSVIO_RETURN_IF_ERROR(need(*length, "a string"));
  if (*length == 0) return std::string();  // some writers omit the NUL of an empty string
  if (data_[pos_ + *length - 1] != 0) {
    return makeError(where_,
                     "CDR string at offset " + std::to_string(pos_) + " does not end with a NUL");
  }
  std::string s(reinterpret_cast<const char*>(data_ + pos_), *length - 1);
  pos_ += *length;
  return s;
}

Expected<std::uint32_t> CdrReader::readByteSequenceLength() {
  auto count = readU32();
  if (!count) return count.error();
  DSVIO_RETURN_IF_ERROR(need(*count, "a byte sequence"));
  return *count;
}

}  // namespace dsvio::ros2
