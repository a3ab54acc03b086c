#include "core/text_file.hpp"

#include <charconv>
#include <cstdio>
#include <system_error>

namespace dsvio {

Status writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::string where = path.string();
  const std::filesystem::path tmp = where + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return makeError(where, "cannot create " + tmp.string());
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp, path, ec);
  if (!ok || ec) {
    std::filesystem::remove(tmp, ec);
    return makeError(where, "write failed" + (ec ? ": " + ec.message() : std::string()));
  }
  return Status::ok();
}

std::string formatDoubleRoundTrip(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), value);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n': nan/inf stay as they are
  return s;
}

}  // namespace dsvio
