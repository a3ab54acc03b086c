// The readers under fuzz take file paths: the fuzzer's bytes go into an anonymous in-memory file
// (memfd) opened as /proc/self/fd/N, rewritten for every input (no disk traffic, no leftovers).
#pragma once

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace dsvio::fuzz {

// Path of an in-memory file holding exactly `data`; "" when the file cannot be written.
inline std::string asFile(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("dsvio_fuzz", 0);
  if (fd < 0 || ftruncate(fd, 0) != 0 || lseek(fd, 0, SEEK_SET) != 0) return "";
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = write(fd, data + done, size - done);
    if (n <= 0) return "";
    done += static_cast<std::size_t>(n);
  }
  return "/proc/self/fd/" + std::to_string(fd);
}

}  // namespace dsvio::fuzz
