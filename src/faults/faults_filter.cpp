#include "faults/faults_filter.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "faults/faults_work.hpp"
#include "io/csv.hpp"
#include "io/euroc_dataset.hpp"

namespace dsvio::faults {
namespace fs = std::filesystem;
namespace {

constexpr TimeNs kTolNs = 1000;  // 1 µs: START given in decimal seconds

TimeNs offsetNs(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

// Indices of `t_ns` (file order) that fault `f` hits; see faults_spec.hpp for the windows.
std::vector<std::size_t> select(const std::vector<TimeNs>& t_ns, TimeNs t0, const FaultSpec& f) {
  const TimeNs start = t0 + offsetNs(f.start_s);
  std::vector<std::size_t> hit;
  if (!f.duration_s) {
    for (std::size_t i = 0; i < t_ns.size(); ++i) {
      if (t_ns[i] >= start - kTolNs) return {i};
    }
    return hit;
  }
  const TimeNs end = start + offsetNs(*f.duration_s);
  const bool open = f.kind == FaultKind::kImuGap;
  for (std::size_t i = 0; i < t_ns.size(); ++i) {
    const bool in = open ? (t_ns[i] > start + kTolNs && t_ns[i] < end - kTolNs)
                         : (t_ns[i] >= start - kTolNs && t_ns[i] < end - kTolNs);
    if (in) hit.push_back(i);
  }
  return hit;
}

Error faultError(const FaultSpec& f, const std::string& what) {
  return makeError("fault '" + f.text + "'", what);
}

Status applyImuFault(FaultWork& w, const FaultSpec& f, InjectedFault* rec) {
  std::vector<TimeNs> t_ns;
  for (const ImuRowText& r : w.imu) t_ns.push_back(r.t_ns);
  std::vector<std::size_t> hit = select(t_ns, w.t0, f);
  if (f.kind == FaultKind::kImuSwap) {
    // Pairs (i, i+1) from the first row hit; one swap without DURATION.
    std::vector<std::size_t> firsts;
    if (!hit.empty()) {
      const std::size_t last = f.duration_s ? hit.back() : hit.front() + 1;
      for (std::size_t i = hit.front(); i + 1 <= last && i + 1 < w.imu.size(); i += 2) {
        firsts.push_back(i);
      }
    }
    hit = firsts;
  }
  if (hit.empty()) return faultError(f, "hits no IMU row");
  w.imu_changed = true;
  rec->unit = f.kind == FaultKind::kImuSwap ? "swapped pairs" : "IMU rows";
  for (std::size_t i : hit) rec->stamps_ns.push_back(w.imu[i].t_ns);
  rec->count = hit.size();
  switch (f.kind) {
    case FaultKind::kImuGap:
      for (auto it = hit.rbegin(); it != hit.rend(); ++it) {
        w.imu.erase(w.imu.begin() + static_cast<std::ptrdiff_t>(*it));
      }
      break;
    case FaultKind::kImuDuplicate:
      for (auto it = hit.rbegin(); it != hit.rend(); ++it) {
        w.imu.insert(w.imu.begin() + static_cast<std::ptrdiff_t>(*it) + 1, w.imu[*it]);
      }
      break;
    case FaultKind::kImuSwap:
      for (std::size_t i : hit) std::swap(w.imu[i], w.imu[i + 1]);
      break;
    case FaultKind::kNanImu:
    case FaultKind::kInfImu:
      for (std::size_t i : hit) {
        const std::size_t col = 1 + static_cast<std::size_t>(w.rng() % 6);
        if (col >= w.imu[i].fields.size()) return faultError(f, "IMU row has too few columns");
        const bool negative = (w.rng() & 1u) != 0;
        w.imu[i].fields[col] = f.kind == FaultKind::kNanImu ? "nan" : (negative ? "-inf" : "inf");
        w.imu[i].non_finite = true;
      }
      break;
    default:
      break;
  }
  return Status::ok();
}

// Current stereo frames: original stamps of frames whose both rows are still listed.
std::vector<TimeNs> pairedStamps(const FaultWork& w) {
  std::vector<TimeNs> out;
  for (TimeNs t : w.frame_ns) {
    const CamRowText* a = w.row(0, t);
    const CamRowText* b = w.row(1, t);
    if (a != nullptr && b != nullptr && !a->removed && !b->removed) out.push_back(t);
  }
  return out;
}

Status applyFrameFault(FaultWork& w, const FaultSpec& f, InjectedFault* rec) {
  const std::vector<TimeNs> frames = pairedStamps(w);
  std::vector<std::size_t> hit = select(frames, w.t0, f);
  if (f.kind == FaultKind::kBrightness && !f.duration_s) {
    hit.clear();  // from START to the end
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (frames[i] >= w.t0 + offsetNs(f.start_s) - kTolNs) hit.push_back(i);
    }
  }
  if (hit.empty()) return faultError(f, "hits no stereo frame");
  rec->unit = f.kind == FaultKind::kDropRight ? "right images" : "stereo frames";
  if (f.kind == FaultKind::kTruncatePng || f.kind == FaultKind::kCorruptPng)
    rec->unit = "PNG files";
  rec->count = hit.size();
  double brightness = 1.0;
  if (f.kind == FaultKind::kBrightness) io::parseDouble(f.value, &brightness);
  double jitter_ms = 2.0;
  if (f.kind == FaultKind::kJitter && !f.value.empty()) io::parseDouble(f.value, &jitter_ms);
  const TimeNs jitter_ns = offsetNs(jitter_ms * 1e-3);
  for (std::size_t i : hit) {
    const TimeNs t = frames[i];
    rec->stamps_ns.push_back(t);
    CamRowText* rows[2] = {w.row(0, t), w.row(1, t)};
    switch (f.kind) {
      case FaultKind::kDropFrames:
        for (int c = 0; c < 2; ++c) w.removeRow(c, rows[c]);
        break;
      case FaultKind::kDropRight:
        if (f.value == "file") {
          w.deleteFile(1, *rows[1]);
        } else {
          w.removeRow(1, rows[1]);
        }
        break;
      case FaultKind::kJitter: {
        const auto span = static_cast<std::uint64_t>(2 * jitter_ns + 1);
        const TimeNs offset = static_cast<TimeNs>(w.rng() % span) - jitter_ns;
        for (int c = 0; c < 2; ++c) rows[c]->t_ns = t + offset;
        w.cam_changed[0] = w.cam_changed[1] = true;
        w.jittered.insert(t);
        break;
      }
      case FaultKind::kBlack:
      case FaultKind::kSaturate:
      case FaultKind::kBrightness:
        for (int c = 0; c < 2; ++c) {
          DSVIO_RETURN_IF_ERROR(w.changePixels(c, *rows[c], f.kind, brightness));
        }
        (f.kind == FaultKind::kBlack      ? w.black
         : f.kind == FaultKind::kSaturate ? w.saturated
                                          : w.brightened)
            .insert(t);
        break;
      case FaultKind::kTruncatePng:
      case FaultKind::kCorruptPng:
        DSVIO_RETURN_IF_ERROR(w.damageBytes(0, *rows[0], f.kind == FaultKind::kTruncatePng));
        break;
      default:
        break;
    }
  }
  return Status::ok();
}

Status applyTruncation(FaultWork& w, const FaultSpec& f, InjectedFault* rec) {
  const std::string which = f.value.empty() ? "imu" : f.value;
  std::vector<TimeNs> t_ns;
  if (which == "imu") {
    for (const ImuRowText& r : w.imu) t_ns.push_back(r.t_ns);
  } else {
    for (const CamRowText& r : w.cam[which == "cam0" ? 0 : 1]) {
      if (!r.removed) t_ns.push_back(r.t_ns);
    }
  }
  const std::vector<std::size_t> hit = select(t_ns, w.t0, f);
  if (hit.empty()) return faultError(f, "hits no row of " + which);
  if (w.truncation) return faultError(f, "only one truncate_csv per run");
  w.truncation = CsvTruncation{which, t_ns[hit.front()]};
  rec->unit = "CSV rows cut off";
  rec->count = t_ns.size() - hit.front();
  rec->stamps_ns.push_back(t_ns[hit.front()]);
  return Status::ok();
}

}  // namespace

Expected<CorruptionReport> corruptDataset(const CorruptOptions& o) {
  if (o.faults.empty()) return makeError("--faults", "no fault given");
  auto dataset = io::EurocDataset::open(o.input);
  if (!dataset) return dataset.error();
  auto work = FaultWork::load(*dataset, o.seed);
  if (!work) return work.error();
  FaultWork& w = *work;
  CorruptionReport report;
  report.input_mav0 = dataset->mav0Dir();
  report.output = o.output;
  report.first_frame_ns = w.t0;
  report.stereo_frames_in = dataset->size();
  report.imu_rows_in = w.imu.size();
  for (const FaultSpec& f : o.faults) {
    InjectedFault rec;
    rec.spec = f;
    switch (f.kind) {
      case FaultKind::kImuGap:
      case FaultKind::kImuDuplicate:
      case FaultKind::kImuSwap:
      case FaultKind::kNanImu:
      case FaultKind::kInfImu:
        DSVIO_RETURN_IF_ERROR(applyImuFault(w, f, &rec));
        break;
      case FaultKind::kTruncateCsv:
        DSVIO_RETURN_IF_ERROR(applyTruncation(w, f, &rec));
        break;
      default:
        DSVIO_RETURN_IF_ERROR(applyFrameFault(w, f, &rec));
        break;
    }
    report.faults.push_back(std::move(rec));
  }
  auto expected = w.count();
  if (!expected) return expected.error();
  report.expected = *expected;
  report.expected.frames_removed = report.stereo_frames_in - report.expected.stereo_frames;
  std::string notes = "dsvio corrupt of " + dataset->mav0Dir().string() + ", seed " +
                      std::to_string(o.seed) + ", faults:";
  for (const FaultSpec& f : o.faults) notes += " " + f.text;
  DSVIO_RETURN_IF_ERROR(w.write(o.input, o.output, o.overwrite, notes + "\n"));
  return report;
}

}  // namespace dsvio::faults
