// Text helpers of the replay tests: a file's bytes, its lines with their line ends, and the rows a
// replay of a stamp window should copy (selected here independently of the code under test).
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dsvio::test {

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Lines with their line ends.
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    const std::size_t next = eol == std::string::npos ? text.size() : eol + 1;
    out.push_back(text.substr(pos, next - pos));
    pos = next;
  }
  return out;
}

inline long long stampOf(const std::string& line) {
  return std::stoll(line.substr(0, line.find(',')));
}

// Header plus the data lines with stamps in [lo, hi]: the expected replayed file.
inline std::string expectedRows(const std::string& text, long long lo, long long hi) {
  std::string out;
  for (const std::string& l : lines(text)) {
    if (l[0] == '#') {
      out += l;
    } else if (stampOf(l) >= lo && stampOf(l) <= hi) {
      out += l;
    }
  }
  return out;
}

}  // namespace dsvio::test
