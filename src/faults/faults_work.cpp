#include "faults/faults_work.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>

#include "io/csv.hpp"
#include "io/png_codec.hpp"

namespace dsvio::faults {
namespace fs = std::filesystem;
namespace {

Error fsError(const fs::path& p, const std::string& what, const std::error_code& ec) {
  return makeError(p.string(), what + ": " + ec.message());
}

Status writeBytes(const fs::path& path, const char* data, std::size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return makeError(path.string(), "cannot create file");
  f.write(data, static_cast<std::streamsize>(size));
  f.close();
  if (!f) return makeError(path.string(), "write failed");
  return Status::ok();
}

std::string joinFields(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s;
}

const char* csvRel(int which) {
  return which == 0 ? "cam0/data.csv" : which == 1 ? "cam1/data.csv" : "imu0/data.csv";
}

int truncationIndex(const std::optional<CsvTruncation>& t) {
  if (!t) return -1;
  return t->which == "cam0" ? 0 : t->which == "cam1" ? 1 : 2;
}

}  // namespace

Expected<FaultWork> FaultWork::load(const io::EurocDataset& dataset, std::uint64_t seed) {
  FaultWork w;
  w.mav0 = fs::canonical(dataset.mav0Dir());
  w.rng.seed(seed);
  w.t0 = dataset.frames().front().t_ns;
  for (const io::StereoFrame& f : dataset.frames()) w.frame_ns.push_back(f.t_ns);
  for (int c = 0; c < 2; ++c) {
    auto table = io::readCsv(w.mav0 / csvRel(c));
    if (!table) return table.error();
    w.cam_header[c] = table->header;
    for (const io::CsvRow& r : table->rows) {
      long long t = 0;  // the dataset opened: rows are well formed
      if (r.fields.size() != 2 || !io::parseInt64(r.fields[0], &t)) {
        return makeError(table->where, "unexpected row", r.line);
      }
      w.index_[c][t] = w.cam[c].size();
      w.cam[c].push_back(CamRowText{t, t, r.fields[1], false});
    }
  }
  auto table = io::readCsv(w.mav0 / csvRel(2));
  if (!table) return table.error();
  w.imu_header = table->header;
  for (const io::CsvRow& r : table->rows) {
    long long t = 0;
    if (r.fields.empty() || !io::parseInt64(r.fields[0], &t)) {
      return makeError(table->where, "unexpected row", r.line);
    }
    w.imu.push_back(ImuRowText{t, r.fields, false});
  }
  return w;
}

CamRowText* FaultWork::row(int cam_index, TimeNs orig_ns) {
  const auto it = index_[cam_index].find(orig_ns);
  return it == index_[cam_index].end() ? nullptr : &cam[cam_index][it->second];
}

const CamRowText* FaultWork::row(int cam_index, TimeNs orig_ns) const {
  const auto it = index_[cam_index].find(orig_ns);
  return it == index_[cam_index].end() ? nullptr : &cam[cam_index][it->second];
}

fs::path FaultWork::imagePath(int cam_index, const CamRowText& r) {
  return fs::path(cam_index == 0 ? "cam0" : "cam1") / "data" / r.file;
}

void FaultWork::removeRow(int cam_index, CamRowText* r) {
  r->removed = true;
  cam_changed[cam_index] = true;
  deleteFile(cam_index, *r);
}

void FaultWork::deleteFile(int cam_index, const CamRowText& r) {
  deleted_.insert(imagePath(cam_index, r));
  new_files_.erase(imagePath(cam_index, r));
}

Expected<std::vector<std::uint8_t>> FaultWork::currentBytes(const fs::path& rel) const {
  const auto it = new_files_.find(rel);
  if (it != new_files_.end()) return it->second;
  std::ifstream f(mav0 / rel, std::ios::binary);
  if (!f) return makeError((mav0 / rel).string(), "cannot read");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f),
                                   std::istreambuf_iterator<char>());
}

