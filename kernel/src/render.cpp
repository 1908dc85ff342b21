// The renderer: validates the camera, cuts the image into tiles and hands them
// to the worker pool (workers.hpp); each tile runs the chosen ISA's tile
// kernel, and the workers fill the tiles no sphere reaches with the background.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <optional>
#include <thread>
#include <vector>

#include "dispatch.hpp"
#include "isa/profile_kernels.hpp"
#include "auto_accel.hpp"
#include "camera_frame.hpp"
#include "render_settings.hpp"
#include "shared_origin.hpp"
#include "tile_rect.hpp"
#include "scene.hpp"
#include "workers.hpp"

namespace raypack {
namespace detail {
namespace {

constexpr uint64_t kMaxPixels = uint64_t(1) << 28;

Status invalid(const std::string& m) { return {StatusCode::InvalidArgument, m}; }

}  // namespace

Status make_camera_frame(const Camera& c, CameraFrame* frame) {
  const char* names[] = {"pos", "look_at", "up"};
  const float* vecs[] = {c.pos, c.look_at, c.up};
  for (int v = 0; v < 3; ++v)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(vecs[v][k]))
        return invalid(std::string("camera.") + names[v] + "[" + std::to_string(k) + "] is " +
                       std::to_string(vecs[v][k]) + " (must be finite)");
  if (!(c.vfov_deg > 0.f && c.vfov_deg < 180.f))
    return invalid("camera.vfov_deg is " + std::to_string(c.vfov_deg) + " (must be in (0, 180))");
  if (c.width == 0 || c.height == 0)
    return invalid("camera: width and height must be > 0 (got " + std::to_string(c.width) + "x" +
                   std::to_string(c.height) + ")");
  if (uint64_t(c.width) * c.height > kMaxPixels)
    return invalid("camera: " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                   " exceeds the limit of 2^28 pixels");
  double fwd[3], up[3], right[3];
  for (int k = 0; k < 3; ++k) fwd[k] = double(c.look_at[k]) - c.pos[k], up[k] = c.up[k];
  auto norm = [](double* v) {
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0.0) || !std::isfinite(len)) return false;
    for (int k = 0; k < 3; ++k) v[k] /= len;
    return true;
  };
  if (!norm(fwd)) return invalid("camera: look_at equals pos (no viewing direction)");
  right[0] = fwd[1] * up[2] - fwd[2] * up[1];
  right[1] = fwd[2] * up[0] - fwd[0] * up[2];
  right[2] = fwd[0] * up[1] - fwd[1] * up[0];
  if (!norm(right)) return invalid("camera.up is zero or parallel to the viewing direction");
  // The true up, orthogonal to forward and right.
  up[0] = right[1] * fwd[2] - right[2] * fwd[1];
  up[1] = right[2] * fwd[0] - right[0] * fwd[2];
  up[2] = right[0] * fwd[1] - right[1] * fwd[0];
  const double half_h = std::tan(double(c.vfov_deg) * 3.14159265358979323846 / 360.0);
  const double half_w = half_h * double(c.width) / double(c.height);
  for (int k = 0; k < 3; ++k) {
    frame->origin[k] = c.pos[k];
    frame->corner[k] = float(fwd[k] - right[k] * half_w + up[k] * half_h);
    frame->right[k] = float(right[k] * 2.0 * half_w / c.width);
    frame->down[k] = float(-up[k] * 2.0 * half_h / c.height);
  }
  frame->width = c.width;
  frame->height = c.height;
  return {};
}

