#include "ros2bag/db3_reader.hpp"

#include <sqlite3.h>

namespace dsvio::ros2 {
namespace {

// Finalizes a prepared statement when it goes out of scope.
struct Statement {
  sqlite3_stmt* stmt = nullptr;
  ~Statement() { sqlite3_finalize(stmt); }
};

}  // namespace

Db3Reader::~Db3Reader() { sqlite3_close(db_); }

Error Db3Reader::sqliteError(const std::string& what) const {
  return makeError(path_.string(), what + ": " + (db_ ? sqlite3_errmsg(db_) : "no database"));
}

Expected<std::unique_ptr<Db3Reader>> Db3Reader::open(const std::filesystem::path& file) {
  std::unique_ptr<Db3Reader> r(new Db3Reader());
  r->path_ = file;
  if (!std::filesystem::is_regular_file(file)) return makeError(file.string(), "no such file");
  if (sqlite3_open_v2(file.c_str(), &r->db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    return r->sqliteError("cannot open as sqlite3");
  }
  Statement s;
  if (sqlite3_prepare_v2(r->db_, "SELECT id, name, type, serialization_format FROM topics", -1,
                         &s.stmt, nullptr) != SQLITE_OK) {
    return r->sqliteError("not a rosbag2 sqlite3 file (no topics table)");
  }
  int rc = 0;
  while ((rc = sqlite3_step(s.stmt)) == SQLITE_ROW) {
    Db3Topic t;
    t.id = sqlite3_column_int64(s.stmt, 0);
    const auto text = [&](int column) {
      const unsigned char* v = sqlite3_column_text(s.stmt, column);
      return v ? std::string(reinterpret_cast<const char*>(v)) : std::string();
    };
    t.name = text(1);
    t.type = text(2);
    t.serialization_format = text(3);
    r->topics_.push_back(std::move(t));
  }
  if (rc != SQLITE_DONE) return r->sqliteError("cannot read the topics table");
  return r;
}

Status Db3Reader::scan(const MessageCallback& on_message) const {
  Statement s;
  if (sqlite3_prepare_v2(
          db_, "SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id", -1,
          &s.stmt, nullptr) != SQLITE_OK) {
    return sqliteError("not a rosbag2 sqlite3 file (no messages table)");
  }
  int rc = 0;
  while ((rc = sqlite3_step(s.stmt)) == SQLITE_ROW) {
    Db3Message m;
    m.row_id = sqlite3_column_int64(s.stmt, 0);
    const std::int64_t topic_id = sqlite3_column_int64(s.stmt, 1);
    for (const Db3Topic& t : topics_) {
      if (t.id == topic_id) m.topic = &t;
    }
    if (m.topic == nullptr) {
      return makeError(path_.string(), "message " + std::to_string(m.row_id) + " has topic id " +
                                           std::to_string(topic_id) + ", not in the topics table");
    }
    m.timestamp_ns = sqlite3_column_int64(s.stmt, 2);
    m.data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.stmt, 3));
    m.size = static_cast<std::size_t>(sqlite3_column_bytes(s.stmt, 3));
    DSVIO_RETURN_IF_ERROR(on_message(m));
  }
  if (rc != SQLITE_DONE) return sqliteError("cannot read the messages table");
  return Status::ok();
}

Expected<std::vector<std::uint8_t>> Db3Reader::read(std::int64_t row_id) const {
  Statement s;
  if (sqlite3_prepare_v2(db_, "SELECT data FROM messages WHERE id = ?", -1, &s.stmt, nullptr) !=
      SQLITE_OK) {
    return sqliteError("cannot query the messages table");
  }
  sqlite3_bind_int64(s.stmt, 1, row_id);
  if (sqlite3_step(s.stmt) != SQLITE_ROW) {
    return sqliteError("cannot read message " + std::to_string(row_id));
  }
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.stmt, 0));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s.stmt, 0));
  return data ? std::vector<std::uint8_t>(data, data + size) : std::vector<std::uint8_t>();
}

}  // namespace dsvio::ros2
