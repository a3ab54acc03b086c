#include "io/csv.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>

namespace dsvio::io {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t'; }

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && isBlank(s[b])) ++b;
  while (e > b && isBlank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::string columnLabel(std::size_t col, const std::string& name) {
  return "column " + std::to_string(col + 1) + " (" + name + ")";
}

Status fieldExists(const CsvTable& table, const CsvRow& row, std::size_t col,
                   const std::string& column_name) {
  if (col < row.fields.size()) return Status::ok();
  return makeError(table.where, columnLabel(col, column_name) + " is missing", row.line);
}

// Skips one leading '+', which std::from_chars does not accept ("+-1" stays invalid).
const char* numberBegin(const std::string& text) {
  const bool plus = text.size() > 1 && text[0] == '+' && text[1] != '-';
  return plus ? text.data() + 1 : text.data();
}

}  // namespace

std::vector<std::string> splitCsvLine(const std::string& line, CsvSeparator separator) {
  std::vector<std::string> fields;
  if (separator == CsvSeparator::kComma) {
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      fields.push_back(
          trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return fields;
  }
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i])) ++i;
    if (i == line.size()) break;
    const size_t b = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    fields.push_back(line.substr(b, i - b));
  }
  return fields;
}

Expected<CsvReader> CsvReader::open(const std::filesystem::path& path, CsvSeparator separator) {
  CsvReader r;
  r.table_.where = path.string();
  r.separator_ = separator;
  r.file_ = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*r.file_) return makeError(r.table_.where, "cannot open file");
  r.have_ahead_ = r.readRow(&r.ahead_, &r.ahead_unterminated_);
  if (!r.status_) return r.status_.error();
  return r;
}

// The next data row after blank lines, comments and the header, as readCsv splits it.
bool CsvReader::readRow(CsvRow* row, bool* unterminated) {
  while (std::getline(*file_, line_)) {
    *unterminated = file_->eof();  // getline stopped at the end, not at a '\n'
    ++line_no_;
    if (line_no_ == 1 && line_.compare(0, 3, "\xEF\xBB\xBF") == 0) line_.erase(0, 3);  // BOM
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    const std::string trimmed = trim(line_);
    if (trimmed.empty()) continue;
    if (trimmed[0] == '#') {
      if (!seen_data_or_header_) table_.header = trim(trimmed.substr(1));
      seen_data_or_header_ = true;
      continue;
    }
    if (!seen_data_or_header_ && std::isalpha(static_cast<unsigned char>(trimmed[0]))) {
      table_.header = trimmed;
      seen_data_or_header_ = true;
      continue;
    }
    seen_data_or_header_ = true;
    row->line = line_no_;
    row->fields = splitCsvLine(trimmed, separator_);
    return true;
  }
  if (file_->bad()) status_ = makeError(table_.where, "read error");
  return false;
}

std::size_t CsvReader::countLines(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::size_t lines = 0;
  char buf[1 << 16];
  while (file) {
    file.read(buf, sizeof buf);
    const std::streamsize n = file.gcount();
    for (std::streamsize i = 0; i < n; ++i) lines += buf[i] == '\n' ? 1 : 0;
  }
  return lines + 1;  // the last line may lack its '\n'
}

bool CsvReader::next(CsvRow* row, bool* is_last) {
  if (!have_ahead_) return false;
  *row = std::move(ahead_);
  const bool unterminated = ahead_unterminated_;
  have_ahead_ = readRow(&ahead_, &ahead_unterminated_);
  if (!have_ahead_) table_.last_row_unterminated = unterminated;
  if (is_last != nullptr) *is_last = !have_ahead_;
  return true;
}

Expected<CsvTable> readCsv(const std::filesystem::path& path, CsvSeparator separator) {
  auto reader = CsvReader::open(path, separator);
  if (!reader) return reader.error();
  CsvTable table;
  CsvRow row;
  while (reader->next(&row)) table.rows.push_back(std::move(row));
  if (!reader->status()) return reader->status().error();
  table.where = reader->table().where;
  table.header = reader->table().header;
  table.last_row_unterminated = reader->table().last_row_unterminated;
  return table;
}

Status checkColumnCount(const CsvTable& table, const CsvRow& row, std::size_t columns) {
  if (row.fields.size() == columns) return Status::ok();
  return makeError(table.where,
                   "expected " + std::to_string(columns) + " columns, found " +
                       std::to_string(row.fields.size()),
                   row.line);
}

