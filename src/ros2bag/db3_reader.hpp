// A reader of rosbag2's sqlite3 storage (.db3): the tables topics(id, name, type,
// serialization_format) and messages(id, topic_id, timestamp, data). Messages are scanned in
// timestamp order, one row at a time (memory stays bounded by one message), and read again by row
// id. Errors name the file and what is wrong (not an sqlite3 file, missing tables, a corrupt page).
// Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"

struct sqlite3;

namespace dsvio::ros2 {

struct Db3Topic {
  std::int64_t id = 0;
  std::string name;
  std::string type;                  // e.g. "sensor_msgs/msg/Imu"
  std::string serialization_format;  // "cdr"
};

struct Db3Message {
  const Db3Topic* topic = nullptr;
  TimeNs timestamp_ns = 0;  // the recorder's receive time
  std::int64_t row_id = 0;
  const std::uint8_t* data = nullptr;  // valid during the callback only
  std::size_t size = 0;
};

class Db3Reader {
 public:
  using MessageCallback = std::function<Status(const Db3Message&)>;

  // Opens read-only and reads the topics table.
  static Expected<std::unique_ptr<Db3Reader>> open(const std::filesystem::path& file);
  ~Db3Reader();
  Db3Reader(const Db3Reader&) = delete;
  Db3Reader& operator=(const Db3Reader&) = delete;

  const std::vector<Db3Topic>& topics() const { return topics_; }
  Status scan(const MessageCallback& on_message) const;
  Expected<std::vector<std::uint8_t>> read(std::int64_t row_id) const;
  const std::filesystem::path& path() const { return path_; }

 private:
  Db3Reader() = default;
  Error sqliteError(const std::string& what) const;

  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
  std::vector<Db3Topic> topics_;
};

}  // namespace dsvio::ros2
