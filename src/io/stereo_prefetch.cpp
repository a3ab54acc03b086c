#include "io/stereo_prefetch.hpp"

#include <chrono>
#include <utility>

namespace dsvio::io {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

PrefetchedFrame load(const StereoSequence& sequence, std::size_t k) {
  PrefetchedFrame f;
  const auto t0 = Clock::now();
  f.images = sequence.loadStereo(k);
  f.decode_ms = msSince(t0);
  return f;
}

}  // namespace

StereoPrefetcher::StereoPrefetcher(const StereoSequence& sequence, std::size_t depth)
    : sequence_(sequence), depth_(depth) {
  if (depth_ > 0 && sequence_.size() > 0) worker_ = std::thread([this] { work(); });
}

StereoPrefetcher::~StereoPrefetcher() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void StereoPrefetcher::work() {
  for (std::size_t k = 0; k < sequence_.size(); ++k) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return stop_ || ready_.size() < depth_; });
      if (stop_) return;
    }
    PrefetchedFrame f = load(sequence_, k);  // outside the lock: this is the work
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ready_.push_back(std::move(f));
    }
    changed_.notify_all();
  }
}

PrefetchedFrame StereoPrefetcher::take() {
  const std::size_t k = next_take_++;
  if (!worker_.joinable()) {
    PrefetchedFrame f = k < sequence_.size()
                            ? load(sequence_, k)
                            : PrefetchedFrame{makeError(sequence_.sourceName(),
                                                        "prefetch: frame index out of range"),
                                              0.0, 0.0};
    f.wait_ms = f.decode_ms;
    return f;
  }
  if (k >= sequence_.size()) {
    return {makeError(sequence_.sourceName(), "prefetch: frame index out of range"), 0.0, 0.0};
  }
  const auto t0 = Clock::now();
  PrefetchedFrame f;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !ready_.empty(); });
    f = std::move(ready_.front());
    ready_.pop_front();
  }
  changed_.notify_all();
  f.wait_ms = msSince(t0);
  return f;
}

}  // namespace dsvio::io
