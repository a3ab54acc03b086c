// A minimal rosbag2 sqlite3 writer for the tests: the topics and messages tables as rosbag2 lays
// them out, and a metadata.yaml beside the file.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace dsvio::test {

struct Db3TopicRow {
  int id;
  std::string name, type;
};

class Db3Writer {
 public:
  explicit Db3Writer(const std::filesystem::path& file) {
    std::filesystem::remove(file);
    EXPECT_EQ(sqlite3_open(file.c_str(), &db_), SQLITE_OK);
    exec(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
        "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)");
    exec(
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
        "timestamp INTEGER NOT NULL, data BLOB NOT NULL)");
    exec("BEGIN");
  }
  ~Db3Writer() {
    exec("COMMIT");
    sqlite3_close(db_);
  }
  void topic(const Db3TopicRow& t) {
    exec("INSERT INTO topics VALUES(" + std::to_string(t.id) + ", '" + t.name + "', '" + t.type +
         "', 'cdr', '')");
  }
  void message(int topic_id, std::int64_t timestamp_ns, const std::vector<std::uint8_t>& data) {
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(
        sqlite3_prepare_v2(db_, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)",
                           -1, &s, nullptr),
        SQLITE_OK);
    sqlite3_bind_int(s, 1, topic_id);
    sqlite3_bind_int64(s, 2, timestamp_ns);
    sqlite3_bind_blob(s, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
  }

 private:
  void exec(const std::string& sql) {
    char* err = nullptr;
    EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK)
        << (err ? err : "") << " in " << sql;
    sqlite3_free(err);
  }
  sqlite3* db_ = nullptr;
};

// rosbag2's metadata.yaml naming `file` (relative to the folder) as its only storage file.
inline void writeMetadata(const std::filesystem::path& dir, const std::string& file,
                          const std::string& storage) {
  std::ofstream(dir / "metadata.yaml") << "rosbag2_bagfile_information:\n"
                                          "  version: 5\n"
                                          "  storage_identifier: "
                                       << storage
                                       << "\n"
                                          "  relative_file_paths:\n"
                                          "    - "
                                       << file << "\n  compression_format: \"\"\n"
                                       << "  compression_mode: \"\"\n";
}

}  // namespace dsvio::test
