// Builders of CDR payloads and MCAP files byte by byte, for the ros2bag tests: the expected layout
// is written out here from the specifications, independently of the readers under test.
#pragma once

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace dsvio::test {

using Bytes = std::vector<std::uint8_t>;

inline void putLe(Bytes& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

// Little-endian CDR with alignment relative to the byte after the encapsulation header.
class CdrBytes {
 public:
  CdrBytes() : b_{0x00, 0x01, 0x00, 0x00} {}
  CdrBytes& align(int n) {
    while ((b_.size() - 4) % n != 0) b_.push_back(0);
    return *this;
  }
  CdrBytes& u8(std::uint8_t v) {
    b_.push_back(v);
    return *this;
  }
  CdrBytes& u32(std::uint32_t v) {
    align(4);
    putLe(b_, v, 4);
    return *this;
  }
  CdrBytes& f64(double v) {
    align(8);
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, 8);
    putLe(b_, bits, 8);
    return *this;
  }
  CdrBytes& str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));
    b_.insert(b_.end(), s.begin(), s.end());
    b_.push_back(0);
    return *this;
  }
  CdrBytes& bytes(const Bytes& data) {
    u32(static_cast<std::uint32_t>(data.size()));
    b_.insert(b_.end(), data.begin(), data.end());
    return *this;
  }
  CdrBytes& header(std::int32_t sec, std::uint32_t nanosec, const std::string& frame) {
    return u32(static_cast<std::uint32_t>(sec)).u32(nanosec).str(frame);
  }
  const Bytes& get() const { return b_; }

 private:
  Bytes b_;
};

inline Bytes mono8ImageCdr(std::int32_t sec, std::uint32_t nanosec, std::uint32_t width,
                           std::uint32_t height, const Bytes& pixels) {
  return CdrBytes()
      .header(sec, nanosec, "cam")
      .u32(height)
      .u32(width)
      .str("mono8")
      .u8(0)
      .u32(width)
      .bytes(pixels)
      .get();
}

inline Bytes imuCdr(std::int32_t sec, std::uint32_t nanosec, const double w[3], const double a[3]) {
  CdrBytes c;
  c.header(sec, nanosec, "imu");
  for (int i = 0; i < 4 + 9; ++i) c.f64(i == 3 ? 1.0 : 0.0);
  for (int i = 0; i < 3; ++i) c.f64(w[i]);
  for (int i = 0; i < 9; ++i) c.f64(0);
  for (int i = 0; i < 3; ++i) c.f64(a[i]);
  for (int i = 0; i < 9; ++i) c.f64(0);
  return c.get();
}

// MCAP records (opcode, u64 length, content) and files.
class McapBytes {
 public:
  static Bytes str(const std::string& s) {
    Bytes b;
    putLe(b, s.size(), 4);
    b.insert(b.end(), s.begin(), s.end());
    return b;
  }
  static Bytes record(std::uint8_t op, const Bytes& content) {
    Bytes b{op};
    putLe(b, content.size(), 8);
    b.insert(b.end(), content.begin(), content.end());
    return b;
  }
  static void append(Bytes& to, const Bytes& from) {
    to.insert(to.end(), from.begin(), from.end());
  }

  static Bytes header() {
    Bytes c = str("ros2");
    append(c, str("dsvio test"));
    return record(0x01, c);
  }
  static Bytes schema(std::uint16_t id, const std::string& name) {
    Bytes c;
    putLe(c, id, 2);
    append(c, str(name));
    append(c, str("ros2msg"));
    putLe(c, 0, 4);  // empty definition
    return record(0x03, c);
  }
  static Bytes channel(std::uint16_t id, std::uint16_t schema, const std::string& topic) {
    Bytes c;
    putLe(c, id, 2);
    putLe(c, schema, 2);
    append(c, str(topic));
    append(c, str("cdr"));
    putLe(c, 0, 4);  // no metadata
    return record(0x04, c);
  }
  static Bytes message(std::uint16_t channel, std::uint64_t log_time, const Bytes& data) {
    Bytes c;
    putLe(c, channel, 2);
    putLe(c, 0, 4);
    putLe(c, log_time, 8);
    putLe(c, log_time, 8);
    append(c, data);
    return record(0x05, c);
  }
  // compression "", "zstd" or "lz4"; crc_delta != 0 stores a wrong CRC.
  static Bytes chunk(const Bytes& records, const std::string& compression,
                     std::uint32_t crc_delta = 0) {
    Bytes packed = records;
    if (compression == "zstd") {
      packed.resize(ZSTD_compressBound(records.size()));
      packed.resize(ZSTD_compress(packed.data(), packed.size(), records.data(), records.size(), 3));
    } else if (compression == "lz4") {
      packed.resize(LZ4F_compressFrameBound(records.size(), nullptr));
      packed.resize(LZ4F_compressFrame(packed.data(), packed.size(), records.data(), records.size(),
                                       nullptr));
    }
    Bytes c;
    putLe(c, 0, 8);
    putLe(c, 0, 8);
    putLe(c, records.size(), 8);
    putLe(c, crc32(0, records.data(), static_cast<uInt>(records.size())) + crc_delta, 4);
    append(c, str(compression));
    putLe(c, packed.size(), 8);
    append(c, packed);
    return record(0x06, c);
  }
  // magic, Header, `body`, DataEnd, Footer, magic.
  static Bytes file(const Bytes& body) {
    static const std::uint8_t magic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
    Bytes f(magic, magic + 8);
    append(f, header());
    append(f, body);
    Bytes data_end;
    putLe(data_end, 0, 4);
    append(f, record(0x0F, data_end));
    Bytes footer;
    putLe(footer, 0, 8);
    putLe(footer, 0, 8);
    putLe(footer, 0, 4);
    append(f, record(0x02, footer));
    f.insert(f.end(), magic, magic + 8);
    return f;
  }
};

}  // namespace dsvio::test
