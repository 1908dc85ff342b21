// The floor family: what writing a render's framebuffer costs by itself.
// Each frame writes a 1024x768 RGB float image (9 MB, 3 floats a pixel, in a
// std::vector as the render rows' images are) from a pattern in L1, in one
// of two orders:
// - tile-order: the renderer's, 16x16 tiles band by band, each tile's 16
//   rows of 192 bytes one image row apart;
// - row-order: the same bytes, an image row at a time.
// On N threads each thread writes a contiguous 1/N of the bands every frame,
// as the renderer's home shares do (kernel/src/workers.hpp). A render
// writes its tiles with spheres in tile order and fills its sky in row
// order (kernel/src/render.cpp): the rows are the memory system's part of a
// frame's cycle budget (docs/profiling.md).
#include <cstring>
#include <string>
#include <vector>

#include "families.hpp"
#include "suite.hpp"

namespace raypack::bench {
namespace {

constexpr uint32_t kWidth = 1024, kHeight = 768, kTile = 16;

enum class Order { Tile, Row };

void bm_store(benchmark::State& state, Order order) {
  // One image shared by the benchmark's threads, as a render's framebuffer
  // is; thread 0 makes it before the others start and frees it at the end.
  static std::vector<float>* image = nullptr;
  if (state.thread_index() == 0) image = new std::vector<float>(std::size_t(kWidth) * kHeight * 3, 0.f);
  const std::size_t pitch = std::size_t(kWidth) * 3;
  const uint32_t bands = kHeight / kTile;
  const uint32_t first = bands * uint32_t(state.thread_index()) / uint32_t(state.threads());
  const uint32_t last = bands * uint32_t(state.thread_index() + 1) / uint32_t(state.threads());
  alignas(64) float pattern[kTile * 3];
  for (uint32_t k = 0; k < kTile * 3; ++k) pattern[k] = float(k);
  for (auto _ : state) {
    float* rgb = image->data();
    for (uint32_t band = first; band < last; ++band) {
      if (order == Order::Tile) {
        for (uint32_t x = 0; x < kWidth; x += kTile)
          for (uint32_t y = band * kTile; y < (band + 1) * kTile; ++y)
            std::memcpy(rgb + y * pitch + x * 3, pattern, sizeof(pattern));
      } else {
        for (uint32_t y = band * kTile; y < (band + 1) * kTile; ++y)
          for (uint32_t x = 0; x < kWidth; x += kTile) std::memcpy(rgb + y * pitch + x * 3, pattern, sizeof(pattern));
      }
    }
    benchmark::ClobberMemory();
  }
  const double bytes = double(last - first) * kTile * double(pitch) * sizeof(float);
  state.SetBytesProcessed(int64_t(double(state.iterations()) * bytes));
  const double image_bytes = double(pitch) * kHeight * sizeof(float);
  state.counters["image_bytes"] = benchmark::Counter(image_bytes, benchmark::Counter::kAvgThreads);
  if (state.thread_index() == 0) {
    delete image;
    image = nullptr;
  }
}

}  // namespace

void register_floor_families() {
  const std::string image = std::to_string(kWidth) + "x" + std::to_string(kHeight);
  for (Order order : {Order::Tile, Order::Row})
    for (unsigned threads : suite().thread_counts) {
      // Google Benchmark's threads (it adds the threads:N part of the name):
      // they start once per run, so no thread start is timed.
      const std::string variant = order == Order::Tile ? "tile-order" : "row-order";
      const std::string name = "floor/store/" + variant + "/" + image;
      timing(benchmark::RegisterBenchmark(name.c_str(), bm_store, order), threads)->Threads(int(threads));
    }
}

}  // namespace raypack::bench
