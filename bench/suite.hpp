// What the suite runs (short or full), how benchmarks are named, and the
// small thread helpers every family shares.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace raypack::bench {

/// Short: what tools/run.sh runs (a few minutes on 2 cores). Full: every size and method.
enum class SuiteSize { Short, Full };

struct SuiteConfig {
  SuiteSize size = SuiteSize::Short;
  std::vector<std::string> render_scenes;     ///< the whole-render and shading families
  /// The scene zoo (mixed scales, uneven layouts; tools/scenes/zoo_scenes.hpp):
  /// whole renders, stable only, beside Embree, Accel::Auto included.
  std::vector<std::string> zoo_scenes;
  std::vector<std::string> method_scenes;     ///< where naive/geometric/precise also run
  std::vector<std::string> stream_scenes;     ///< intersection and occlusion families
  std::vector<std::string> build_scenes;      ///< scene build (spheres in, BVH built)
  std::vector<unsigned> thread_counts;        ///< 1 and all cores
  double max_frame_seconds = 0.0;             ///< longer estimated frames are marked, not run
};

SuiteConfig make_suite(SuiteSize size);
/// The suite chosen in main(); families read it while registering.
const SuiteConfig& suite();
void set_suite(const SuiteConfig& config);

/// Every core the machine reports (at least 1).
unsigned all_cores();

/// Benchmark names are family/impl/variant/scene/threads:N, e.g.
/// render/raypack/avx512.stable/default/threads:1; tools/bench_table.py parses them.
std::string bench_name(const std::string& family, const std::string& impl, const std::string& variant,
                       const std::string& scene, unsigned threads);

/// Brute-force cost of one frame in seconds at `tests_per_second`, to decide
/// what runs in reasonable time (an over-estimate is fine: it only marks).
double estimated_seconds(double rays, double spheres, double tests_per_second);

/// Calls fn(begin, end) over [0, count) in chunks of `chunk`, on `threads`
/// threads (the caller's included), chunks handed out by an atomic counter.
template <class Fn>
void parallel_chunks(std::size_t count, std::size_t chunk, unsigned threads, Fn&& fn) {
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t b = next.fetch_add(chunk); b < count; b = next.fetch_add(chunk))
      fn(b, b + chunk < count ? b + chunk : count);
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
}

/// A rectangle of pixels [x0, x1) x [y0, y1).
struct Tile {
  uint32_t x0, y0, x1, y1;
};

/// Calls fn(tile) for every 16x16 tile of a width x height image on `threads`
/// threads, a whole band of tiles at a time, as raypack's renderer does for
/// the suite's 1024x768 frames (threads rendering neighbouring tiles share
/// framebuffer cache lines and slow each other down).
template <class Fn>
void parallel_tiles(uint32_t width, uint32_t height, unsigned threads, Fn&& fn) {
  constexpr uint32_t kTile = 16;
  const uint32_t tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  parallel_chunks(tiles_y, 1, threads, [&](std::size_t band, std::size_t) {
    const uint32_t ty = uint32_t(band);
    const uint32_t y1 = (ty + 1) * kTile < height ? (ty + 1) * kTile : height;
    for (uint32_t tx = 0; tx < tiles_x; ++tx) {
      const uint32_t x1 = (tx + 1) * kTile < width ? (tx + 1) * kTile : width;
      fn(Tile{tx * kTile, ty * kTile, x1, y1});
    }
  });
}

}  // namespace raypack::bench
