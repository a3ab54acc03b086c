#include "ros2bag/mcap_reader.hpp"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <future>
#include <optional>

#include "ros2bag/mcap_format.hpp"

namespace dsvio::ros2 {

namespace {

constexpr std::size_t kRecordHead = 9;  // opcode u8, length u64
// Larger chunks than this are taken for corruption rather than allocated.
constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

// Little-endian fields of one record's content, bounds-checked.
class Fields {
 public:
  Fields(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool u16(std::uint16_t* v) { return raw(2, v); }
  bool u32(std::uint32_t* v) { return raw(4, v); }
  bool u64(std::uint64_t* v) { return raw(8, v); }
  bool string(std::string* s) {
    std::uint32_t n = 0;
    if (!u32(&n) || n > size_ - pos_) return false;
    s->assign(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return true;
  }
  bool skipBytes(std::uint64_t n) {
    if (n > size_ - pos_) return false;
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return size_ - pos_; }

 private:
  template <typename T>
  bool raw(std::size_t n, T* v) {
    if (n > size_ - pos_) return false;
    std::uint64_t x = 0;
    for (std::size_t i = 0; i < n; ++i) x |= std::uint64_t{data_[pos_ + i]} << (8 * i);
    *v = static_cast<T>(x);
    pos_ += n;
    return true;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t x = 0;
  for (int i = 0; i < 8; ++i) x |= std::uint64_t{p[i]} << (8 * i);
  return x;
}

}  // namespace

Error McapReader::errorAt(std::uint64_t offset, const std::string& what) const {
  return makeError(path_.string(), "MCAP byte " + std::to_string(offset) + ": " + what);
}

Status McapReader::readAt(std::uint64_t offset, std::uint64_t bytes,
                          std::vector<std::uint8_t>* out) const {
  if (offset > file_bytes_ || bytes > file_bytes_ - offset) {
    return errorAt(offset,
                   "truncated (" + std::to_string(bytes) + " bytes do not fit in the file)");
  }
  out->resize(static_cast<std::size_t>(bytes));
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(bytes));
  if (!in_) return errorAt(offset, "cannot read " + std::to_string(bytes) + " bytes");
  return Status::ok();
}

Expected<std::unique_ptr<McapReader>> McapReader::open(const std::filesystem::path& file) {
  std::unique_ptr<McapReader> r(new McapReader());
  r->path_ = file;
  std::error_code ec;
  r->file_bytes_ = std::filesystem::file_size(file, ec);
  if (ec) return makeError(file.string(), "cannot open: " + ec.message());
  r->in_.open(file, std::ios::binary);
  if (!r->in_) return makeError(file.string(), "cannot open for reading");
  if (r->file_bytes_ < 2 * sizeof(kMcapMagic) + kRecordHead) {
    return makeError(file.string(),
                     "not an MCAP file (" + std::to_string(r->file_bytes_) + " bytes, too short)");
  }
  std::vector<std::uint8_t> head;
  DSVIO_RETURN_IF_ERROR(r->readAt(0, sizeof(kMcapMagic) + 1, &head));
  if (!std::equal(kMcapMagic, kMcapMagic + 8, head.begin())) {
    return makeError(file.string(), "not an MCAP file (no MCAP magic at the start)");
  }
  if (head[8] != kHeader) return r->errorAt(8, "the first record is not a Header");
  std::vector<std::uint8_t> tail;
  DSVIO_RETURN_IF_ERROR(r->readAt(r->file_bytes_ - 8, 8, &tail));
  if (!std::equal(kMcapMagic, kMcapMagic + 8, tail.begin())) {
    return makeError(file.string(),
                     "truncated MCAP (no MCAP magic at the end: the recording did not finish)");
  }
  return r;
}

Status McapReader::addSchema(const std::uint8_t* data, std::size_t size, std::uint64_t offset) {
  Fields f(data, size);
  std::uint16_t id = 0;
  Schema s;
  if (!f.u16(&id) || !f.string(&s.name) || !f.string(&s.encoding)) {
    return errorAt(offset, "Schema record too short");
  }
  schemas_[id] = std::move(s);
  return Status::ok();
}

Status McapReader::addChannel(const std::uint8_t* data, std::size_t size, std::uint64_t offset) {
  Fields f(data, size);
  McapChannel c;
  std::uint16_t schema_id = 0;
  if (!f.u16(&c.id) || !f.u16(&schema_id) || !f.string(&c.topic) ||
      !f.string(&c.message_encoding)) {
    return errorAt(offset, "Channel record too short");
  }
  if (schema_id != 0) {
    const auto s = schemas_.find(schema_id);
    if (s == schemas_.end()) {
      return errorAt(offset, "channel " + c.topic + " names schema " + std::to_string(schema_id) +
                                 " before any Schema record of that id");
    }
    c.schema_name = s->second.name;
    c.schema_encoding = s->second.encoding;
  }
  channels_[c.id] = std::move(c);
  return Status::ok();
}

Expected<std::vector<std::uint8_t>> McapReader::decompress(const Chunk& chunk,
                                                           bool check_crc) const {
  std::vector<std::uint8_t> packed;
  DSVIO_RETURN_IF_ERROR(readAt(chunk.records_offset, chunk.compressed_bytes, &packed));
  return unpack(chunk, std::move(packed), check_crc);
}

Expected<std::vector<std::uint8_t>> McapReader::unpack(const Chunk& chunk,
                                                       std::vector<std::uint8_t> packed,
                                                       bool check_crc) const {
  const std::uint64_t at = chunk.records_offset;
  std::vector<std::uint8_t> out;
  if (chunk.compression.empty()) {
    out = std::move(packed);
  } else if (chunk.compression == "zstd") {
    out.resize(static_cast<std::size_t>(chunk.uncompressed_bytes));
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), packed.data(), packed.size());
    if (ZSTD_isError(n)) {
      return errorAt(at, std::string("corrupt zstd chunk: ") + ZSTD_getErrorName(n));
    }
    out.resize(n);
  } else if (chunk.compression == "lz4") {
    out.resize(static_cast<std::size_t>(chunk.uncompressed_bytes));
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
      return errorAt(at, "cannot create an lz4 decompressor");
    }
    std::size_t in_pos = 0, out_pos = 0, hint = 1;
    while (hint != 0 && in_pos < packed.size()) {
      std::size_t in_n = packed.size() - in_pos, out_n = out.size() - out_pos;
      hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, packed.data() + in_pos, &in_n,
                             nullptr);
      if (LZ4F_isError(hint)) {
        LZ4F_freeDecompressionContext(ctx);
        return errorAt(at, std::string("corrupt lz4 chunk: ") + LZ4F_getErrorName(hint));
      }
      if (in_n == 0 && out_n == 0) break;  // no progress: output full or input garbled
      in_pos += in_n;
      out_pos += out_n;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (hint != 0) return errorAt(at, "corrupt lz4 chunk: the frame does not end");
    out.resize(out_pos);
  } else {
    return errorAt(at, "chunk compression '" + chunk.compression +
                           "' is not supported (dsvio reads none, zstd, lz4)");
  }
  if (out.size() != chunk.uncompressed_bytes) {
    return errorAt(at, "chunk decompresses to " + std::to_string(out.size()) +
                           " bytes, its record says " + std::to_string(chunk.uncompressed_bytes));
  }
  if (check_crc && chunk.crc != 0) {
    const std::uint32_t crc =
        static_cast<std::uint32_t>(crc32_z(crc32_z(0, nullptr, 0), out.data(), out.size()));
    if (crc != chunk.crc) return errorAt(at, "chunk CRC mismatch: the chunk is corrupt");
  }
  return out;
}

