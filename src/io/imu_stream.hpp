// IMU samples pulled one at a time, in order: how a run reads a sequence's IMU without holding
// it (EurocImuReader streams a CSV; VectorImuStream walks samples already in memory).
#pragma once

#include <cstddef>
#include <vector>

#include "core/status.hpp"
#include "core/types.hpp"

namespace dsvio::io {

// IMU samples in order, pulled one at a time.
class ImuStream {
 public:
  virtual ~ImuStream() = default;
  // The next sample into *sample, or *done = true at the end.
  virtual Status next(ImuSample* sample, bool* done) = 0;
};

// Over samples held in memory (which must outlive the stream).
class VectorImuStream : public ImuStream {
 public:
  explicit VectorImuStream(const std::vector<ImuSample>& samples) : samples_(&samples) {}
  Status next(ImuSample* sample, bool* done) override {
    *done = next_ == samples_->size();
    if (!*done) *sample = (*samples_)[next_++];
    return Status::ok();
  }

 private:
  const std::vector<ImuSample>* samples_;
  std::size_t next_ = 0;
};

}  // namespace dsvio::io