Status FaultWork::changePixels(int cam_index, const CamRowText& r, FaultKind kind,
                               double brightness) {
  const fs::path rel = imagePath(cam_index, r);
  auto bytes = currentBytes(rel);
  if (!bytes) return bytes.error();
  const std::string where = (mav0 / rel).string();
  auto image = io::decodePngGray(*bytes, where);
  if (!image) return makeError(where, "cannot decode the image");
  for (std::uint8_t& p : image->pixels) {
    if (kind == FaultKind::kBlack) p = 0;
    if (kind == FaultKind::kSaturate) p = 255;
    // As OpenCV's convertTo(CV_8U, scale): round half to even, saturate.
    if (kind == FaultKind::kBrightness) {
      p = static_cast<std::uint8_t>(std::clamp(std::nearbyint(p * brightness), 0.0, 255.0));
    }
  }
  auto out = io::encodePng(*image, where);
  if (!out) return makeError(where, "cannot encode the image");
  new_files_[rel] = std::move(*out);
  damaged_.erase(rel);
  return Status::ok();
}

Status FaultWork::damageBytes(int cam_index, const CamRowText& r, bool truncate) {
  const fs::path rel = imagePath(cam_index, r);
  auto bytes = currentBytes(rel);
  if (!bytes) return bytes.error();
  if (bytes->size() < 64) return makeError((mav0 / rel).string(), "too short to damage");
  if (truncate) {
    bytes->resize(bytes->size() / 2);
  } else {
    // XOR with a non-zero value: every one of the 16 bytes changes (the chunk CRC then fails).
    const std::size_t mid = bytes->size() / 2 - 8;
    for (std::size_t i = mid; i < mid + 16; ++i) {
      (*bytes)[i] = static_cast<std::uint8_t>((*bytes)[i] ^ (1 + rng() % 255));
    }
  }
  new_files_[rel] = std::move(*bytes);
  damaged_.insert(rel);
  return Status::ok();
}

std::vector<std::string> FaultWork::csvLines(int which) const {
  std::vector<std::string> lines;
  lines.push_back("#" + (which == 2 ? imu_header : cam_header[which]));
  const bool cut = truncationIndex(truncation) == which;
  const auto finishCut = [&](TimeNs t, std::string line) {
    if (!cut || t != truncation->at_ns) return false;
    lines.push_back(line.substr(0, std::max<std::size_t>(1, line.size() / 2)));
    return true;
  };
  if (which == 2) {
    for (const ImuRowText& r : imu) {
      if (finishCut(r.t_ns, joinFields(r.fields))) break;
      lines.push_back(joinFields(r.fields));
    }
  } else {
    for (const CamRowText& r : cam[which]) {
      if (r.removed) continue;
      const std::string line = std::to_string(r.t_ns) + "," + r.file;
      if (finishCut(r.t_ns, line)) break;
      lines.push_back(line);
    }
  }
  return lines;
}

Expected<ExpectedCounts> FaultWork::count() const {
  ExpectedCounts c;
  const int cut = truncationIndex(truncation);
  if (truncation) c.truncated_csv = csvRel(cut);
  // Complete rows per camera: stamp as written -> row.
  std::map<TimeNs, const CamRowText*> listed[2];
  for (int k = 0; k < 2; ++k) {
    TimeNs previous = 0;
    for (const CamRowText& r : cam[k]) {
      if (r.removed) continue;
      if (cut == k && r.t_ns == truncation->at_ns) break;
      if (!listed[k].empty() && r.t_ns <= previous) {
        return makeError(csvRel(k), "faults leave camera stamps out of order (jitter too large?)");
      }
      previous = r.t_ns;
      if (deleted_.count(imagePath(k, r))) {
        ++c.missing_image_files;
        continue;
      }
      listed[k][r.t_ns] = &r;
    }
  }
  for (const auto& [t, left] : listed[0]) {
    const auto right = listed[1].find(t);
    if (right == listed[1].end()) {
      ++c.cam0_only;
      continue;
    }
    ++c.stereo_frames;
    if (damaged_.count(imagePath(0, *left)) || damaged_.count(imagePath(1, *right->second))) {
      ++c.frames_undecodable;
    }
    c.frames_black += black.count(left->orig_ns);
    c.frames_saturated += saturated.count(left->orig_ns);
    c.frames_brightness += brightened.count(left->orig_ns);
    c.frames_jittered += jittered.count(left->orig_ns);
  }
  std::optional<TimeNs> accepted;  // the pipeline's rule (pipeline/odometry.hpp)
  for (const ImuRowText& r : imu) {
    if (cut == 2 && r.t_ns == truncation->at_ns) break;
    ++c.imu_rows;
    if (r.non_finite) {
      ++c.imu_non_finite;
    } else if (accepted && r.t_ns <= *accepted) {
      ++c.imu_out_of_order;
    } else {
      accepted = r.t_ns;
    }
  }
  return c;
}

