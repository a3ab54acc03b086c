// libFuzzer target: the EuRoC CSV readers (generic table, IMU, ground truth in 8 or 17 columns,
// trajectory format detection) on arbitrary bytes. They must return a value or an error, never
// crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "io/csv.hpp"
#include "io/trajectory_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = dsvio::fuzz::asFile(data, size);
  if (path.empty()) return 0;
  using namespace dsvio::io;
  for (CsvSeparator sep : {CsvSeparator::kComma, CsvSeparator::kWhitespace}) {
    const auto table = readCsv(path, sep);
    if (!table) continue;
    for (const CsvRow& row : table->rows) {
      for (std::size_t col = 0; col < row.fields.size() && col < 3; ++col) {
        (void)parseNsField(*table, row, col, "c");
        (void)parseDoubleField(*table, row, col, "c");
        (void)parseSecondsField(*table, row, col, "c");
      }
      (void)checkColumnCount(*table, row, 7);
    }
  }
  (void)readEurocImu(path);
  (void)readEurocGroundTruth(path);
  (void)readTrajectory(path);
  return 0;
}
