#include "ros2bag/ros2_messages.hpp"

#include "ros2bag/cdr.hpp"

namespace dsvio::ros2 {
namespace {

// std_msgs/msg/Header: builtin_interfaces/msg/Time stamp (int32 sec, uint32 nanosec), frame_id.
Expected<TimeNs> readHeader(CdrReader& r) {
  auto sec = r.readI32();
  if (!sec) return sec.error();
  auto nanosec = r.readU32();
  if (!nanosec) return nanosec.error();
  auto frame_id = r.readString();
  if (!frame_id) return frame_id.error();
  return static_cast<TimeNs>(*sec) * 1000000000 + static_cast<TimeNs>(*nanosec);
}

Expected<Eigen::Vector3d> readVector3(CdrReader& r) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    auto x = r.readF64();
    if (!x) return x.error();
    v[i] = *x;
  }
  return v;
}

Status skipDoubles(CdrReader& r, int n) {
  for (int i = 0; i < n; ++i) DSVIO_RETURN_IF_ERROR(r.readF64());
  return Status::ok();
}

}  // namespace

Expected<ImageHead> decodeImageHead(const std::uint8_t* cdr, std::size_t size,
                                    const std::string& where) {
  auto reader = CdrReader::open(cdr, size, where);
  if (!reader) return reader.error();
  CdrReader& r = *reader;
  ImageHead h;
  h.kind = ImageKind::kRaw;
  auto t_ns = readHeader(r);
  if (!t_ns) return t_ns.error();
  h.t_ns = *t_ns;
  auto height = r.readU32();
  if (!height) return height.error();
  auto width = r.readU32();
  if (!width) return width.error();
  auto encoding = r.readString();
  if (!encoding) return encoding.error();
  auto big_endian = r.readU8();
  if (!big_endian) return big_endian.error();
  auto step = r.readU32();
  if (!step) return step.error();
  auto bytes = r.readByteSequenceLength();
  if (!bytes) return bytes.error();
  h.height = *height;
  h.width = *width;
  h.encoding = std::move(*encoding);
  h.big_endian = *big_endian != 0;
  h.step = *step;
  h.data_offset = r.position();
  h.data_bytes = *bytes;
  return h;
}

Expected<ImageHead> decodeCompressedImageHead(const std::uint8_t* cdr, std::size_t size,
                                              const std::string& where) {
  auto reader = CdrReader::open(cdr, size, where);
  if (!reader) return reader.error();
  CdrReader& r = *reader;
  ImageHead h;
  h.kind = ImageKind::kCompressed;
  auto t_ns = readHeader(r);
  if (!t_ns) return t_ns.error();
  h.t_ns = *t_ns;
  auto format = r.readString();
  if (!format) return format.error();
  auto bytes = r.readByteSequenceLength();
  if (!bytes) return bytes.error();
  h.format = std::move(*format);
  h.data_offset = r.position();
  h.data_bytes = *bytes;
  return h;
}

Expected<ImuSample> decodeImu(const std::uint8_t* cdr, std::size_t size, const std::string& where) {
  auto reader = CdrReader::open(cdr, size, where);
  if (!reader) return reader.error();
  CdrReader& r = *reader;
  ImuSample s;
  auto t_ns = readHeader(r);
  if (!t_ns) return t_ns.error();
  s.t_ns = *t_ns;
  DSVIO_RETURN_IF_ERROR(skipDoubles(r, 4 + 9));  // orientation (x, y, z, w) and its covariance
  auto w = readVector3(r);
  if (!w) return w.error();
  DSVIO_RETURN_IF_ERROR(skipDoubles(r, 9));
  auto a = readVector3(r);
  if (!a) return a.error();
  DSVIO_RETURN_IF_ERROR(skipDoubles(r, 9));
  s.w_radps = *w;
  s.a_mps2 = *a;
  return s;
}

}  // namespace dsvio::ros2
