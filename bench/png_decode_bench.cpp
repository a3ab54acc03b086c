// PNG decode per image: OpenCV's imdecode (what io used first), libpng's simplified API (what io
// used next, and still uses for PNG kinds other than 8-bit gray), io::decodePngGray (io/png_gray8's
// libdeflate path for these images) and io::readGrayImage (file read + chunk/CRC check + decode).
// Input: the real MH_01_easy_0to10s cam0 images (752x480 gray) under DSVIO_EUROC_DIR (default
// build/test_data/euroc), all held in memory so that the disk is not measured. The allocator is
// set up as `dsvio` sets it (apps/main.cpp), so that freed image buffers are reused, not refaulted.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "io/image_file.hpp"
#include "io/png_codec.hpp"

namespace {

namespace fs = std::filesystem;

const bool kAllocatorAsInDsvio = [] {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  return true;
}();

struct Files {
  std::vector<fs::path> paths;
  std::vector<std::vector<std::uint8_t>> bytes;
};

const Files& files() {
  static const Files f = [] {
    Files out;
    const char* env = std::getenv("DSVIO_EUROC_DIR");
    const fs::path dir = fs::path(env != nullptr ? env : "build/test_data/euroc") /
                         "MH_01_easy_0to10s" / "mav0" / "cam0" / "data";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) out.paths.push_back(e.path());
    std::sort(out.paths.begin(), out.paths.end());
    for (const auto& p : out.paths) {
      std::ifstream in(p, std::ios::binary);
      out.bytes.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return out;
  }();
  return f;
}

void BM_OpenCvImdecode(benchmark::State& state) {
  const Files& f = files();
  if (f.bytes.empty()) return state.SkipWithError("no images (set DSVIO_EUROC_DIR)");
  size_t k = 0;
  for (auto _ : state) {
    auto& b = const_cast<std::vector<std::uint8_t>&>(f.bytes[k++ % f.bytes.size()]);
    cv::Mat m = cv::imdecode(cv::Mat(1, static_cast<int>(b.size()), CV_8UC1, b.data()),
                             cv::IMREAD_GRAYSCALE);
    benchmark::DoNotOptimize(m.data);
  }
}
BENCHMARK(BM_OpenCvImdecode)->Unit(benchmark::kMillisecond);

void BM_LibpngSimplifiedApi(benchmark::State& state) {
  const Files& f = files();
  if (f.bytes.empty()) return state.SkipWithError("no images (set DSVIO_EUROC_DIR)");
  size_t k = 0;
  for (auto _ : state) {
    auto img = dsvio::io::decodePngGrayLibpng(f.bytes[k++ % f.bytes.size()], "bench");
    benchmark::DoNotOptimize(img.isOk());
  }
}
BENCHMARK(BM_LibpngSimplifiedApi)->Unit(benchmark::kMillisecond);

void BM_DecodePngGray(benchmark::State& state) {
  const Files& f = files();
  if (f.bytes.empty()) return state.SkipWithError("no images (set DSVIO_EUROC_DIR)");
  size_t k = 0;
  for (auto _ : state) {
    auto img = dsvio::io::decodePngGray(f.bytes[k++ % f.bytes.size()], "bench");
    benchmark::DoNotOptimize(img.isOk());
  }
}
BENCHMARK(BM_DecodePngGray)->Unit(benchmark::kMillisecond);

void BM_ReadGrayImage(benchmark::State& state) {
  const Files& f = files();
  if (f.paths.empty()) return state.SkipWithError("no images (set DSVIO_EUROC_DIR)");
  size_t k = 0;
  for (auto _ : state) {
    auto img = dsvio::io::readGrayImage(f.paths[k++ % f.paths.size()]);
    benchmark::DoNotOptimize(img.isOk());
  }
}
BENCHMARK(BM_ReadGrayImage)->Unit(benchmark::kMillisecond);

}  // namespace
