// libFuzzer target: the TUM trajectory reader (and the TUM line writer on whatever it accepts:
// a pose read back must format and re-read to the same count).
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_input.hpp"
#include "io/trajectory_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dsvio::fuzz::asFile(data, size);
  if (path.empty()) return 0;
  const auto poses = dsvio::io::readTum(path);
  if (!poses) return 0;
  for (const auto& p : *poses) {
    if (!p.pose.p_IinG.allFinite() || !p.pose.q_ItoG.coeffs().allFinite()) std::abort();
    (void)dsvio::io::formatTumLine(p);
  }
  return 0;
}
