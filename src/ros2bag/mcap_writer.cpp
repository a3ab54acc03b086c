#include "ros2bag/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <utility>

#include "ros2bag/mcap_format.hpp"
#include "ros2bag/mcap_reader.hpp"

namespace dsvio::ros2 {
namespace {

using Bytes = std::vector<std::uint8_t>;

// One record's content, little-endian.
class Record {
 public:
  Record& u8(std::uint8_t v) { return le(v, 1); }
  Record& u16(std::uint16_t v) { return le(v, 2); }
  Record& u32(std::uint32_t v) { return le(v, 4); }
  Record& u64(std::uint64_t v) { return le(v, 8); }
  Record& string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    b_.insert(b_.end(), s.begin(), s.end());
    return *this;
  }
  Record& raw(const std::uint8_t* data, std::size_t size) {
    b_.insert(b_.end(), data, data + size);
    return *this;
  }
  Record& raw(const Bytes& data) { return raw(data.data(), data.size()); }
  // opcode u8, content length u64, content.
  Bytes framed(std::uint8_t opcode) const {
    Record r;
    r.u8(opcode).u64(b_.size()).raw(b_);
    return std::move(r.b_);
  }
  const Bytes& bytes() const { return b_; }

 private:
  Record& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  Bytes b_;
};

std::uint32_t crc32Update(std::uint32_t crc, const Bytes& bytes) {
  return static_cast<std::uint32_t>(::crc32(crc, bytes.data(), static_cast<uInt>(bytes.size())));
}

std::uint64_t ns(TimeNs t) { return static_cast<std::uint64_t>(std::max<TimeNs>(t, 0)); }

}  // namespace

Expected<std::unique_ptr<McapWriter>> McapWriter::open(const std::filesystem::path& path,
                                                       const McapWriterOptions& options) {
  if (!options.compression.empty() && options.compression != "zstd") {
    return makeError(path.string(), "MCAP compression '" + options.compression +
                                        "' is not written (zstd or none)");
  }
  std::unique_ptr<McapWriter> w(new McapWriter());
  w->path_ = path;
  w->tmp_path_ = path.string() + ".tmp";
  w->options_ = options;
  w->file_ = std::fopen(w->tmp_path_.c_str(), "wb");
  if (w->file_ == nullptr) return makeError(path.string(), "cannot create file");
  DSVIO_RETURN_IF_ERROR(w->write(Bytes(kMcapMagic, kMcapMagic + 8)));
  Record header;
  header.string(options.profile).string(options.library);
  DSVIO_RETURN_IF_ERROR(w->write(header.framed(kHeader)));
  return w;
}

McapWriter::~McapWriter() {
  if (file_ == nullptr) return;  // closed, or never opened
  std::fclose(file_);
  std::error_code ec;
  std::filesystem::remove(tmp_path_, ec);
}

Status McapWriter::fail(const std::string& what) {
  failed_ = true;
  return makeError(path_.string(), what);
}

Status McapWriter::write(const Bytes& bytes) {
  if (file_ == nullptr || failed_) return makeError(path_.string(), "MCAP writer not open");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    return fail("write failed");
  }
  data_crc_ = crc32Update(data_crc_, bytes);
  position_ += bytes.size();
  return Status::ok();
}

Expected<std::uint16_t> McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                              const std::string& data) {
  if (message_count_ > 0) return makeError(path_.string(), "schema added after messages");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Record r;
  r.u16(id).string(name).string(encoding).string(data);
  schema_records_.push_back(r.framed(kSchema));
  DSVIO_RETURN_IF_ERROR(write(schema_records_.back()));
  return id;
}

Expected<std::uint16_t> McapWriter::addChannel(const std::string& topic, std::uint16_t schema_id,
                                               const std::string& message_encoding,
                                               const std::map<std::string, std::string>& metadata) {
  if (message_count_ > 0) return makeError(path_.string(), "channel added after messages");
  if (schema_id == 0 || schema_id > schema_records_.size()) {
    return makeError(path_.string(),
                     "channel " + topic + ": no schema " + std::to_string(schema_id));
  }
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Record map;
  for (const auto& [key, value] : metadata) map.string(key).string(value);
  Record r;
  r.u16(id).u16(schema_id).string(topic).string(message_encoding);
  r.u32(static_cast<std::uint32_t>(map.bytes().size())).raw(map.bytes());
  channel_records_.push_back(r.framed(kChannel));
  DSVIO_RETURN_IF_ERROR(write(channel_records_.back()));
  channel_message_counts_[id] = 0;
  return id;
}

Status McapWriter::addMessage(std::uint16_t channel_id, TimeNs log_time_ns, TimeNs publish_time_ns,
                              const std::vector<std::uint8_t>& data) {
  if (file_ == nullptr || failed_) return makeError(path_.string(), "MCAP writer not open");
  if (channel_message_counts_.count(channel_id) == 0) {
    return makeError(path_.string(), "no channel " + std::to_string(channel_id));
  }
  const std::uint64_t t = ns(log_time_ns);
  if (message_count_ > 0 && t < end_ns_) {
    return makeError(path_.string(), "message log times must not decrease");
  }
  if (chunk_.empty()) chunk_start_ns_ = t;
  chunk_end_ns_ = t;
  if (message_count_ == 0) start_ns_ = t;
  end_ns_ = t;
  chunk_index_[channel_id].emplace_back(t, chunk_.size());
  Record r;
  r.u16(channel_id).u32(static_cast<std::uint32_t>(channel_message_counts_[channel_id]));
  r.u64(t).u64(ns(publish_time_ns)).raw(data);
  const Bytes record = r.framed(kMessage);
  chunk_.insert(chunk_.end(), record.begin(), record.end());
  ++channel_message_counts_[channel_id];
  ++message_count_;
  if (chunk_.size() >= options_.chunk_bytes) return flushChunk();
  return Status::ok();
}

