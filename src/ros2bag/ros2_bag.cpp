#include "ros2bag/ros2_bag.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>

#include "ros2bag/db3_reader.hpp"
#include "ros2bag/mcap_reader.hpp"
#include "ros2bag/ros2_image.hpp"

namespace dsvio::ros2 {
namespace {

bool hasExtension(const std::filesystem::path& p, const char* ext) { return p.extension() == ext; }

std::string stampText(TimeNs t_ns) { return formatNsAsSeconds(t_ns) + " s"; }

// The storage files of a rosbag2 folder: metadata.yaml's relative_file_paths, else its lone
// .mcap/.db3 files in name order.
Expected<std::vector<std::filesystem::path>> folderFiles(const std::filesystem::path& dir) {
  const std::filesystem::path metadata = dir / "metadata.yaml";
  std::vector<std::filesystem::path> files;
  if (std::filesystem::exists(metadata)) {
    try {
      const YAML::Node info = YAML::LoadFile(metadata.string())["rosbag2_bagfile_information"];
      if (!info) return makeError(metadata.string(), "no rosbag2_bagfile_information");
      const std::string mode =
          info["compression_mode"] ? info["compression_mode"].as<std::string>() : std::string();
      if (!mode.empty() && mode != "NONE" && mode != "MESSAGE") {
        return makeError(metadata.string(),
                         "compression_mode " + mode +
                             " (whole compressed files) is not supported: decompress the bag "
                             "(ros2 bag convert) or record with chunk compression");
      }
      if (mode == "MESSAGE") {
        return makeError(metadata.string(), "per-message compression is not supported");
      }
      for (const YAML::Node& f : info["relative_file_paths"])
        files.push_back(dir / f.as<std::string>());
    } catch (const YAML::Exception& e) {
      return makeError(metadata.string(), std::string("not a rosbag2 metadata.yaml: ") + e.what());
    }
  }
  if (files.empty()) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (hasExtension(entry.path(), ".mcap") || hasExtension(entry.path(), ".db3")) {
        files.push_back(entry.path());
      }
    }
    std::sort(files.begin(), files.end());
  }
  if (files.empty()) return makeError(dir.string(), "no metadata.yaml, .mcap or .db3 file in it");
  for (const auto& f : files) {
    if (!std::filesystem::is_regular_file(f)) {
      return makeError(dir.string(), "storage file " + f.filename().string() + " is missing");
    }
    if (!hasExtension(f, ".mcap") && !hasExtension(f, ".db3")) {
      return makeError(f.string(), "not an .mcap or .db3 file");
    }
  }
  return files;
}

}  // namespace

struct Ros2Bag::Impl {
  std::filesystem::path path;
  std::string storage;
  std::vector<std::filesystem::path> files;
  std::uintmax_t file_bytes = 0;
  std::vector<std::unique_ptr<McapReader>> mcap;  // per file, one of the two
  std::vector<std::unique_ptr<Db3Reader>> db3;
  std::vector<Ros2Topic> topics;
  std::map<std::string, std::size_t> by_name;

  Ros2Topic& topic(const std::string& name, const std::string& type) {
    const auto it = by_name.find(name);
    if (it != by_name.end()) return topics[it->second];
    by_name[name] = topics.size();
    topics.push_back({});
    topics.back().name = name;
    topics.back().type = type;
    return topics.back();
  }

  // One message of `file`: counted; decoded when its topic is of a type dsvio reads.
  void add(std::size_t file, const std::string& name, const std::string& type,
           const std::string& encoding, TimeNs receive_ns, const Ros2MessageRef& ref,
           const std::uint8_t* data, std::size_t size) {
    Ros2Topic& t = topic(name, type);
    if (t.messages == 0) t.first_ns = receive_ns;
    t.first_ns = std::min(t.first_ns, receive_ns);
    t.last_ns = std::max(t.last_ns, receive_ns);
    ++t.messages;
    if (!t.problem.empty() || (!t.isImage() && !t.isImu())) return;
    const std::string where = files[file].string() + ": topic " + name;
    if (encoding != "cdr") {
      t.problem = where + ": message encoding '" + encoding + "' is not cdr";
      return;
    }
    if (t.isImu()) {
      auto s = decodeImu(data, size, where);
      if (!s)
        t.problem = s.message();
      else
        t.imu.push_back(*s);
      return;
    }
    auto head = t.type == kImageType ? decodeImageHead(data, size, where)
                                     : decodeCompressedImageHead(data, size, where);
    if (!head) {
      t.problem = head.message();
      return;
    }
    if (head->kind == ImageKind::kRaw) {
      const std::string problem = rawImageProblem(*head);
      if (!problem.empty()) {
        t.problem = where + ": " + problem + " (at " + stampText(head->t_ns) + ")";
        return;
      }
    }
    t.images.push_back({std::move(*head), ref});
  }

