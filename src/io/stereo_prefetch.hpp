// Image decode off the frame thread: a bounded read-ahead over a StereoSequence.
//
// Decoding a EuRoC PNG pair costs about as much as tracking and estimating the frame, so with
// `depth` > 0 a worker thread decodes the next `depth` stereo pairs (in order, one at a time) while
// the caller processes the current one. The caller takes frames 0, 1, 2, ... in order and gets
// exactly what loadStereo(k) returns (decoding is deterministic), so a run's output is the same bit
// for bit with or without read-ahead. With depth 0 take() simply calls loadStereo on the caller's
// thread. Memory is bounded by `depth` decoded pairs.
//
// While a prefetcher lives, it is the only caller of the sequence's loadStereo (sequences need not
// be safe for concurrent loads); the other const accessors may be used from the caller's thread.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <thread>

#include "core/status.hpp"
#include "core/types.hpp"
#include "io/stereo_sequence.hpp"

namespace dsvio::io {

struct PrefetchedFrame {
  Expected<StereoImages> images = makeError("prefetch", "no frame");
  double decode_ms = 0.0;  // wall time of loadStereo, on whichever thread ran it
  double wait_ms = 0.0;    // wall time take() blocked the caller (all of decode_ms with depth 0)
};

class StereoPrefetcher {
 public:
  StereoPrefetcher(const StereoSequence& sequence, std::size_t depth);
  ~StereoPrefetcher();  // stops the worker (frames not taken are dropped)
  StereoPrefetcher(const StereoPrefetcher&) = delete;
  StereoPrefetcher& operator=(const StereoPrefetcher&) = delete;

  // The next frame in order (the first call gives frame 0); call at most sequence.size() times.
  PrefetchedFrame take();

 private:
  void work();

  const StereoSequence& sequence_;
  const std::size_t depth_;
  std::size_t next_take_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<PrefetchedFrame> ready_;  // decoded, in frame order
  bool stop_ = false;
  std::thread worker_;  // last: started once the members above exist
};

}  // namespace dsvio::io
