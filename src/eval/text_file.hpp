// Writing an output file so that it is complete or absent: the text goes to "<path>.tmp" first and
// is renamed onto <path> only once fully written (a crash or full disk never leaves a truncated
// report looking complete).
#pragma once

#include <filesystem>
#include <string>

#include "core/status.hpp"

namespace dsvio::eval {

Status writeTextFileAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace dsvio::eval
