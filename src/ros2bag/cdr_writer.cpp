#include "ros2bag/cdr_writer.hpp"

#include <cstring>

namespace dsvio::ros2 {
namespace {
constexpr std::size_t kHeaderBytes = 4;
}

CdrWriter::CdrWriter() : data_{0x00, 0x01, 0x00, 0x00} {}

void CdrWriter::align(std::size_t alignment) {
  while ((data_.size() - kHeaderBytes) % alignment != 0) data_.push_back(0);
}

void CdrWriter::raw(std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i) data_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

CdrWriter& CdrWriter::u8(std::uint8_t v) {
  data_.push_back(v);
  return *this;
}

CdrWriter& CdrWriter::u32(std::uint32_t v) {
  align(4);
  raw(v, 4);
  return *this;
}

CdrWriter& CdrWriter::i32(std::int32_t v) { return u32(static_cast<std::uint32_t>(v)); }

CdrWriter& CdrWriter::f64(double v) {
  align(8);
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof(bits));
  raw(bits, 8);
  return *this;
}

CdrWriter& CdrWriter::string(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size() + 1));
  data_.insert(data_.end(), s.begin(), s.end());
  data_.push_back(0);
  return *this;
}

CdrWriter& CdrWriter::bytes(const std::uint8_t* data, std::size_t size) {
  u32(static_cast<std::uint32_t>(size));
  data_.insert(data_.end(), data, data + size);
  return *this;
}

}  // namespace dsvio::ros2
