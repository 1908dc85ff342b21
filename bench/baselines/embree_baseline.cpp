// Embree 3 baseline: BVH over sphere points, packet tracing through the
// public rtcIntersect*/rtcOccluded* calls, Lambert shading as raypack does it.
#include "embree_baseline.hpp"

#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "../suite.hpp"

namespace raypack::bench::embree {
namespace {

// Start of an occlusion ray, as in Embree's own point_geometry tutorial.
constexpr float kShadowTnear = 1e-3f;
constexpr float kInf = std::numeric_limits<float>::infinity();

void on_error(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "embree error %d: %s\n", int(code), message != nullptr ? message : "");
}

// One template for all three widths: RTCRayHitNt<1> has RTCRayHit's layout.
template <int N>
void intersect_packet(RTCScene scene, const int* valid, RTCIntersectContext* ctx, RTCRayHitNt<N>* rh) {
  if constexpr (N == 1) {
    (void)valid;
    rtcIntersect1(scene, ctx, reinterpret_cast<RTCRayHit*>(rh));
  } else if constexpr (N == 8) {
    rtcIntersect8(valid, scene, ctx, reinterpret_cast<RTCRayHit8*>(rh));
  } else {
    rtcIntersect16(valid, scene, ctx, reinterpret_cast<RTCRayHit16*>(rh));
  }
}

template <int N>
void occluded_packet(RTCScene scene, const int* valid, RTCIntersectContext* ctx, RTCRayNt<N>* ray) {
  if constexpr (N == 1) {
    (void)valid;
    rtcOccluded1(scene, ctx, reinterpret_cast<RTCRay*>(ray));
  } else if constexpr (N == 8) {
    rtcOccluded8(valid, scene, ctx, reinterpret_cast<RTCRay8*>(ray));
  } else {
    rtcOccluded16(valid, scene, ctx, reinterpret_cast<RTCRay16*>(ray));
  }
}

/// Lane k of a packet: a ray from the arrays, or an inactive filler.
template <int N>
void set_ray(RTCRayNt<N>& r, int k, const RayArrays* rays, std::size_t i) {
  const bool real = rays != nullptr;
  r.org_x[k] = real ? rays->org_x[i] : 0.f;
  r.org_y[k] = real ? rays->org_y[i] : 0.f;
  r.org_z[k] = real ? rays->org_z[i] : 0.f;
  r.dir_x[k] = real ? rays->dir_x[i] : 0.f;
  r.dir_y[k] = real ? rays->dir_y[i] : 0.f;
  r.dir_z[k] = real ? rays->dir_z[i] : 1.f;
  r.tnear[k] = real ? rays->tnear[i] : 0.f;
  r.tfar[k] = real ? rays->tfar[i] : -kInf;
  r.time[k] = 0.f;
  r.mask[k] = ~0u;
  r.id[k] = 0;
  r.flags[k] = 0;
}

template <int N>
void clear_hit(RTCHitNt<N>& h, int k) {
  h.geomID[k] = RTC_INVALID_GEOMETRY_ID;
  h.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
}

template <int N>
constexpr uint32_t kBlockCols = N >= 4 ? 4 : N;

}  // namespace

std::string api_name(Api api) { return "rtc" + std::to_string(int(api)); }
const char* version() { return RTC_VERSION_STRING; }

struct EmbreeScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<float> albedo;  // 3 per sphere
  std::vector<float> light_dir, radiance;  // 3 per light: L towards the light, intensity * colour / pi
  float background[3];
  uint32_t width, height;
  double build_seconds = 0.0;

  template <int N>
  void render_block(const RayArrays& primary, const int64_t* pixel, Image* image, uint64_t& shadow_rays) const;
  template <int N>
  void render_tile(const RayArrays& primary, const Tile& tile, Image* image, uint64_t& shadow_rays) const;
  template <int N>
  void intersect(const RayArrays& rays, std::size_t begin, std::size_t end, float* t, int32_t* sphere,
                 bool coherent) const;
  template <int N>
  void occluded(const RayArrays& rays, std::size_t begin, std::size_t end, uint8_t* out) const;
};

