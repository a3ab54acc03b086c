// Writing a whole text file so that a failure never leaves a file that looks complete: the text is
// written to "<path>.tmp" and renamed over <path> only when every byte is on disk.
#pragma once

#include <filesystem>
#include <string>

#include "core/status.hpp"

namespace dsvio {

Status writeFileAtomically(const std::filesystem::path& path, const std::string& text);

// Shortest text that reads back to the same double, always with a '.' or an exponent so that
// YAML/Python readers see a float ("1.0", "0.002", "1.76187114e-05").
std::string formatDoubleRoundTrip(double value);

}  // namespace dsvio
