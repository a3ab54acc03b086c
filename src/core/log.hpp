// The one logger of the library. It writes to stderr (never stdout, which belongs to the apps'
// results) and is configured once by the app; library code only calls the helpers below.
#pragma once

#include <spdlog/spdlog.h>

#include <memory>

namespace dsvio {

std::shared_ptr<spdlog::logger> logger();

enum class LogLevel { kDebug, kInfo, kWarn, kError, kOff };
void setLogLevel(LogLevel level);

}  // namespace dsvio