Status McapReader::scanRecords(const std::uint8_t* data, std::size_t size, std::uint64_t base,
                               bool in_chunk, std::uint32_t chunk_index,
                               const MessageCallback& on_message, bool* footer_seen) {
  std::size_t pos = 0;
  while (pos < size) {
    const std::uint64_t at = base + pos;
    if (size - pos < kRecordHead) return errorAt(at, "truncated record header");
    const std::uint8_t op = data[pos];
    const std::uint64_t length = le64(data + pos + 1);
    if (length > size - pos - kRecordHead) {
      return errorAt(at, "record of " + std::to_string(length) + " bytes runs past the " +
                             (in_chunk ? "chunk" : "file"));
    }
    const std::uint8_t* content = data + pos + kRecordHead;
    const std::size_t n = static_cast<std::size_t>(length);
    if (op == kSchema) {
      DSVIO_RETURN_IF_ERROR(addSchema(content, n, at));
    } else if (op == kChannel) {
      DSVIO_RETURN_IF_ERROR(addChannel(content, n, at));
    } else if (op == kMessage) {
      Fields f(content, n);
      std::uint16_t channel_id = 0;
      std::uint32_t sequence = 0;
      std::uint64_t log_time = 0, publish_time = 0;
      if (!f.u16(&channel_id) || !f.u32(&sequence) || !f.u64(&log_time) || !f.u64(&publish_time)) {
        return errorAt(at, "Message record too short");
      }
      const auto c = channels_.find(channel_id);
      if (c == channels_.end()) {
        return errorAt(at, "message on channel " + std::to_string(channel_id) +
                               " before any Channel record of that id");
      }
      McapMessage m;
      m.channel = &c->second;
      m.log_time_ns = static_cast<TimeNs>(log_time);
      m.ref.chunk = in_chunk ? chunk_index : McapMessageRef::kNoChunk;
      m.ref.offset = (in_chunk ? pos : at) + kRecordHead + f.pos();
      m.ref.bytes = f.left();
      m.data = content + f.pos();
      m.size = f.left();
      DSVIO_RETURN_IF_ERROR(on_message(m));
    } else if (op == kFooter && !in_chunk) {
      *footer_seen = true;
      return Status::ok();
    }
    pos += kRecordHead + n;
  }
  return Status::ok();
}

