// Rays per second of the C API's ray streams next to the renderer's own
// packets: coherent streams (camera rays, row-major or in 4x4 pixel blocks),
// incoherent streams, and the same rays one per call or on the scalar path.
// Google Benchmark; report with --benchmark_out=FILE --benchmark_out_format=json.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "../c_api_fixtures.hpp"

namespace raypack::testing {
namespace {

constexpr uint32_t kWidth = 256, kHeight = 192;
const RPcamera kCamera = {{0.f, 0.f, 20.f}, {0.f, 0.f, 0.f}, {0.f, 1.f, 0.f}, 50.f, kWidth, kHeight};

/// Pinhole rays of kCamera, either row-major or in blocks of 4x4 pixels (the
/// renderer's AVX-512 packet shape), from the frame render.cpp builds.
Rays camera_stream(bool blocks) {
  const double half_h = std::tan(double(kCamera.vfov_deg) * 3.14159265358979323846 / 360.0);
  const double half_w = half_h * kWidth / kHeight;
  Rays r;
  auto push = [&](uint32_t x, uint32_t y) {
    // forward (0, 0, -1), right (1, 0, 0), up (0, 1, 0)
    const float dx = float(-half_w + 2.0 * half_w * (x + 0.5) / kWidth);
    const float dy = float(half_h - 2.0 * half_h * (y + 0.5) / kHeight);
    r.org_x.push_back(0.f), r.org_y.push_back(0.f), r.org_z.push_back(20.f);
    r.dir_x.push_back(dx), r.dir_y.push_back(dy), r.dir_z.push_back(-1.f);
    r.tnear.push_back(0.f), r.tfar.push_back(INFINITY);
  };
  if (blocks) {
    for (uint32_t by = 0; by < kHeight; by += 4)
      for (uint32_t bx = 0; bx < kWidth; bx += 4)
        for (uint32_t y = by; y < by + 4; ++y)
          for (uint32_t x = bx; x < bx + 4; ++x) push(x, y);
  } else {
    for (uint32_t y = 0; y < kHeight; ++y)
      for (uint32_t x = 0; x < kWidth; ++x) push(x, y);
  }
  return r;
}

struct Setup {
  RPscene scene;
  explicit Setup(int64_t spheres) : scene(make_c_scene(random_spheres(std::size_t(spheres), 7, 6.f))) {}
  ~Setup() { rp_scene_release(scene); }
};

RPisa isa_arg(const benchmark::State& state) { return RPisa(state.range(1)); }

bool skip_unsupported(benchmark::State& state) {
  if (rp_isa_supported(isa_arg(state))) return false;
  state.SkipWithError("ISA not supported on this CPU");
  return true;
}

void BM_RenderPrimary(benchmark::State& state) {
  if (skip_unsupported(state)) return;
  Setup s(state.range(0));
  std::vector<float> rgb(std::size_t(kWidth) * kHeight * 3);
  for (auto _ : state)
    if (rp_render(s.scene, &kCamera, isa_arg(state), RP_METHOD_STABLE, 0, 1, rgb.data()) != RP_OK)
      state.SkipWithError(rp_last_error());
  state.SetItemsProcessed(state.iterations() * kWidth * kHeight);
}

void run_intersect(benchmark::State& state, const Rays& rays, std::size_t per_call) {
  if (skip_unsupported(state)) return;
  Setup s(state.range(0));
  Hits hits(rays.size());
  const RPrays all = rays.c_view();
  RPhits out = hits.c_view(false);
  for (auto _ : state) {
    for (std::size_t i = 0; i < rays.size(); i += per_call) {
      const std::size_t n = std::min(per_call, rays.size() - i);
      const RPrays part = {all.org_x + i, all.org_y + i, all.org_z + i, all.dir_x + i,
                           all.dir_y + i, all.dir_z + i, all.tnear + i, all.tfar + i};
      RPhits part_out = {out.t + i, out.sphere + i, nullptr, nullptr, nullptr};
      if (rp_intersect(s.scene, isa_arg(state), RP_METHOD_STABLE, n, &part, &part_out) != RP_OK)
        state.SkipWithError(rp_last_error());
    }
    benchmark::DoNotOptimize(hits.t.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
}

void run_occluded(benchmark::State& state, const Rays& rays, std::size_t per_call) {
  if (skip_unsupported(state)) return;
  Setup s(state.range(0));
  std::vector<uint8_t> blocked(rays.size());
  const RPrays all = rays.c_view();
  for (auto _ : state) {
    for (std::size_t i = 0; i < rays.size(); i += per_call) {
      const std::size_t n = std::min(per_call, rays.size() - i);
      const RPrays part = {all.org_x + i, all.org_y + i, all.org_z + i, all.dir_x + i,
                           all.dir_y + i, all.dir_z + i, all.tnear + i, all.tfar + i};
      if (rp_occluded(s.scene, isa_arg(state), RP_METHOD_STABLE, n, &part, blocked.data() + i) != RP_OK)
        state.SkipWithError(rp_last_error());
    }
    benchmark::DoNotOptimize(blocked.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(rays.size()));
}

const Rays& row_major() { static const Rays r = camera_stream(false); return r; }
const Rays& blocks() { static const Rays r = camera_stream(true); return r; }
// As many incoherent rays as the image has pixels, from inside the sphere cloud.
const Rays& incoherent() { static const Rays r = random_rays(std::size_t(kWidth) * kHeight, 99, 6.f); return r; }

constexpr std::size_t kWhole = ~std::size_t(0);

void BM_IntersectCameraRowMajor(benchmark::State& s) { run_intersect(s, row_major(), kWhole); }
void BM_IntersectCameraBlocks(benchmark::State& s) { run_intersect(s, blocks(), kWhole); }
void BM_IntersectIncoherent(benchmark::State& s) { run_intersect(s, incoherent(), kWhole); }
void BM_IntersectIncoherentOnePerCall(benchmark::State& s) { run_intersect(s, incoherent(), 1); }
void BM_OccludedCameraRowMajor(benchmark::State& s) { run_occluded(s, row_major(), kWhole); }
void BM_OccludedIncoherent(benchmark::State& s) { run_occluded(s, incoherent(), kWhole); }
void BM_OccludedIncoherentOnePerCall(benchmark::State& s) { run_occluded(s, incoherent(), 1); }

// Arguments: sphere count, ISA (1 scalar, 2 avx2, 3 avx512).
void sizes(benchmark::internal::Benchmark* b) {
  for (int64_t spheres : {16, 256})
    for (int64_t isa : {RP_ISA_SCALAR, RP_ISA_AVX2, RP_ISA_AVX512}) b->Args({spheres, isa});
  b->ArgNames({"spheres", "isa"})->Unit(benchmark::kMillisecond)->MinTime(0.2);
}

BENCHMARK(BM_RenderPrimary)->Apply(sizes);
BENCHMARK(BM_IntersectCameraRowMajor)->Apply(sizes);
BENCHMARK(BM_IntersectCameraBlocks)->Apply(sizes);
BENCHMARK(BM_IntersectIncoherent)->Apply(sizes);
BENCHMARK(BM_IntersectIncoherentOnePerCall)->Apply(sizes);
BENCHMARK(BM_OccludedCameraRowMajor)->Apply(sizes);
BENCHMARK(BM_OccludedIncoherent)->Apply(sizes);
BENCHMARK(BM_OccludedIncoherentOnePerCall)->Apply(sizes);

}  // namespace
}  // namespace raypack::testing

BENCHMARK_MAIN();
