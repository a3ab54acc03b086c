// A writer of MCAP files (the ROS 2 default bag storage), of our own and beside ros2bag's reader:
// the magic, a Header (profile, library), the Schema and Channel records, the messages in chunks
// (uncompressed or zstd), each chunk followed by its Message Index records, Data End (with the data
// section's CRC32), then the summary section (Schemas, Channels, Statistics, Chunk Indexes), the
// Summary Offset records, the Footer (with the summary's CRC32) and the closing magic. Chunks
// carry their uncompressed CRC32. Readers that use the summary (Foxglove, `ros2 bag play`, the
// mcap libraries' indexed readers) and those that scan the file both work.
//
// Atomic: the file is written as "<path>.tmp" and renamed by close(); destroyed without close()
// (a failed run) the writer removes it, so no partial file is left looking complete. Messages
// must be added in log-time order. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"

namespace dsvio::ros2 {

struct McapWriterOptions {
  std::string profile = "ros2";
  std::string library = "dsvio";
  std::string compression = "zstd";                // or "" (uncompressed)
  std::size_t chunk_bytes = std::size_t{4} << 20;  // a chunk is closed once this size is passed
};

class McapWriter {
 public:
  static Expected<std::unique_ptr<McapWriter>> open(const std::filesystem::path& path,
                                                    const McapWriterOptions& options = {});
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids from 1, in the order added. Schemas and channels must be added before any message.
  Expected<std::uint16_t> addSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data);
  Expected<std::uint16_t> addChannel(const std::string& topic, std::uint16_t schema_id,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata = {});
  Status addMessage(std::uint16_t channel_id, TimeNs log_time_ns, TimeNs publish_time_ns,
                    const std::vector<std::uint8_t>& data);
  // Writes the last chunk, the summary and the footer, and renames the file into place.
  Status close();

  const std::filesystem::path& path() const { return path_; }
  std::uint64_t messages() const { return message_count_; }

 private:
  McapWriter() = default;
  Status write(const std::vector<std::uint8_t>& bytes);
  Status flushChunk();
  Status fail(const std::string& what);

  struct ChunkIndex {
    std::uint64_t start_ns = 0, end_ns = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0;
    std::uint64_t compressed_bytes = 0, uncompressed_bytes = 0;
  };

  std::filesystem::path path_, tmp_path_;
  McapWriterOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;  // running CRC32 of everything written before Data End
  std::vector<std::vector<std::uint8_t>> schema_records_, channel_records_;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts_;
  // The open chunk: its records, time span and per channel (log time, offset in the records).
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  bool failed_ = false;
};

}  // namespace dsvio::ros2
