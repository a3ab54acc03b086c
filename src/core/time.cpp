#include "core/time.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dsvio {

std::optional<TimeNs> parseSecondsToNs(std::string_view text) {
  if (text.empty()) return std::nullopt;
  size_t i = 0;
  bool negative = false;
  if (text[i] == '+' || text[i] == '-') negative = text[i++] == '-';
  TimeNs whole = 0;
  size_t int_digits = 0;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++int_digits) {
    if (whole > (INT64_MAX / 10 - 9) / kNsPerSec) return std::nullopt;
    whole = whole * 10 + (text[i] - '0');
  }
  TimeNs frac_ns = 0;
  size_t frac_digits = 0;
  bool round_up = false;
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++frac_digits) {
      if (frac_digits < 9) {
        frac_ns = frac_ns * 10 + (text[i] - '0');
      } else if (frac_digits == 9) {
        round_up = text[i] >= '5';
      }
    }
  }
  if (int_digits + frac_digits == 0) return std::nullopt;
  if (i != text.size()) {
    // Exponent or other syntax: fall back to strtod (only relative/short values take this path).
    std::string copy(text);
    char* end = nullptr;
    const double v = std::strtod(copy.c_str(), &end);
    if (end != copy.c_str() + copy.size() || !std::isfinite(v) || std::fabs(v) > 9.2e9) {
      return std::nullopt;
    }
    return secToNs(v);
  }
  for (size_t d = frac_digits; d < 9; ++d) frac_ns *= 10;
  TimeNs ns = whole * kNsPerSec + frac_ns + (round_up ? 1 : 0);
  return negative ? -ns : ns;
}

std::string formatNsAsSeconds(TimeNs t_ns) {
  const bool negative = t_ns < 0;
  const unsigned long long a = negative ? 0ULL - static_cast<unsigned long long>(t_ns)
                                        : static_cast<unsigned long long>(t_ns);
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", negative ? "-" : "", a / 1000000000ULL,
                a % 1000000000ULL);
  return buf;
}

}  // namespace dsvio
