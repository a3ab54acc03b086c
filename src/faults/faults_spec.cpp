#include "faults/faults_spec.hpp"

#include <array>
#include <cmath>
#include <utility>

#include "io/csv.hpp"

namespace dsvio::faults {
namespace {

struct KindInfo {
  FaultKind kind;
  const char* name;
  bool needs_duration;
  bool takes_value;
  const char* help;
};

constexpr std::array<KindInfo, 14> kKinds{{
    {FaultKind::kDropFrames, "drop_frames", false, false,
     "stereo frames removed (rows and files of both cameras)"},
    {FaultKind::kDropRight, "drop_right", false, true,
     "right image removed (cam1 row and file); =file deletes the file only"},
    {FaultKind::kImuGap, "imu_gap", true, false,
     "IMU rows strictly inside (START, START+DURATION) removed"},
    {FaultKind::kImuDuplicate, "imu_dup", false, false, "IMU rows written twice"},
    {FaultKind::kImuSwap, "imu_swap", false, false,
     "adjacent IMU rows swapped (out of order), pairs from START"},
    {FaultKind::kJitter, "jitter", false, true,
     "frame stamps (both cameras) moved by U[-MS, MS] ms, =MS (default 2)"},
    {FaultKind::kNanImu, "nan_imu", false, false, "one value of the IMU row set to nan"},
    {FaultKind::kInfImu, "inf_imu", false, false, "one value of the IMU row set to +-inf"},
    {FaultKind::kBlack, "black", false, false, "both images all 0 (lens cap)"},
    {FaultKind::kSaturate, "saturate", false, false, "both images all 255 (light switch)"},
    {FaultKind::kBrightness, "brightness", false, true,
     "both images scaled by =F (required); no DURATION: to the end"},
    {FaultKind::kTruncatePng, "truncate_png", false, false, "left PNG cut to half its length"},
    {FaultKind::kCorruptPng, "corrupt_png", false, false,
     "16 bytes in the middle of the left PNG replaced"},
    {FaultKind::kTruncateCsv, "truncate_csv", false, true,
     "CSV cut inside the row at START, rest gone; =imu (default), cam0 or cam1"},
}};

const KindInfo* findKind(const std::string& name) {
  for (const KindInfo& k : kKinds) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

const KindInfo& info(FaultKind kind) {
  for (const KindInfo& k : kKinds) {
    if (k.kind == kind) return k;
  }
  return kKinds[0];
}

std::vector<std::string> splitOn(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string::size_type begin = 0;
  while (true) {
    const auto end = text.find(separator, begin);
    parts.push_back(text.substr(begin, end - begin));
    if (end == std::string::npos) return parts;
    begin = end + 1;
  }
}

Expected<FaultSpec> parseOne(const std::string& text) {
  const auto fail = [&](const std::string& what) {
    return makeError("fault '" + text + "'", what);
  };
  FaultSpec f;
  f.text = text;
  const auto at = text.find('@');
  if (at == std::string::npos) return fail("expected KIND@START[:DURATION][=VALUE]");
  const KindInfo* kind = findKind(text.substr(0, at));
  if (kind == nullptr) {
    return fail("unknown kind '" + text.substr(0, at) + "' (see dsvio corrupt --help)");
  }
  f.kind = kind->kind;
  std::string rest = text.substr(at + 1);
  const auto eq = rest.find('=');
  if (eq != std::string::npos) {
    f.value = rest.substr(eq + 1);
    rest = rest.substr(0, eq);
    if (!kind->takes_value) return fail(std::string(kind->name) + " takes no =VALUE");
    if (f.value.empty()) return fail("empty =VALUE");
  }
  const auto colon = rest.find(':');
  double start = 0.0;
  if (!io::parseDouble(rest.substr(0, colon), &start) || !std::isfinite(start) || start < 0.0) {
    return fail("START '" + rest.substr(0, colon) + "' is not a number of seconds >= 0");
  }
  f.start_s = start;
  if (colon != std::string::npos) {
    double duration = 0.0;
    if (!io::parseDouble(rest.substr(colon + 1), &duration) || !std::isfinite(duration) ||
        duration <= 0.0) {
      return fail("DURATION '" + rest.substr(colon + 1) + "' is not a number of seconds > 0");
    }
    f.duration_s = duration;
  }
  if (kind->needs_duration && !f.duration_s) {
    return fail(std::string(kind->name) + " needs a DURATION (" + kind->name + "@START:DURATION)");
  }
  double number = 0.0;
  switch (f.kind) {
    case FaultKind::kDropRight:
      if (!f.value.empty() && f.value != "file") return fail("drop_right takes only =file");
      break;
    case FaultKind::kJitter:
      if (!f.value.empty() &&
          (!io::parseDouble(f.value, &number) || !(number > 0.0) || number >= 25.0)) {
        return fail("jitter =MS must be in (0, 25) ms (frames must stay in order)");
      }
      break;
    case FaultKind::kBrightness:
      if (f.value.empty() || !io::parseDouble(f.value, &number) || !(number >= 0.0) ||
          !std::isfinite(number)) {
        return fail("brightness needs a factor >= 0 (brightness@START=F)");
      }
      break;
    case FaultKind::kTruncateCsv:
      if (f.duration_s) return fail("truncate_csv takes no DURATION");
      if (!f.value.empty() && f.value != "imu" && f.value != "cam0" && f.value != "cam1") {
        return fail("truncate_csv takes =imu, =cam0 or =cam1");
      }
      break;
    default:
      break;
  }
  return f;
}

}  // namespace

std::string toString(FaultKind kind) { return info(kind).name; }

Expected<std::vector<FaultSpec>> parseFaultSpec(const std::string& spec) {
  if (spec.empty()) return makeError("--faults", "empty fault list");
  std::vector<FaultSpec> specs;
  for (const std::string& part : splitOn(spec, ',')) {
    if (part.empty()) return makeError("--faults '" + spec + "'", "empty fault (two commas?)");
    auto f = parseOne(part);
    if (!f) return f.error();
    specs.push_back(std::move(*f));
  }
  return specs;
}

std::string faultSpecHelp() {
  std::string s =
      "SPEC = FAULT[,FAULT...], FAULT = KIND@START[:DURATION][=VALUE]\n"
      "START, DURATION: seconds from the first stereo frame. Without DURATION one item is hit\n"
      "(the first frame or IMU row at or after START); with it, every item in\n"
      "[START, START+DURATION). Faults apply in the order given. KIND:\n";
  for (const KindInfo& k : kKinds) {
    std::string name = k.name;
    name.resize(14, ' ');
    s += "  " + name + k.help + "\n";
  }
  s += "e.g. drop_frames@3,drop_frames@6:1,imu_gap@9:0.3,nan_imu@11,black@13:0.5,"
       "brightness@15=0.5\n";
  return s;
}

}  // namespace dsvio::faults