Status McapWriter::flushChunk() {
  if (chunk_.empty()) return Status::ok();
  Bytes stored;
  if (options_.compression == "zstd") {
    stored.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n =
        ZSTD_compress(stored.data(), stored.size(), chunk_.data(), chunk_.size(), 3);
    if (ZSTD_isError(n) != 0) return fail(std::string("zstd: ") + ZSTD_getErrorName(n));
    stored.resize(n);
  } else {
    stored = chunk_;
  }
  ChunkIndex index;
  index.start_ns = chunk_start_ns_;
  index.end_ns = chunk_end_ns_;
  index.offset = position_;
  index.compressed_bytes = stored.size();
  index.uncompressed_bytes = chunk_.size();
  Record c;
  c.u64(chunk_start_ns_).u64(chunk_end_ns_).u64(chunk_.size()).u32(crc32Update(0, chunk_));
  c.string(options_.compression).u64(stored.size()).raw(stored);
  const Bytes chunk_record = c.framed(kChunk);
  index.length = chunk_record.size();
  DSVIO_RETURN_IF_ERROR(write(chunk_record));
  const std::uint64_t indexes_start = position_;
  for (const auto& [channel, entries] : chunk_index_) {
    Record m;
    m.u16(channel).u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, offset] : entries) m.u64(t).u64(offset);
    index.message_index_offsets[channel] = position_;
    DSVIO_RETURN_IF_ERROR(write(m.framed(kMessageIndex)));
  }
  index.message_index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  return Status::ok();
}

Status McapWriter::close() {
  if (file_ == nullptr || failed_) return makeError(path_.string(), "MCAP writer not open");
  DSVIO_RETURN_IF_ERROR(flushChunk());
  Record data_end;
  data_end.u32(data_crc_);
  DSVIO_RETURN_IF_ERROR(write(data_end.framed(kDataEnd)));

  // The summary: each group's records, then where the groups are.
  const std::uint64_t summary_start = position_;
  data_crc_ = 0;  // from here on: the summary's CRC
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](std::uint8_t opcode, const std::vector<Bytes>& records) -> Status {
    if (records.empty()) return Status::ok();
    const std::uint64_t start = position_;
    for (const Bytes& r : records) DSVIO_RETURN_IF_ERROR(write(r));
    groups.push_back({opcode, start, position_ - start});
    return Status::ok();
  };
  DSVIO_RETURN_IF_ERROR(group(kSchema, schema_records_));
  DSVIO_RETURN_IF_ERROR(group(kChannel, channel_records_));
  Record stats;
  stats.u64(message_count_).u16(static_cast<std::uint16_t>(schema_records_.size()));
  stats.u32(static_cast<std::uint32_t>(channel_records_.size())).u32(0).u32(0);
  stats.u32(static_cast<std::uint32_t>(chunk_indexes_.size())).u64(start_ns_).u64(end_ns_);
  stats.u32(static_cast<std::uint32_t>(channel_message_counts_.size() * 10));
  for (const auto& [channel, count] : channel_message_counts_) stats.u16(channel).u64(count);
  DSVIO_RETURN_IF_ERROR(group(kStatistics, {stats.framed(kStatistics)}));
  std::vector<Bytes> chunk_index_records;
  for (const ChunkIndex& ci : chunk_indexes_) {
    Record r;
    r.u64(ci.start_ns).u64(ci.end_ns).u64(ci.offset).u64(ci.length);
    r.u32(static_cast<std::uint32_t>(ci.message_index_offsets.size() * 10));
    for (const auto& [channel, offset] : ci.message_index_offsets) r.u16(channel).u64(offset);
    r.u64(ci.message_index_length).string(options_.compression);
    r.u64(ci.compressed_bytes).u64(ci.uncompressed_bytes);
    chunk_index_records.push_back(r.framed(kChunkIndex));
  }
  DSVIO_RETURN_IF_ERROR(group(kChunkIndex, chunk_index_records));
  const std::uint64_t summary_offset_start = position_;
  for (const Group& g : groups) {
    Record r;
    r.u8(g.opcode).u64(g.start).u64(g.length);
    DSVIO_RETURN_IF_ERROR(write(r.framed(kSummaryOffset)));
  }
  // The footer: its CRC covers the summary and the footer up to and including
  // summary_offset_start (opcode, length, the two offsets).
  Record footer_head;
  footer_head.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  const std::uint32_t summary_crc = crc32Update(data_crc_, footer_head.bytes());
  const Bytes footer_bytes =
      Record().u64(summary_start).u64(summary_offset_start).u32(summary_crc).framed(kFooter);
  DSVIO_RETURN_IF_ERROR(write(footer_bytes));
  DSVIO_RETURN_IF_ERROR(write(Bytes(kMcapMagic, kMcapMagic + 8)));

  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (closed) std::filesystem::rename(tmp_path_, path_, ec);
  if (!closed || ec) {
    std::filesystem::remove(tmp_path_, ec);
    failed_ = true;
    return makeError(path_.string(), "cannot write the file");
  }
  return Status::ok();
}

}  // namespace dsvio::ros2