EmbreeScene::EmbreeScene(const tools::SceneDesc& desc, unsigned build_threads) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string config = "threads=" + std::to_string(build_threads);
  m.device = rtcNewDevice(config.c_str());
  if (m.device == nullptr) throw std::runtime_error("rtcNewDevice(" + config + ") failed");
  rtcSetDeviceErrorFunction(m.device, on_error, nullptr);
  const auto start = std::chrono::steady_clock::now();
  m.scene = rtcNewScene(m.device);
  RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                                                        4 * sizeof(float), desc.spheres.size()));
  for (std::size_t i = 0; i < desc.spheres.size(); ++i) {
    const raypack::Sphere& s = desc.spheres[i];
    v[4 * i] = s.center[0], v[4 * i + 1] = s.center[1], v[4 * i + 2] = s.center[2], v[4 * i + 3] = s.radius;
    for (int c = 0; c < 3; ++c) m.albedo.push_back(s.albedo[c]);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(m.scene);
  m.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const DistantLight& l : desc.lights) {
    float dir[3];
    to_light(l, dir);
    for (int c = 0; c < 3; ++c) {
      m.light_dir.push_back(dir[c]);
      m.radiance.push_back(float(double(l.intensity) * l.color[c] / M_PI));
    }
  }
  for (int c = 0; c < 3; ++c) m.background[c] = desc.background[c];
  m.width = desc.camera.width;
  m.height = desc.camera.height;
}

EmbreeScene::~EmbreeScene() {
  if (impl_->scene != nullptr) rtcReleaseScene(impl_->scene);
  if (impl_->device != nullptr) rtcReleaseDevice(impl_->device);
}

double EmbreeScene::build_seconds() const { return impl_->build_seconds; }