  Status scanFile(std::size_t file) {
    const std::filesystem::path& f = files[file];
    if (hasExtension(f, ".db3")) {
      auto reader = Db3Reader::open(f);
      if (!reader) return reader.error();
      DSVIO_RETURN_IF_ERROR((*reader)->scan([&](const Db3Message& m) {
        Ros2MessageRef ref;
        ref.file = static_cast<std::uint32_t>(file);
        ref.row_id = m.row_id;
        add(file, m.topic->name, m.topic->type, m.topic->serialization_format, m.timestamp_ns, ref,
            m.data, m.size);
        return Status::ok();
      }));
      // Topics without messages are listed too.
      for (const Db3Topic& t : (*reader)->topics()) topic(t.name, t.type);
      db3[file] = std::move(*reader);
      return Status::ok();
    }
    auto reader = McapReader::open(f);
    if (!reader) return reader.error();
    DSVIO_RETURN_IF_ERROR((*reader)->scan([&](const McapMessage& m) {
      Ros2MessageRef ref;
      ref.file = static_cast<std::uint32_t>(file);
      ref.chunk = m.ref.chunk;
      ref.offset = m.ref.offset;
      ref.bytes = m.ref.bytes;
      add(file, m.channel->topic, m.channel->schema_name, m.channel->message_encoding,
          m.log_time_ns, ref, m.data, m.size);
      return Status::ok();
    }));
    for (const auto& [id, c] : (*reader)->channels()) topic(c.topic, c.schema_name);
    mcap[file] = std::move(*reader);
    return Status::ok();
  }
};

