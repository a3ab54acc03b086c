// Reading of the plain-text tables EuRoC ASL folders and TUM trajectories are made of.
//
// One reader for both: EuRoC CSV (`#` header line, comma-separated, optional spaces) and
// whitespace-separated text (TUM). CRLF line ends, a UTF-8 BOM, `#` comments and blank lines are
// tolerated. Every row keeps its 1-based line number so that a bad field can be reported as
// "FILE:LINE: column 3 (w_RS_S_y [rad s^-1]): 'abc' is not a number".
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "core/time.hpp"

namespace dsvio::io {

enum class CsvSeparator { kComma, kWhitespace };

struct CsvRow {
  long line = 0;                    // 1-based line number in the file
  std::vector<std::string> fields;  // trimmed of spaces and tabs
};

struct CsvTable {
  std::string where;         // the file as named in error messages
  std::string header;        // first `#` comment line (without `#`), or a leading text line
  std::vector<CsvRow> rows;  // data rows, in file order
  bool last_row_unterminated = false;  // the file ends inside the last row (no newline after it)
};

// Reads a file row by row without holding it (IMU and ground-truth files of long sequences are
// hundreds of MB as text). Rows, header and line numbers are those readCsv gives; table() has the
// file name and header for the field parsers below (its `rows` stay empty).
class CsvReader {
 public:
  static Expected<CsvReader> open(const std::filesystem::path& path,
                                  CsvSeparator separator = CsvSeparator::kComma);
  // The next data row; false at the end (or on a read error: then status() says so). `is_last`
  // (may be null) tells whether no data row follows it.
  bool next(CsvRow* row, bool* is_last = nullptr);
  const Status& status() const { return status_; }
  // where, header; last_row_unterminated once the last row has been returned.
  const CsvTable& table() const { return table_; }
  // Lines in the file (an upper bound on the data rows, to reserve once instead of growing a
  // vector to twice its size); 0 when it cannot be read.
  static std::size_t countLines(const std::filesystem::path& path);

 private:
  bool readRow(CsvRow* row, bool* unterminated);

  std::unique_ptr<std::ifstream> file_;
  CsvSeparator separator_ = CsvSeparator::kComma;
  CsvTable table_;
  Status status_;
  long line_no_ = 0;
  bool seen_data_or_header_ = false;
  bool have_ahead_ = false, ahead_unterminated_ = false;
  CsvRow ahead_;
  std::string line_;
};

// Reads the whole file. A first non-comment line that starts with a letter is taken as a header
// (some tools omit the `#`). Fails only when the file cannot be read.
Expected<CsvTable> readCsv(const std::filesystem::path& path,
                           CsvSeparator separator = CsvSeparator::kComma);

// Splits one line the way readCsv does (exposed for format detection and tests).
std::vector<std::string> splitCsvLine(const std::string& line, CsvSeparator separator);

// Error unless the row has exactly `columns` fields (or, with two values, one of them).
Status checkColumnCount(const CsvTable& table, const CsvRow& row, std::size_t columns);
Status checkColumnCount(const CsvTable& table, const CsvRow& row, std::size_t columns_a,
                        std::size_t columns_b);

// Field parsers; `col` is 0-based, messages name it 1-based with `column_name`.
// Integer nanoseconds, exact (no double on the way).
Expected<TimeNs> parseNsField(const CsvTable& table, const CsvRow& row, std::size_t col,
                              const std::string& column_name);
// A finite double; "nan"/"inf" give a "not finite" error.
Expected<double> parseDoubleField(const CsvTable& table, const CsvRow& row, std::size_t col,
                                  const std::string& column_name);
// Decimal seconds to ns with parseSecondsToNs (TUM).
Expected<TimeNs> parseSecondsField(const CsvTable& table, const CsvRow& row, std::size_t col,
                                   const std::string& column_name);

// Locale-independent whole-string number parsing (leading '+' allowed); nullopt on any junk.
bool parseInt64(const std::string& text, long long* value);
bool parseDouble(const std::string& text, double* value);

// Row checks shared by the EuRoC and TUM readers.
// `n` consecutive finite doubles from column `first`, named by names[first + i].
Status parseDoubleFields(const CsvTable& table, const CsvRow& row, std::size_t first, std::size_t n,
                         const char* const* names, double* out);
// Error (duplicated / goes backwards) unless t_ns is after previous_ns (when has_previous).
Status checkIncreasingTime(const CsvTable& table, const CsvRow& row, bool has_previous,
                           TimeNs previous_ns, TimeNs t_ns);
// Near-unit quaternions (rounding in files) are normalized; others are an error.
Expected<Eigen::Quaterniond> parseUnitQuaternion(const CsvTable& table, const CsvRow& row, double w,
                                                 double x, double y, double z);
// "file holds no <what>" when n is 0.
Status checkHasRows(const CsvTable& table, std::size_t n, const char* what);

}  // namespace dsvio::io
