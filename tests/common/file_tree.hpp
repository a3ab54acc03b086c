// Every regular file under a folder with its bytes, keyed by relative path: what tests compare
// when "the same seed gives the same bytes".
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace dsvio::test {

inline std::map<std::string, std::string> readTree(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream f(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    files[std::filesystem::relative(e.path(), root).string()] = ss.str();
  }
  return files;
}

}  // namespace dsvio::test