Ros2Bag::Ros2Bag(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Ros2Bag::~Ros2Bag() = default;

bool Ros2Bag::isRos2Path(const std::filesystem::path& path) {
  return std::filesystem::is_directory(path) || hasExtension(path, ".mcap") ||
         hasExtension(path, ".db3");
}

Expected<std::unique_ptr<Ros2Bag>> Ros2Bag::open(const std::filesystem::path& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  if (std::filesystem::is_directory(path)) {
    auto files = folderFiles(path);
    if (!files) return files.error();
    impl->files = std::move(*files);
  } else if (!std::filesystem::exists(path)) {
    return makeError(path.string(), "no such file or folder");
  } else {
    impl->files = {path};
  }
  impl->storage = hasExtension(impl->files.front(), ".db3") ? "sqlite3" : "mcap";
  impl->mcap.resize(impl->files.size());
  impl->db3.resize(impl->files.size());
  for (std::size_t k = 0; k < impl->files.size(); ++k) {
    std::error_code ec;
    impl->file_bytes += std::filesystem::file_size(impl->files[k], ec);
    DSVIO_RETURN_IF_ERROR(impl->scanFile(k));
  }
  std::sort(impl->topics.begin(), impl->topics.end(),
            [](const Ros2Topic& a, const Ros2Topic& b) { return a.name < b.name; });
  impl->by_name.clear();
  for (std::size_t k = 0; k < impl->topics.size(); ++k) impl->by_name[impl->topics[k].name] = k;
  return std::unique_ptr<Ros2Bag>(new Ros2Bag(std::move(impl)));
}

const std::filesystem::path& Ros2Bag::path() const { return impl_->path; }
const std::string& Ros2Bag::storage() const { return impl_->storage; }
const std::vector<std::filesystem::path>& Ros2Bag::files() const { return impl_->files; }
std::uintmax_t Ros2Bag::fileBytes() const { return impl_->file_bytes; }
const std::vector<Ros2Topic>& Ros2Bag::topics() const { return impl_->topics; }

const Ros2Topic* Ros2Bag::find(const std::string& name) const {
  const auto it = impl_->by_name.find(name);
  return it == impl_->by_name.end() ? nullptr : &impl_->topics[it->second];
}

std::string Ros2Bag::describeTopics() const {
  if (impl_->topics.empty()) return "no topics";
  std::string s;
  for (const Ros2Topic& t : impl_->topics) {
    s += (s.empty() ? "" : ", ") + t.name + " (" + t.type + ", " + std::to_string(t.messages) + ")";
  }
  return s;
}

std::string Ros2Bag::where(const std::string& topic) const {
  return impl_->path.string() + ": topic " + topic;
}

Expected<std::vector<std::uint8_t>> Ros2Bag::read(const Ros2MessageRef& ref) const {
  if (ref.file >= impl_->files.size()) return makeError(impl_->path.string(), "no such file");
  if (impl_->db3[ref.file]) return impl_->db3[ref.file]->read(ref.row_id);
  return impl_->mcap[ref.file]->read({ref.chunk, ref.offset, ref.bytes});
}

namespace {

int leftRank(const std::string& name) {
  for (const char* word : {"left", "cam0", "infra1", "camera0", "image0"}) {
    if (name.find(word) != std::string::npos) return 0;
  }
  return 1;
}

}  // namespace

Expected<Ros2Topics> chooseTopics(const Ros2Bag& bag, const Ros2Topics& requested) {
  Ros2Topics out = requested;
  std::vector<std::string> images, imus;
  for (const Ros2Topic& t : bag.topics()) {
    if (t.isImage() && t.messages > 0) images.push_back(t.name);
    if (t.isImu() && t.messages > 0) imus.push_back(t.name);
  }
  const std::string have = " (the bag has " + bag.describeTopics() + ")";
  if (out.cam0.empty() || out.cam1.empty()) {
    std::vector<std::string> free;
    for (const std::string& n : images) {
      if (n != out.cam0 && n != out.cam1) free.push_back(n);
    }
    const std::size_t wanted = (out.cam0.empty() ? 1 : 0) + (out.cam1.empty() ? 1 : 0);
    if (free.size() != wanted) {
      return makeError(bag.path().string(),
                       std::to_string(images.size()) +
                           " image topics: cannot tell the stereo pair, give --cam0-topic and "
                           "--cam1-topic" +
                           have);
    }
    std::stable_sort(free.begin(), free.end(), [](const std::string& a, const std::string& b) {
      return leftRank(a) < leftRank(b);
    });
    std::size_t k = 0;
    if (out.cam0.empty()) out.cam0 = free[k++];
    if (out.cam1.empty()) out.cam1 = free[k++];
  }
  if (out.splitImu()) {
    if (!out.imu.empty()) {
      return makeError(bag.path().string(),
                       "give either --imu-topic or --gyro-topic and --accel-topic, not both");
    }
    if (out.gyro.empty() || out.accel.empty()) {
      return makeError(bag.path().string(),
                       "--gyro-topic and --accel-topic go together: give both" + have);
    }
    return out;
  }
  if (out.imu.empty()) {
    if (imus.size() == 2) {
      const auto says = [](const std::string& name, const char* word) {
        return name.find(word) != std::string::npos;
      };
      for (int k = 0; k < 2; ++k) {
        const std::string& g = imus[static_cast<std::size_t>(k)];
        const std::string& a = imus[static_cast<std::size_t>(1 - k)];
        if (says(g, "gyro") && !says(g, "accel") && says(a, "accel") && !says(a, "gyro")) {
          out.gyro = g;
          out.accel = a;
          return out;
        }
      }
    }
    if (imus.size() != 1) {
      return makeError(bag.path().string(),
                       std::to_string(imus.size()) + " sensor_msgs/msg/Imu topics: " +
                           (imus.empty() ? "no IMU to read"
                                         : "give --imu-topic (or --gyro-topic and --accel-topic)") +
                           have);
    }
    out.imu = imus.front();
  }
  return out;
}

}  // namespace dsvio::ros2
