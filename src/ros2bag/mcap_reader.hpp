// A reader of MCAP files (the ROS 2 default bag storage), of our own and without the mcap library:
// the magic at both ends, then records (opcode u8, length u64, content). It scans the records
// linearly and uses no summary section: Schema and Channel records (at the top level or inside
// chunks) name the channels, Message records are handed to the caller in file order. Chunks may be
// uncompressed, zstd or lz4 (frame format); their uncompressed CRC32 is checked when set. Other
// records (indexes, statistics, attachments, metadata) are skipped.
//
// Message bytes are not kept: each message is located by an McapMessageRef and read again by
// read(), which decompresses its chunk (the last chunk read is cached). Errors name the file, the
// byte offset and what is wrong (truncation, a bad CRC, an unknown compression, a record that
// does not fit). Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"

namespace dsvio::ros2 {

struct McapChannel {
  std::uint16_t id = 0;
  std::string topic;
  std::string message_encoding;  // "cdr" for ROS 2
  std::string schema_name;       // e.g. "sensor_msgs/msg/Image"; empty without a schema
  std::string schema_encoding;   // e.g. "ros2msg"
};

struct McapMessageRef {
  static constexpr std::uint32_t kNoChunk = 0xFFFFFFFFu;
  std::uint32_t chunk = kNoChunk;  // index of the chunk holding it, or kNoChunk
  std::uint64_t offset = 0;        // of the message data: in the file, or in the chunk's records
  std::uint64_t bytes = 0;
};

struct McapMessage {
  const McapChannel* channel = nullptr;
  TimeNs log_time_ns = 0;
  McapMessageRef ref;
  const std::uint8_t* data = nullptr;  // valid during the callback only
  std::size_t size = 0;
};

class McapReader {
 public:
  using MessageCallback = std::function<Status(const McapMessage&)>;

  // Checks the leading magic and the Header record.
  static Expected<std::unique_ptr<McapReader>> open(const std::filesystem::path& file);

  // Every message in file order. A failing callback stops the scan with its error.
  Status scan(const MessageCallback& on_message);
  // The channels seen by scan(), by id.
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }

  // The data of a message scan() reported.
  Expected<std::vector<std::uint8_t>> read(const McapMessageRef& ref) const;

  const std::filesystem::path& path() const { return path_; }
  std::uint64_t fileBytes() const { return file_bytes_; }

 private:
  struct Chunk {
    std::uint64_t records_offset = 0;  // in the file
    std::uint64_t compressed_bytes = 0;
    std::uint64_t uncompressed_bytes = 0;
    std::uint32_t crc = 0;
    std::string compression;
  };
  McapReader() = default;
  Status readAt(std::uint64_t offset, std::uint64_t bytes, std::vector<std::uint8_t>* out) const;
  Expected<std::vector<std::uint8_t>> decompress(const Chunk& chunk, bool check_crc) const;
  // The chunk's records from its packed bytes (decompressed; CRC checked when asked). Touches no
  // member: the scan runs it on a second thread.
  Expected<std::vector<std::uint8_t>> unpack(const Chunk& chunk, std::vector<std::uint8_t> packed,
                                             bool check_crc) const;
  Status scanRecords(const std::uint8_t* data, std::size_t size, std::uint64_t base, bool in_chunk,
                     std::uint32_t chunk_index, const MessageCallback& on_message,
                     bool* footer_seen);
  Status addSchema(const std::uint8_t* data, std::size_t size, std::uint64_t offset);
  Status addChannel(const std::uint8_t* data, std::size_t size, std::uint64_t offset);
  Error errorAt(std::uint64_t offset, const std::string& what) const;

  std::filesystem::path path_;
  std::uint64_t file_bytes_ = 0;
  mutable std::ifstream in_;
  struct Schema {
    std::string name, encoding;
  };
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::vector<Chunk> chunks_;
  mutable std::uint32_t cached_chunk_ = McapMessageRef::kNoChunk;
  mutable std::vector<std::uint8_t> cached_records_;
};

}  // namespace dsvio::ros2
