#include "core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace dsvio {

std::shared_ptr<spdlog::logger> logger() {
  // Function-local static: created on first use, thread-safe, no global constructor order issues.
  static std::shared_ptr<spdlog::logger> instance = [] {
    auto l = spdlog::stderr_color_mt("dsvio");
    l->set_pattern("[%l] %v");
    l->set_level(spdlog::level::warn);
    return l;
  }();
  return instance;
}

void setLogLevel(LogLevel level) {
  static constexpr spdlog::level::level_enum kMap[] = {spdlog::level::debug, spdlog::level::info,
                                                       spdlog::level::warn, spdlog::level::err,
                                                       spdlog::level::off};
  logger()->set_level(kMap[static_cast<int>(level)]);
}

}  // namespace dsvio