Status render_stages(const Scene& scene, const Camera& camera, const RenderOptions& options, RenderStage last,
                     float* rgb, RenderStats* stats) {
  if (!scene.committed()) return {StatusCode::NotCommitted, "render: scene is not committed"};
  if (rgb == nullptr) return {StatusCode::InvalidArgument, "render: rgb is null"};
  detail::CameraFrame frame;
  if (Status s = detail::make_camera_frame(camera, &frame); !s.ok()) return s;
  Isa isa;
  if (Status s = resolve_isa(options.isa, &isa); !s.ok()) return s;
  const detail::IsaKernels& k = detail::kernels(isa);
  // The production kernel, or (profiling) the same kernel cut after `last`.
  const detail::RenderTileFn render_tile =
      last == RenderStage::Store ? k.render_tile : detail::profile_kernels(isa).cut[int(last)];
  if (int(options.accel) < 0 || int(options.accel) > int(Accel::Bvh))
    return {StatusCode::InvalidArgument, "render: options.accel " + std::to_string(int(options.accel)) + " is unknown"};
  const Accel accel = detail::render_uses_bvh(options.accel, scene.data(), frame, isa) ? Accel::Bvh : Accel::Brute;
  const detail::SceneView view = detail::view_of(scene.data(), accel, isa, detail::Workload::Render);
  if (int(options.method) < 0 || int(options.method) > int(Method::Precise))
    return {StatusCode::InvalidArgument, "render: options.method " + std::to_string(int(options.method)) + " is unknown"};
  if (int(options.shading) < 0 || int(options.shading) > int(Shading::Facing))
    return {StatusCode::InvalidArgument, "render: options.shading " + std::to_string(int(options.shading)) + " is unknown"};
  const detail::RenderSettings settings{options.method, options.shading, options.shadows};
  // Brute force reads per-sphere constants seen from the camera; the BVH does not.
  detail::SharedOriginStorage shared_origin;
  if (view.bvh == nullptr) {
    try {
      detail::fill_shared_origin(view, frame.origin, settings.method, shared_origin, &frame.spheres);
    } catch (const std::bad_alloc&) {
      return {StatusCode::OutOfMemory, "render: out of memory for per-sphere camera data"};
    }
  }

  const uint32_t tiles_x = (frame.width + detail::kTileSize - 1) / detail::kTileSize;
  const uint32_t tiles_y = (frame.height + detail::kTileSize - 1) / detail::kTileSize;
  const uint64_t tile_count = uint64_t(tiles_x) * tiles_y;
  unsigned threads = options.threads != 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, detail::max_workers());
  // Workers take runs of consecutive tiles (row-major), at most a whole band
  // of tiles when there are bands enough for 8 runs a thread. Threads that
  // write into one cache line slow each other down, and single 16x16 tiles
  // handed out in turn would share a line of the framebuffer with their
  // neighbours at every row. Only near the end of a share do the runs get
  // shorter (workers.hpp), down to single tiles: bands can differ in cost
  // many times over (sky against a crowd of spheres), and a worker still in
  // a costly band while the others are done would hold up the whole frame.
  const uint64_t runs_wanted = uint64_t(threads) * 8;
  const uint64_t longest_run = tiles_y >= runs_wanted ? tiles_x : std::max<uint64_t>(1, tile_count / runs_wanted);
  // More workers than runs of that length only costs thread starts.
  threads = unsigned(std::min<uint64_t>(threads, (tile_count + longest_run - 1) / longest_run));

  // Tiles are handed out in home shares (workers.hpp), partners working
  // towards each other: frame after frame a worker renders mostly the same
  // bands, which stay in its core's caches, in one stretch of the image.
  // Every pixel is computed by the same code whichever thread takes its
  // tile, so the image does not depend on the thread count or the order.
  // The shares start where the last such frame's workers met (tile_balance.hpp).
  const uint64_t balance_key =
      detail::tile_balance_key(isa, accel, settings.method, settings.shading, settings.shadows, int(last), tiles_x);
  std::optional<detail::Shares> shares;
  std::vector<uint64_t> shadow_rays, rendered;
  try {
    const std::vector<uint64_t> home =
        threads > 1 ? scene.data().tile_balance.shares_for(tile_count, threads, balance_key) : std::vector<uint64_t>{};
    shares.emplace(tile_count, threads, longest_run, detail::ShareOrder::Towards, home.empty() ? nullptr : home.data());
    shadow_rays.assign(threads, 0);
    rendered.assign(threads, 0);
  } catch (const std::bad_alloc&) {
    return {StatusCode::OutOfMemory, "render: out of memory for the workers' shares"};
  }
  // Tiles no sphere reaches (render_tile returns true and writes nothing)
  // are left to the worker, which fills each stretch of them along a band
  // row by row (fill_background): the image's rows are far apart, and row
  // order is the cheaper way to write them and the one that scales over
  // cores (raypack_bench's floor family measures both orders). A stretch
  // grows only with tiles taken in ascending order; a worker taking from the
  // back (ShareOrder::Towards) still fills a whole band at once for each
  // band-long take. The profile's cut renders (last < Store) fill nothing.
  const bool fills = last == RenderStage::Store;
  auto worker = [&](unsigned w) {
    // The occlusion rays, counted locally and written to the shared counts
    // once at the end: threads that write into one cache line slow each
    // other down.
    uint64_t local = 0, tiles = 0;
    uint64_t background_first = 0, background_tiles = 0;  // a stretch of one band not yet filled
    auto fill_stretch = [&] {
      if (background_tiles == 0) return;
      const uint32_t tx = uint32_t(background_first % tiles_x), ty = uint32_t(background_first / tiles_x);
      const detail::TileRect rect{tx * detail::kTileSize, ty * detail::kTileSize,
                                  std::min<uint32_t>(frame.width, uint32_t(tx + background_tiles) * detail::kTileSize),
                                  std::min(frame.height, (ty + 1) * detail::kTileSize)};
      k.fill_background(rgb, frame.width, rect, view.background);
      background_tiles = 0;
    };
    shares->run(w, [&](uint64_t t) {
      const uint32_t tx = uint32_t(t % tiles_x), ty = uint32_t(t / tiles_x);
      const detail::TileRect tile{tx * detail::kTileSize, ty * detail::kTileSize,
                                  std::min(frame.width, (tx + 1) * detail::kTileSize),
                                  std::min(frame.height, (ty + 1) * detail::kTileSize)};
      ++tiles;
      const bool background = render_tile(view, frame, settings, tile, rgb, &local);
      if (!background || !fills) return;
      if (background_tiles != 0 && t == background_first + background_tiles && tx != 0) {
        ++background_tiles;  // the stretch goes on along the band
        return;
      }
      fill_stretch();
      background_first = t, background_tiles = 1;
    });
    fill_stretch();
    shadow_rays[w] = local;
    rendered[w] = tiles;
  };
  const auto start = std::chrono::steady_clock::now();
  detail::run_workers(threads, worker);
  const auto stop = std::chrono::steady_clock::now();
  if (threads > 1) scene.data().tile_balance.remember(tile_count, balance_key, rendered);

  if (stats != nullptr) {
    stats->primary_rays = uint64_t(frame.width) * frame.height;
    stats->shadow_rays = 0;
    for (uint64_t n : shadow_rays) stats->shadow_rays += n;
    stats->seconds = std::chrono::duration<double>(stop - start).count();
    stats->isa = isa;
  }
  return {};
}

}  // namespace detail

Status render(const Scene& scene, const Camera& camera, const RenderOptions& options, float* rgb,
              RenderStats* stats) {
  return detail::render_stages(scene, camera, options, RenderStage::Store, rgb, stats);
}

}  // namespace raypack
