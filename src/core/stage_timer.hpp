// Timing of one processing stage in both wall time and the calling thread's CPU time.
//
// Wall time is what a live system sees; thread CPU time is what the stage costs, and the only one
// of the two that means anything on a loaded, shared machine (a preempted frame shows a wall spike
// but no CPU spike). Both in milliseconds.
#pragma once

#include <time.h>

#include <chrono>

namespace dsvio {

// CPU time consumed by the calling thread so far, in ms (0 where the clock is unavailable).
inline double threadCpuMs() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct StageTime {
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
  StageTime& operator+=(const StageTime& o) {
    wall_ms += o.wall_ms;
    cpu_ms += o.cpu_ms;
    return *this;
  }
};

class StageTimer {
 public:
  StageTimer() : wall0_(std::chrono::steady_clock::now()), cpu0_(threadCpuMs()) {}
  StageTime elapsed() const {
    return {std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0_)
                .count(),
            threadCpuMs() - cpu0_};
  }

 private:
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

}  // namespace dsvio