Status checkColumnCount(const CsvTable& table, const CsvRow& row, std::size_t columns_a,
                        std::size_t columns_b) {
  if (row.fields.size() == columns_a || row.fields.size() == columns_b) return Status::ok();
  return makeError(table.where,
                   "expected " + std::to_string(columns_a) + " or " + std::to_string(columns_b) +
                       " columns, found " + std::to_string(row.fields.size()),
                   row.line);
}

bool parseInt64(const std::string& text, long long* value) {
  const char* b = numberBegin(text);
  const char* e = text.data() + text.size();
  if (b == e) return false;
  const auto r = std::from_chars(b, e, *value);
  return r.ec == std::errc() && r.ptr == e;
}

bool parseDouble(const std::string& text, double* value) {
  const char* b = numberBegin(text);
  const char* e = text.data() + text.size();
  if (b == e) return false;
  const auto r = std::from_chars(b, e, *value, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e;
}

Expected<TimeNs> parseNsField(const CsvTable& table, const CsvRow& row, std::size_t col,
                              const std::string& column_name) {
  DSVIO_RETURN_IF_ERROR(fieldExists(table, row, col, column_name));
  long long v = 0;
  if (!parseInt64(row.fields[col], &v)) {
    return makeError(table.where,
                     columnLabel(col, column_name) + ": '" + row.fields[col] +
                         "' is not an integer timestamp in ns",
                     row.line);
  }
  return static_cast<TimeNs>(v);
}

Expected<double> parseDoubleField(const CsvTable& table, const CsvRow& row, std::size_t col,
                                  const std::string& column_name) {
  DSVIO_RETURN_IF_ERROR(fieldExists(table, row, col, column_name));
  double v = 0;
  if (!parseDouble(row.fields[col], &v)) {
    return makeError(table.where,
                     columnLabel(col, column_name) + ": '" + row.fields[col] + "' is not a number",
                     row.line);
  }
  if (!std::isfinite(v)) {
    return makeError(table.where,
                     columnLabel(col, column_name) + ": '" + row.fields[col] + "' is not finite",
                     row.line);
  }
  return v;
}

Expected<TimeNs> parseSecondsField(const CsvTable& table, const CsvRow& row, std::size_t col,
                                   const std::string& column_name) {
  DSVIO_RETURN_IF_ERROR(fieldExists(table, row, col, column_name));
  const auto t_ns = parseSecondsToNs(row.fields[col]);
  if (!t_ns) {
    return makeError(table.where,
                     columnLabel(col, column_name) + ": '" + row.fields[col] +
                         "' is not a finite time in seconds",
                     row.line);
  }
  return *t_ns;
}

// Parses `n` consecutive finite doubles starting at column `first`.
Status parseDoubleFields(const CsvTable& table, const CsvRow& row, std::size_t first, std::size_t n,
                         const char* const* names, double* out) {
  for (std::size_t i = 0; i < n; ++i) {
    auto v = parseDoubleField(table, row, first + i, names[first + i]);
    if (!v) return v.error();
    out[i] = *v;
  }
  return Status::ok();
}

Status checkIncreasingTime(const CsvTable& table, const CsvRow& row, bool has_previous,
                           TimeNs previous_ns, TimeNs t_ns) {
  if (!has_previous || t_ns > previous_ns) return Status::ok();
  return makeError(table.where,
                   std::string("timestamp ") + std::to_string(t_ns) +
                       (t_ns == previous_ns ? " is duplicated (same as the previous row)"
                                            : " goes backwards (previous row is " +
                                                  std::to_string(previous_ns) + ")"),
                   row.line);
}

// Quaternions in files carry rounding; accept near-unit ones and normalize, reject the rest.
Expected<Eigen::Quaterniond> parseUnitQuaternion(const CsvTable& table, const CsvRow& row, double w,
                                                 double x, double y, double z) {
  Eigen::Quaterniond q(w, x, y, z);
  const double n = q.norm();
  if (std::fabs(n - 1.0) > 0.05) {
    return makeError(table.where, "quaternion is not unit (norm " + std::to_string(n) + ")",
                     row.line);
  }
  q.normalize();
  return q;
}

Status checkHasRows(const CsvTable& table, std::size_t n, const char* what) {
  if (n > 0) return Status::ok();
  return makeError(table.where, std::string("file holds no ") + what);
}

}  // namespace dsvio::io
