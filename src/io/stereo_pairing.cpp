#include "io/stereo_pairing.hpp"

namespace dsvio::io {

StereoPairing pairByStamp(const std::vector<TimeNs>& left_t_ns,
                          const std::vector<TimeNs>& right_t_ns) {
  StereoPairing out;
  out.frames.reserve(left_t_ns.size());
  std::size_t i = 0, j = 0;
  while (i < left_t_ns.size() || j < right_t_ns.size()) {
    if (j == right_t_ns.size() || (i < left_t_ns.size() && left_t_ns[i] < right_t_ns[j])) {
      out.frames.push_back({left_t_ns[i], i, StereoPairing::kAbsent});
      out.left_only.push_back(i++);
    } else if (i == left_t_ns.size() || right_t_ns[j] < left_t_ns[i]) {
      out.right_only.push_back(j++);
    } else {
      out.frames.push_back({left_t_ns[i], i, j});
      ++i, ++j;
    }
  }
  return out;
}

std::string unpairedImagesWarning(const std::string& where, std::size_t count, TimeNs first_t_ns,
                                  const char* other, const char* what) {
  return where + ": " + std::to_string(count) + " image(s) have no " + other +
         " image with the same stamp and are " + what + " (first at " +
         formatNsAsSeconds(first_t_ns) + " s)";
}

}  // namespace dsvio::io