Status McapReader::scan(const MessageCallback& on_message) {
  channels_.clear();
  schemas_.clear();
  chunks_.clear();
  cached_chunk_ = McapMessageRef::kNoChunk;
  const std::uint64_t end = file_bytes_ - sizeof(kMcapMagic);
  std::uint64_t pos = sizeof(kMcapMagic);
  std::vector<std::uint8_t> head, content;
  bool footer_seen = false;
  // A chunk is decompressed on a second thread while the one before it is indexed (the records
  // are still indexed in file order).
  struct Pending {
    std::uint32_t index;
    std::future<Expected<std::vector<std::uint8_t>>> records;
  };
  std::optional<Pending> pending;
  const auto finishPending = [&]() -> Status {
    if (!pending) return Status::ok();
    auto records = pending->records.get();
    const std::uint32_t index = pending->index;
    pending.reset();
    if (!records) return records.error();
    DSVIO_RETURN_IF_ERROR(scanRecords(records->data(), records->size(),
                                      chunks_[index].records_offset, true, index, on_message,
                                      &footer_seen));
    cached_chunk_ = index;
    cached_records_ = std::move(*records);
    return Status::ok();
  };
  while (pos < end && !footer_seen) {
    if (end - pos < kRecordHead) return errorAt(pos, "truncated record header");
    DSVIO_RETURN_IF_ERROR(readAt(pos, kRecordHead, &head));
    const std::uint8_t op = head[0];
    const std::uint64_t length = le64(head.data() + 1);
    if (length > end - pos - kRecordHead) {
      return errorAt(pos, "record of " + std::to_string(length) + " bytes runs past the file");
    }
    const std::uint64_t content_at = pos + kRecordHead;
    if (op == kChunk) {
      Chunk chunk;
      DSVIO_RETURN_IF_ERROR(readAt(content_at, std::min<std::uint64_t>(length, 4096), &content));
      Fields f(content.data(), content.size());
      std::uint64_t start_time = 0, end_time = 0, records_bytes = 0;
      if (!f.u64(&start_time) || !f.u64(&end_time) || !f.u64(&chunk.uncompressed_bytes) ||
          !f.u32(&chunk.crc) || !f.string(&chunk.compression) || !f.u64(&records_bytes)) {
        return errorAt(pos, "Chunk record too short");
      }
      chunk.records_offset = content_at + f.pos();
      chunk.compressed_bytes = records_bytes;
      if (records_bytes > length - f.pos()) return errorAt(pos, "chunk records run past the chunk");
      if (chunk.uncompressed_bytes > kMaxChunkBytes) {
        return errorAt(pos, "chunk claims " + std::to_string(chunk.uncompressed_bytes) +
                                " uncompressed bytes");
      }
      if (chunk.compression.empty() && chunk.uncompressed_bytes != records_bytes) {
        return errorAt(pos, "uncompressed chunk of " + std::to_string(records_bytes) +
                                " bytes claims " + std::to_string(chunk.uncompressed_bytes));
      }
      std::vector<std::uint8_t> packed;
      DSVIO_RETURN_IF_ERROR(readAt(chunk.records_offset, chunk.compressed_bytes, &packed));
      const auto index = static_cast<std::uint32_t>(chunks_.size());
      chunks_.push_back(chunk);
      Pending next{index,
                   std::async(std::launch::async, [this, chunk, p = std::move(packed)]() mutable {
                     return unpack(chunk, std::move(p), true);
                   })};
      DSVIO_RETURN_IF_ERROR(finishPending());
      pending = std::move(next);
    } else if (op == kSchema || op == kChannel || op == kMessage || op == kFooter) {
      DSVIO_RETURN_IF_ERROR(finishPending());
      DSVIO_RETURN_IF_ERROR(readAt(pos, kRecordHead + length, &content));
      DSVIO_RETURN_IF_ERROR(
          scanRecords(content.data(), content.size(), pos, false, 0, on_message, &footer_seen));
    }
    pos = content_at + length;
  }
  DSVIO_RETURN_IF_ERROR(finishPending());
  if (!footer_seen) return errorAt(pos, "truncated MCAP (no Footer record)");
  return Status::ok();
}

Expected<std::vector<std::uint8_t>> McapReader::read(const McapMessageRef& ref) const {
  std::vector<std::uint8_t> out;
  if (ref.chunk == McapMessageRef::kNoChunk) {
    DSVIO_RETURN_IF_ERROR(readAt(ref.offset, ref.bytes, &out));
    return out;
  }
  if (ref.chunk >= chunks_.size()) return makeError(path_.string(), "no such MCAP chunk");
  if (cached_chunk_ != ref.chunk) {
    cached_chunk_ = McapMessageRef::kNoChunk;
    // The scan checked every chunk's CRC.
    auto records = decompress(chunks_[ref.chunk], false);
    if (!records) return records.error();
    cached_records_ = std::move(*records);
    cached_chunk_ = ref.chunk;
  }
  if (ref.offset > cached_records_.size() || ref.bytes > cached_records_.size() - ref.offset) {
    return makeError(path_.string(), "message outside its MCAP chunk");
  }
  const auto first = cached_records_.begin() + static_cast<std::ptrdiff_t>(ref.offset);
  out.assign(first, first + static_cast<std::ptrdiff_t>(ref.bytes));
  return out;
}

}  // namespace dsvio::ros2
