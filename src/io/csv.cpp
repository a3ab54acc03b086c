#include "io/csv.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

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

Expected<CsvTable> readCsv(const std::filesystem::path& path, CsvSeparator separator) {
  CsvTable table;
  table.where = path.string();
  std::ifstream file(path, std::ios::binary);
  if (!file) return makeError(table.where, "cannot open file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) return makeError(table.where, "read error");
  std::string text = buffer.str();
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // UTF-8 BOM

  bool seen_data_or_header = false;
  long line_no = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    const bool unterminated = end == std::string::npos;
    if (unterminated) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string trimmed = trim(line);
    if (trimmed.empty()) continue;
    if (trimmed[0] == '#') {
      if (!seen_data_or_header) table.header = trim(trimmed.substr(1));
      seen_data_or_header = true;
      continue;
    }
    if (!seen_data_or_header && std::isalpha(static_cast<unsigned char>(trimmed[0]))) {
      table.header = trimmed;
      seen_data_or_header = true;
      continue;
    }
    seen_data_or_header = true;
    table.rows.push_back(CsvRow{line_no, splitCsvLine(trimmed, separator)});
    table.last_row_unterminated = unterminated;
  }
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

}  // namespace dsvio::io