template <int N>
void EmbreeScene::Impl::render_block(const RayArrays& primary, const int64_t* pixel, Image* image,
                                     uint64_t& shadow_rays) const {
  alignas(64) RTCRayHitNt<N> rh;
  alignas(64) int valid[N];
  for (int k = 0; k < N; ++k) {
    valid[k] = pixel[k] >= 0 ? -1 : 0;
    set_ray<N>(rh.ray, k, pixel[k] >= 0 ? &primary : nullptr, std::size_t(pixel[k]));
    clear_hit<N>(rh.hit, k);
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  intersect_packet<N>(scene, valid, &ctx, &rh);

  float rgb[N][3], n[N][3];
  bool hit[N];
  for (int k = 0; k < N; ++k) {
    hit[k] = valid[k] != 0 && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
    const float len = std::sqrt(rh.hit.Ng_x[k] * rh.hit.Ng_x[k] + rh.hit.Ng_y[k] * rh.hit.Ng_y[k] +
                                rh.hit.Ng_z[k] * rh.hit.Ng_z[k]);
    n[k][0] = rh.hit.Ng_x[k] / len, n[k][1] = rh.hit.Ng_y[k] / len, n[k][2] = rh.hit.Ng_z[k] / len;
    for (int c = 0; c < 3; ++c) rgb[k][c] = hit[k] ? 0.f : background[c];
  }
  const std::size_t lights = light_dir.size() / 3;
  for (std::size_t l = 0; l < lights; ++l) {
    const float* L = &light_dir[3 * l];
    alignas(64) RTCRayNt<N> shadow;
    alignas(64) int lit[N];
    float cos_theta[N];
    bool any = false;
    for (int k = 0; k < N; ++k) {
      cos_theta[k] = n[k][0] * L[0] + n[k][1] * L[1] + n[k][2] * L[2];
      lit[k] = hit[k] && cos_theta[k] > 0.f ? -1 : 0;
      set_ray<N>(shadow, k, nullptr, 0);
      if (lit[k] == 0) continue;
      const float t = rh.ray.tfar[k];
      shadow.org_x[k] = rh.ray.org_x[k] + t * rh.ray.dir_x[k];
      shadow.org_y[k] = rh.ray.org_y[k] + t * rh.ray.dir_y[k];
      shadow.org_z[k] = rh.ray.org_z[k] + t * rh.ray.dir_z[k];
      shadow.dir_x[k] = L[0], shadow.dir_y[k] = L[1], shadow.dir_z[k] = L[2];
      shadow.tnear[k] = kShadowTnear;
      shadow.tfar[k] = kInf;
      ++shadow_rays;
      any = true;
    }
    if (!any) continue;
    RTCIntersectContext sctx;
    rtcInitIntersectContext(&sctx);
    occluded_packet<N>(scene, lit, &sctx, &shadow);
    for (int k = 0; k < N; ++k) {
      // rtcOccluded sets tfar to -inf where the ray is blocked.
      if (lit[k] == 0 || shadow.tfar[k] == -kInf) continue;
      const unsigned id = rh.hit.primID[k];
      for (int c = 0; c < 3; ++c) rgb[k][c] += albedo[3 * id + c] * radiance[3 * l + c] * cos_theta[k];
    }
  }
  for (int k = 0; k < N; ++k) {
    if (pixel[k] < 0) continue;
    const std::size_t i = std::size_t(pixel[k]);
    for (int c = 0; c < 3; ++c) image->rgb[3 * i + c] = rgb[k][c];
    image->hit[i] = hit[k];
  }
}

template <int N>
void EmbreeScene::Impl::render_tile(const RayArrays& primary, const Tile& tile, Image* image,
                                    uint64_t& shadow_rays) const {
  constexpr uint32_t cols = kBlockCols<N>, rows = uint32_t(N) / cols;
  int64_t pixel[N];
  for (uint32_t y = tile.y0; y < tile.y1; y += rows) {
    for (uint32_t x = tile.x0; x < tile.x1; x += cols) {
      for (int k = 0; k < N; ++k) {
        const uint32_t px = x + uint32_t(k) % cols, py = y + uint32_t(k) / cols;
        pixel[k] = px < tile.x1 && py < tile.y1 ? int64_t(py) * width + px : -1;
      }
      render_block<N>(primary, pixel, image, shadow_rays);
    }
  }
}

template <int N>
void EmbreeScene::Impl::intersect(const RayArrays& rays, std::size_t begin, std::size_t end, float* t,
                                  int32_t* sphere, bool coherent) const {
  alignas(64) RTCRayHitNt<N> rh;
  alignas(64) int valid[N];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (coherent) ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (std::size_t i = begin; i < end; i += N) {
    for (int k = 0; k < N; ++k) {
      const bool real = i + k < end;
      valid[k] = real ? -1 : 0;
      set_ray<N>(rh.ray, k, real ? &rays : nullptr, i + k);
      clear_hit<N>(rh.hit, k);
    }
    intersect_packet<N>(scene, valid, &ctx, &rh);
    for (int k = 0; k < N && i + k < end; ++k) {
      const bool hit = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      t[i + k] = hit ? rh.ray.tfar[k] : kInf;
      sphere[i + k] = hit ? int32_t(rh.hit.primID[k]) : -1;
    }
  }
}

template <int N>
void EmbreeScene::Impl::occluded(const RayArrays& rays, std::size_t begin, std::size_t end, uint8_t* out) const {
  alignas(64) RTCRayNt<N> r;
  alignas(64) int valid[N];
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (std::size_t i = begin; i < end; i += N) {
    for (int k = 0; k < N; ++k) {
      const bool real = i + k < end;
      valid[k] = real ? -1 : 0;
      set_ray<N>(r, k, real ? &rays : nullptr, i + k);
    }
    occluded_packet<N>(scene, valid, &ctx, &r);
    for (int k = 0; k < N && i + k < end; ++k) out[i + k] = r.tfar[k] == -kInf;
  }
}

FrameStats EmbreeScene::render(Api api, const RayArrays& primary, unsigned threads, Image* image) const {
  // Every pixel is written below; allocate once, not per frame.
  image->width = impl_->width, image->height = impl_->height;
  image->rgb.resize(std::size_t(impl_->width) * impl_->height * 3);
  image->hit.resize(std::size_t(impl_->width) * impl_->height);
  std::atomic<uint64_t> shadow_total{0};
  parallel_tiles(impl_->width, impl_->height, threads, [&](const Tile& tile) {
    uint64_t shadow_rays = 0;
    switch (api) {
      case Api::One: impl_->render_tile<1>(primary, tile, image, shadow_rays); break;
      case Api::Eight: impl_->render_tile<8>(primary, tile, image, shadow_rays); break;
      case Api::Sixteen: impl_->render_tile<16>(primary, tile, image, shadow_rays); break;
    }
    shadow_total += shadow_rays;
  });
  return {uint64_t(impl_->width) * impl_->height, shadow_total.load()};
}

void EmbreeScene::intersect(Api api, const RayArrays& rays, std::size_t begin, std::size_t end, float* t,
                            int32_t* sphere, bool coherent) const {
  switch (api) {
    case Api::One: impl_->intersect<1>(rays, begin, end, t, sphere, coherent); break;
    case Api::Eight: impl_->intersect<8>(rays, begin, end, t, sphere, coherent); break;
    case Api::Sixteen: impl_->intersect<16>(rays, begin, end, t, sphere, coherent); break;
  }
}

void EmbreeScene::occluded(Api api, const RayArrays& rays, std::size_t begin, std::size_t end, uint8_t* out) const {
  switch (api) {
    case Api::One: impl_->occluded<1>(rays, begin, end, out); break;
    case Api::Eight: impl_->occluded<8>(rays, begin, end, out); break;
    case Api::Sixteen: impl_->occluded<16>(rays, begin, end, out); break;
  }
}

}  // namespace raypack::bench::embree