Status FaultWork::write(const fs::path& input, const fs::path& output, bool overwrite,
                        const std::string& notes) const {
  std::error_code ec;
  if (fs::exists(output, ec) && !overwrite) {
    return makeError(output.string(), "already exists (use --overwrite to replace it)");
  }
  const fs::path in_root = fs::canonical(input, ec);
  if (ec) return fsError(input, "cannot resolve", ec);
  const fs::path out_abs = fs::weakly_canonical(fs::absolute(output));
  const std::string rel_out = out_abs.lexically_relative(in_root).string();
  if (rel_out.empty() || rel_out == "." || rel_out.rfind("..", 0) != 0) {
    return makeError(output.string(), "must not be inside the input dataset");
  }
  const fs::path partial = out_abs.parent_path() / (out_abs.filename().string() + ".partial");
  fs::remove_all(partial, ec);
  if (ec) return fsError(partial, "cannot remove the stale partial folder", ec);
  fs::create_directories(partial, ec);
  if (ec) return fsError(partial, "cannot create folder", ec);
  struct Cleanup {  // a failed write leaves no partial folder behind
    fs::path dir;
    bool armed = true;
    ~Cleanup() {
      std::error_code e;
      if (armed) fs::remove_all(dir, e);
    }
  } cleanup{partial};

  const bool input_is_mav0 = in_root == mav0;
  const fs::path out_mav0 =
      input_is_mav0 ? partial / "mav0" : partial / mav0.lexically_relative(in_root);
  const fs::path dst_root = input_is_mav0 ? out_mav0 : partial;
  std::set<fs::path> rewritten;
  for (int k = 0; k < 3; ++k) {
    const bool changed = k == 2 ? imu_changed : cam_changed[k];
    if (changed || truncationIndex(truncation) == k) rewritten.insert(csvRel(k));
  }
  fs::create_directories(dst_root, ec);
  for (auto it = fs::recursive_directory_iterator(in_root, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path dst = dst_root / it->path().lexically_relative(in_root);
    if (it->is_directory()) {
      fs::create_directories(dst, ec);
      if (ec) return fsError(dst, "cannot create folder", ec);
      continue;
    }
    const fs::path rel = it->path().lexically_relative(mav0);
    if (deleted_.count(rel) || new_files_.count(rel) || rewritten.count(rel)) continue;
    fs::create_hard_link(it->path(), dst, ec);
    if (ec) fs::copy_file(it->path(), dst, ec);  // another file system
    if (ec) return fsError(dst, "cannot copy", ec);
  }
  if (ec) return fsError(in_root, "cannot list", ec);
  for (const auto& [rel, bytes] : new_files_) {
    DSVIO_RETURN_IF_ERROR(
        writeBytes(out_mav0 / rel, reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  }
  for (const fs::path& rel : rewritten) {
    const int k = rel == csvRel(0) ? 0 : rel == csvRel(1) ? 1 : 2;
    std::string text;
    for (const std::string& line : csvLines(k)) text += line + "\n";
    if (truncationIndex(truncation) == k) text.pop_back();  // the cut row ends the file
    DSVIO_RETURN_IF_ERROR(writeBytes(out_mav0 / rel, text.data(), text.size()));
  }
  DSVIO_RETURN_IF_ERROR(writeBytes(partial / "faults.txt", notes.data(), notes.size()));
  if (fs::exists(output, ec)) {
    const fs::path old = out_abs.parent_path() / (out_abs.filename().string() + ".old");
    fs::remove_all(old, ec);
    fs::rename(out_abs, old, ec);
    if (ec) return fsError(output, "cannot move the old output aside", ec);
    fs::remove_all(old, ec);
  }
  fs::rename(partial, out_abs, ec);
  if (ec) return fsError(output, "cannot rename the finished output into place", ec);
  cleanup.armed = false;
  return Status::ok();
}

}  // namespace dsvio::faults
