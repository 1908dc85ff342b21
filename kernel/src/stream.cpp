// The ray-stream API: checks caller rays, then cuts the stream into chunks
// for the worker threads (stream/chunks.hpp), each traced by the chosen ISA's
// stream kernels, which cut it into packets.
#include <atomic>
#include <cmath>
#include <new>
#include <sstream>
#include <vector>

#include "dispatch.hpp"
#include "stream/chunks.hpp"

namespace raypack {
namespace {

Status invalid(const std::string& m) { return {StatusCode::InvalidArgument, m}; }

/// The first ray of [0, count) the ISA's vector pass rejects (count if
/// none), and whether every ray starts where ray 0 does. The pass runs on
/// the call's threads, a chunk each (it reads every ray once, which on one
/// thread would be the serial part of a threaded call): a chunk's rays all
/// start where its first does, and its first where ray 0 does.
std::size_t first_invalid_ray(const detail::IsaKernels& k, std::size_t count, const RayStream& rays,
                              unsigned threads, bool* shared_origin) {
  if (threads <= 1) return k.first_invalid_ray(count, rays, shared_origin);
  std::atomic<std::size_t> first_bad{count};
  std::atomic<bool> shared{true};
  detail::for_stream_chunks(count, threads, [&](std::size_t b, std::size_t e, unsigned) {
    const RayStream chunk = {rays.org_x + b, rays.org_y + b, rays.org_z + b, rays.dir_x + b,
                             rays.dir_y + b, rays.dir_z + b, rays.tnear + b, rays.tfar + b};
    bool same = false;
    const std::size_t i = k.first_invalid_ray(e - b, chunk, &same);
    if (i != e - b) {
      std::size_t seen = first_bad.load();
      while (b + i < seen && !first_bad.compare_exchange_weak(seen, b + i)) {
      }
    }
    same = same && rays.org_x[b] == rays.org_x[0] && rays.org_y[b] == rays.org_y[0] && rays.org_z[b] == rays.org_z[0];
    if (!same) shared.store(false);
  });
  *shared_origin = shared.load();
  return first_bad.load();
}

/// Checks the stream's pointers, then its rays with the ISA's one vector pass
/// (on `threads` threads); only a bad ray is looked at again here, to say
/// which field is wrong.
Status check_rays(const char* call, const detail::IsaKernels& k, std::size_t count, const RayStream* rays,
                  unsigned threads, bool* shared_origin) {
  if (rays == nullptr) return invalid(std::string(call) + ": rays is null");
  const char* names[8] = {"org_x", "org_y", "org_z", "dir_x", "dir_y", "dir_z", "tnear", "tfar"};
  const float* arrays[8] = {rays->org_x, rays->org_y, rays->org_z, rays->dir_x,
                            rays->dir_y, rays->dir_z, rays->tnear, rays->tfar};
  for (int a = 0; a < 8; ++a)
    if (arrays[a] == nullptr) return invalid(std::string(call) + ": rays." + names[a] + " is null");
  const std::size_t i = first_invalid_ray(k, count, *rays, threads, shared_origin);
  if (i == count) return {};
  std::ostringstream s;
  s << call << ": ";
  for (int a = 0; a < 8; ++a) {
    const float v = arrays[a][i];
    if (a < 6 ? !std::isfinite(v) : std::isnan(v)) {
      s << "rays." << names[a] << "[" << i << "] is " << v << (a < 6 ? " (must be finite)" : " (must not be NaN)");
      return invalid(s.str());
    }
  }
  const float dx = rays->dir_x[i], dy = rays->dir_y[i], dz = rays->dir_z[i];
  s << "rays direction " << i << " has length " << std::sqrt(double(dx) * dx + double(dy) * dy + double(dz) * dz)
    << " (must be between 1e-18 and 1e18)";
  return invalid(s.str());
}

Status prepare(const char* call, const Scene& scene, Isa isa, Method method, std::size_t count,
               const RayStream* rays, unsigned threads, Isa* chosen, bool* shared_origin) {
  if (!scene.committed()) return {StatusCode::NotCommitted, std::string(call) + ": scene is not committed"};
  if (int(method) < 0 || int(method) > int(Method::Precise))
    return invalid(std::string(call) + ": method " + std::to_string(int(method)) + " is unknown");
  if (Status s = resolve_isa(isa, chosen); !s.ok()) return s;
  return check_rays(call, detail::kernels(*chosen), count, rays, threads, shared_origin);
}

/// Streams at least this long whose rays share one origin get the per-sphere
/// constants the renderer uses for camera rays (building them costs O(spheres)).
constexpr std::size_t kSharedOriginMinRays = 64;

Status check_options(const char* call, const Options& options) {
  if (int(options.accel) < 0 || int(options.accel) > int(Accel::Bvh))
    return invalid(std::string(call) + ": accel " + std::to_string(int(options.accel)) + " is unknown");
  if (int(options.isa) < 0 || int(options.isa) > int(Isa::Avx512))
    return invalid(std::string(call) + ": isa " + std::to_string(int(options.isa)) + " is unknown");
  return {};
}

/// Which stream crossover Auto takes: rays from one origin or scattered ones.
detail::Workload stream_workload(bool shared_origin) {
  return shared_origin ? detail::Workload::OneOriginStream : detail::Workload::Stream;
}

Options one_thread(Isa isa, Method method, Accel accel) {
  Options o;
  o.isa = isa, o.method = method, o.accel = accel, o.threads = 1;
  return o;
}

}  // namespace

Status intersect(const Scene& scene, Isa isa, Method method, std::size_t count,
                 const RayStream& rays, const HitStream& hits) {
  return intersect(scene, one_thread(isa, method, Accel::Auto), count, rays, hits);
}

Status occluded(const Scene& scene, Isa isa, Method method, std::size_t count,
                const RayStream& rays, uint8_t* occluded) {
  return raypack::occluded(scene, one_thread(isa, method, Accel::Auto), count, rays, occluded);
}

Status intersect(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                 const RayStream& rays, const HitStream& hits) {
  return intersect(scene, one_thread(isa, method, accel), count, rays, hits);
}

Status occluded(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                const RayStream& rays, uint8_t* occluded) {
  return raypack::occluded(scene, one_thread(isa, method, accel), count, rays, occluded);
}

Status intersect(const Scene& scene, const Options& options, std::size_t count, const RayStream& rays,
                 const HitStream& hits) {
  if (Status s = check_options("intersect", options); !s.ok()) return s;
  const Method method = options.method;
  Isa chosen;
  bool shared_origin = false;
  const unsigned threads = detail::stream_threads(count, options.threads);
  if (Status s = prepare("intersect", scene, options.isa, method, count, &rays, threads, &chosen, &shared_origin);
      !s.ok())
    return s;
  if (hits.t == nullptr) return invalid("intersect: hits.t is null");
  if (hits.sphere == nullptr) return invalid("intersect: hits.sphere is null");
  const int normals = (hits.ng_x != nullptr) + (hits.ng_y != nullptr) + (hits.ng_z != nullptr);
  if (normals != 0 && normals != 3)
    return invalid("intersect: hits.ng_x, ng_y and ng_z must be all null or all set");
  if (count == 0) return {};
  const detail::SceneView view = detail::view_of(scene.data(), options.accel, chosen, stream_workload(shared_origin));
  detail::SharedOriginStorage storage;
  detail::SharedOriginSpheres spheres;
  const detail::SharedOriginSpheres* shared = nullptr;
  if (shared_origin && count >= kSharedOriginMinRays && view.bvh == nullptr && view.sphere_count > 0) {
    try {
      const float origin[3] = {rays.org_x[0], rays.org_y[0], rays.org_z[0]};
      detail::fill_shared_origin(view, origin, method, storage, &spheres);
      shared = &spheres;
    } catch (const std::bad_alloc&) {
      // Without the constants the stream is traced the general way.
    }
  }
  const detail::IsaKernels& k = detail::kernels(chosen);
  detail::for_stream_chunks(count, threads,
                            [&](std::size_t b, std::size_t e, unsigned) {
                              k.stream_nearest(view, method, shared_origin, shared, b, e, rays, hits);
                            });
  return {};
}

Status occluded(const Scene& scene, const Options& options, std::size_t count, const RayStream& rays,
                uint8_t* occluded) {
  if (Status s = check_options("occluded", options); !s.ok()) return s;
  const Method method = options.method;
  Isa chosen;
  bool shared_origin = false;
  const unsigned threads = detail::stream_threads(count, options.threads);
  if (Status s = prepare("occluded", scene, options.isa, method, count, &rays, threads, &chosen, &shared_origin);
      !s.ok())
    return s;
  if (occluded == nullptr) return invalid("occluded: occluded is null");
  if (count == 0) return {};
  const detail::SceneView view = detail::view_of(scene.data(), options.accel, chosen, stream_workload(shared_origin));
  const detail::IsaKernels& k = detail::kernels(chosen);
  detail::for_stream_chunks(count, threads,
                            [&](std::size_t b, std::size_t e, unsigned) {
                              k.stream_occluded(view, method, shared_origin, b, e, rays, occluded);
                            });
  return {};
}

}  // namespace raypack
