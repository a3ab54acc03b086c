// Time is int64 nanoseconds everywhere inside dsvio (EuRoC stamps are epoch ns and do not fit a
// double exactly). Seconds appear only at file boundaries (TUM), converted here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dsvio {

using TimeNs = std::int64_t;

constexpr TimeNs kNsPerSec = 1'000'000'000;

inline double nsToSec(TimeNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }
// Durations only: for absolute epoch times use parseSecondsToNs on the original text.
inline TimeNs secToNs(double t_s) {
  return static_cast<TimeNs>(t_s * 1e9 + (t_s >= 0 ? 0.5 : -0.5));
}

// Parses decimal seconds ("1403636580.838555392", "1.5e-3", "-2") to ns without going through a
// double when the text is plain decimal, so epoch stamps keep every digit. Rounds to the nearest
// ns.
std::optional<TimeNs> parseSecondsToNs(std::string_view text);

// Formats ns as seconds with all nine decimals ("1403636580.838555392"): exact and reversible.
std::string formatNsAsSeconds(TimeNs t_ns);

}  // namespace dsvio
