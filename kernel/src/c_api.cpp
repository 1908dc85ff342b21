// The C API (raypack.h): checks what C++ cannot see (null handles, enum values
// outside the C++ enums, the scene's commit state across threads), forwards to
// the C++ API, maps Status to RPstatus and keeps the message per thread.
#include "raypack/raypack.h"

#include <atomic>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <new>
#include <string>

#include "raypack/raypack.hpp"

// The C enums mirror the C++ ones value for value, so they convert by cast.
static_assert(int(RP_ISA_AUTO) == int(raypack::Isa::Auto) && int(RP_ISA_SCALAR) == int(raypack::Isa::Scalar) &&
              int(RP_ISA_AVX2) == int(raypack::Isa::Avx2) && int(RP_ISA_AVX512) == int(raypack::Isa::Avx512));
static_assert(int(RP_METHOD_STABLE) == int(raypack::Method::Stable) &&
              int(RP_METHOD_NAIVE) == int(raypack::Method::Naive) &&
              int(RP_METHOD_GEOMETRIC) == int(raypack::Method::Geometric) &&
              int(RP_METHOD_PRECISE) == int(raypack::Method::Precise));
static_assert(int(RP_ACCEL_AUTO) == int(raypack::Accel::Auto) && int(RP_ACCEL_BRUTE) == int(raypack::Accel::Brute) &&
              int(RP_ACCEL_BVH) == int(raypack::Accel::Bvh));
static_assert(int(RP_SHADING_LAMBERT) == int(raypack::Shading::Lambert) &&
              int(RP_SHADING_FACING) == int(raypack::Shading::Facing));
static_assert(sizeof(RPrays) == sizeof(raypack::RayStream) && sizeof(RPhits) == sizeof(raypack::HitStream));

/// The handle: the C++ scene, a lock that serialises filling it, and the
/// commit state as an atomic so tracing calls can test it without the lock
/// while another thread is still adding.
struct RPsceneImpl {
  std::mutex mutex;
  std::atomic<bool> committed{false};
  raypack::Scene scene;
};

namespace {

// A fixed buffer, not a std::string: recording an error must never allocate
// (it also reports std::bad_alloc) and a thread_local char array needs no
// destructor at thread exit.
constexpr std::size_t kErrorCapacity = 1024;
thread_local char tls_last_error[kErrorCapacity] = "";

RPstatus fail(RPstatus status, const char* call, const char* message) noexcept {
  std::snprintf(tls_last_error, kErrorCapacity, "%s: %s", call, message);
  return status;
}

/// Records a C++ Status under the C function's name (dropping the C++
/// function's own prefix, e.g. "intersect: ").
RPstatus report(const raypack::Status& s, const char* call, const char* cpp_name, RPstatus not_committed) {
  using raypack::StatusCode;
  RPstatus status = RP_ERROR_INTERNAL;
  switch (s.code) {
    case StatusCode::Ok: return RP_OK;
    case StatusCode::InvalidArgument: status = RP_ERROR_INVALID_ARGUMENT; break;
    case StatusCode::UnsupportedIsa: status = RP_ERROR_UNSUPPORTED_ISA; break;
    case StatusCode::NotCommitted: status = not_committed; break;
    case StatusCode::OutOfMemory: status = RP_ERROR_OUT_OF_MEMORY; break;
  }
  const char* message = s.message.c_str();
  const std::size_t prefix = std::strlen(cpp_name);
  if (prefix != 0 && std::strncmp(message, cpp_name, prefix) == 0 && std::strncmp(message + prefix, ": ", 2) == 0)
    message += prefix + 2;
  return fail(status, call, message);
}

/// Runs `body`; no exception gets past this into C.
template <class Body>
RPstatus guarded(const char* call, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return fail(RP_ERROR_OUT_OF_MEMORY, call, "out of memory");
  } catch (const std::exception& e) {
    return fail(RP_ERROR_INTERNAL, call, e.what());
  } catch (...) {
    return fail(RP_ERROR_INTERNAL, call, "unknown exception");
  }
}

RPstatus null_argument(const char* call, const char* name) {
  char message[128];
  std::snprintf(message, sizeof message, "%s is NULL", name);
  return fail(RP_ERROR_INVALID_ARGUMENT, call, message);
}

constexpr const char* kIsaValues = "RP_ISA_AUTO (0), RP_ISA_SCALAR, RP_ISA_AVX2, RP_ISA_AVX512 (3)";
constexpr const char* kMethodValues =
    "RP_METHOD_STABLE (0), RP_METHOD_NAIVE, RP_METHOD_GEOMETRIC, RP_METHOD_PRECISE (3)";

RPstatus bad_enum(const char* call, const char* name, int value, const char* valid) {
  char message[192];
  std::snprintf(message, sizeof message, "%s is %d (must be one of %s)", name, value, valid);
  return fail(RP_ERROR_INVALID_ARGUMENT, call, message);
}

/// Runs `fill` under the scene's lock once the scene is known to exist and
/// not to be committed yet (checked under the lock, so two commits cannot race).
template <class Fill>
RPstatus fill_scene(const char* call, RPscene scene, Fill&& fill) {
  if (scene == nullptr) return null_argument(call, "scene");
  std::lock_guard<std::mutex> lock(scene->mutex);
  if (scene->committed.load(std::memory_order_relaxed))
    return fail(RP_ERROR_COMMITTED, call, "scene is already committed; it is read-only after rp_scene_commit");
  return fill();
}

/// Checks shared by the tracing calls: a committed scene, known ISA and method.
RPstatus check_traceable(const char* call, RPscene scene, RPisa isa, RPmethod method) {
  if (scene == nullptr) return null_argument(call, "scene");
  if (int(isa) < int(RP_ISA_AUTO) || int(isa) > int(RP_ISA_AVX512))
    return bad_enum(call, "isa", int(isa), kIsaValues);
  if (int(method) < int(RP_METHOD_STABLE) || int(method) > int(RP_METHOD_PRECISE))
    return bad_enum(call, "method", int(method), kMethodValues);
  if (!scene->committed.load(std::memory_order_acquire))
    return fail(RP_ERROR_NOT_COMMITTED, call, "scene is not committed (call rp_scene_commit first)");
  return RP_OK;
}

/// Checks an RPoptions field by field (each message names options.<field>
/// and its value) and turns it into the C++ options.
RPstatus options_of(const char* call, const RPoptions* o, raypack::Options* out) {
  if (o == nullptr) return null_argument(call, "options");
  if (int(o->isa) < int(RP_ISA_AUTO) || int(o->isa) > int(RP_ISA_AVX512))
    return bad_enum(call, "options.isa", int(o->isa), kIsaValues);
  if (int(o->method) < int(RP_METHOD_STABLE) || int(o->method) > int(RP_METHOD_PRECISE))
    return bad_enum(call, "options.method", int(o->method), kMethodValues);
  if (int(o->accel) < int(RP_ACCEL_AUTO) || int(o->accel) > int(RP_ACCEL_BVH))
    return bad_enum(call, "options.accel", int(o->accel), "RP_ACCEL_AUTO (0), RP_ACCEL_BRUTE, RP_ACCEL_BVH (2)");
  if (int(o->shading) < int(RP_SHADING_LAMBERT) || int(o->shading) > int(RP_SHADING_FACING))
    return bad_enum(call, "options.shading", int(o->shading), "RP_SHADING_LAMBERT (0), RP_SHADING_FACING (1)");
  if (o->shadows != 0 && o->shadows != 1) {
    char message[96];
    std::snprintf(message, sizeof message, "options.shadows is %d (must be 0 or 1)", o->shadows);
    return fail(RP_ERROR_INVALID_ARGUMENT, call, message);
  }
  out->isa = raypack::Isa(int(o->isa));
  out->method = raypack::Method(int(o->method));
  out->accel = raypack::Accel(int(o->accel));
  out->threads = unsigned(o->threads);
  out->shading = raypack::Shading(int(o->shading));
  out->shadows = o->shadows == 1;
  return RP_OK;
}

/// The scene checks of the *_with calls (the options carry ISA and method).
RPstatus check_committed(const char* call, RPscene scene) {
  if (scene == nullptr) return null_argument(call, "scene");
  if (!scene->committed.load(std::memory_order_acquire))
    return fail(RP_ERROR_NOT_COMMITTED, call, "scene is not committed (call rp_scene_commit first)");
  return RP_OK;
}

/// The frame of the *_with calls: under guarded(), `body(options)` runs once
/// the options are valid and the scene is committed.
template <class Body>
RPstatus guarded_with(const char* call, RPscene scene, const RPoptions* options, Body&& body) noexcept {
  return guarded(call, [&] {
    raypack::Options o;
    if (RPstatus s = options_of(call, options, &o); s != RP_OK) return s;
    if (RPstatus s = check_committed(call, scene); s != RP_OK) return s;
    return body(o);
  });
}

raypack::Camera camera_of(const RPcamera& camera) {
  raypack::Camera cam;
  for (int k = 0; k < 3; ++k)
    cam.pos[k] = camera.pos[k], cam.look_at[k] = camera.look_at[k], cam.up[k] = camera.up[k];
  cam.vfov_deg = camera.vfov_deg;
  cam.width = camera.width;
  cam.height = camera.height;
  return cam;
}

raypack::RayStream stream_of(const RPrays& r) {
  return {r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tnear, r.tfar};
}

}  // namespace

extern "C" {

RPscene rp_scene_new(void) {
  try {
    return new RPsceneImpl;
  } catch (...) {
    fail(RP_ERROR_OUT_OF_MEMORY, "rp_scene_new", "out of memory");
    return nullptr;
  }
}

void rp_scene_release(RPscene scene) { delete scene; }

RPstatus rp_scene_add_spheres(RPscene scene, size_t count, const float* cx, const float* cy, const float* cz,
                              const float* radius, const float* albedo_r, const float* albedo_g,
                              const float* albedo_b) {
  constexpr const char* kCall = "rp_scene_add_spheres";
  return guarded(kCall, [&] {
    return fill_scene(kCall, scene, [&] {
      return report(scene->scene.add_spheres(count, cx, cy, cz, radius, albedo_r, albedo_g, albedo_b), kCall,
                    "add_spheres", RP_ERROR_COMMITTED);
    });
  });
}

RPstatus rp_scene_add_distant_light(RPscene scene, float dir_x, float dir_y, float dir_z, float r, float g,
                                    float b, float intensity) {
  constexpr const char* kCall = "rp_scene_add_distant_light";
  return guarded(kCall, [&] {
    return fill_scene(kCall, scene, [&] {
      raypack::DistantLight light;
      light.direction[0] = dir_x, light.direction[1] = dir_y, light.direction[2] = dir_z;
      light.color[0] = r, light.color[1] = g, light.color[2] = b;
      light.intensity = intensity;
      return report(scene->scene.add_distant_light(light), kCall, "add_distant_light", RP_ERROR_COMMITTED);
    });
  });
}

RPstatus rp_scene_set_background(RPscene scene, float r, float g, float b) {
  constexpr const char* kCall = "rp_scene_set_background";
  return guarded(kCall, [&] {
    return fill_scene(kCall, scene, [&] {
      return report(scene->scene.set_background(r, g, b), kCall, "set_background", RP_ERROR_COMMITTED);
    });
  });
}

RPstatus rp_scene_commit(RPscene scene) {
  constexpr const char* kCall = "rp_scene_commit";
  return guarded(kCall, [&] {
    return fill_scene(kCall, scene, [&] {
      const RPstatus s = report(scene->scene.commit(), kCall, "commit", RP_ERROR_COMMITTED);
      // Release: a thread that sees committed == true sees the finished scene.
      if (s == RP_OK) scene->committed.store(true, std::memory_order_release);
      return s;
    });
  });
}

RPstatus rp_intersect(RPscene scene, RPisa isa, RPmethod method, size_t count, const RPrays* rays,
                      RPhits* hits) {
  constexpr const char* kCall = "rp_intersect";
  return guarded(kCall, [&] {
    if (RPstatus s = check_traceable(kCall, scene, isa, method); s != RP_OK) return s;
    if (rays == nullptr) return null_argument(kCall, "rays");
    if (hits == nullptr) return null_argument(kCall, "hits");
    const raypack::HitStream out{hits->t, hits->sphere, hits->ng_x, hits->ng_y, hits->ng_z};
    return report(raypack::intersect(scene->scene, raypack::Isa(isa), raypack::Method(method), count,
                                     stream_of(*rays), out),
                  kCall, "intersect", RP_ERROR_NOT_COMMITTED);
  });
}

RPstatus rp_occluded(RPscene scene, RPisa isa, RPmethod method, size_t count, const RPrays* rays,
                     uint8_t* occluded) {
  constexpr const char* kCall = "rp_occluded";
  return guarded(kCall, [&] {
    if (RPstatus s = check_traceable(kCall, scene, isa, method); s != RP_OK) return s;
    if (rays == nullptr) return null_argument(kCall, "rays");
    return report(raypack::occluded(scene->scene, raypack::Isa(isa), raypack::Method(method), count,
                                    stream_of(*rays), occluded),
                  kCall, "occluded", RP_ERROR_NOT_COMMITTED);
  });
}

RPstatus rp_render(RPscene scene, const RPcamera* camera, RPisa isa, RPmethod method, int shadows, int threads,
                   float* rgb) {
  constexpr const char* kCall = "rp_render";
  return guarded(kCall, [&] {
    if (RPstatus s = check_traceable(kCall, scene, isa, method); s != RP_OK) return s;
    if (camera == nullptr) return null_argument(kCall, "camera");
    if (threads < 0) {
      char message[96];
      std::snprintf(message, sizeof message, "threads is %d (must be >= 0; 0 means all cores)", threads);
      return fail(RP_ERROR_INVALID_ARGUMENT, kCall, message);
    }
    const raypack::Camera cam = camera_of(*camera);
    raypack::RenderOptions options;
    options.isa = raypack::Isa(isa);
    options.method = raypack::Method(method);
    options.shading = raypack::Shading::Lambert;
    options.shadows = shadows != 0;
    options.threads = unsigned(threads);
    return report(raypack::render(scene->scene, cam, options, rgb), kCall, "render", RP_ERROR_NOT_COMMITTED);
  });
}

void rp_options_init(RPoptions* options) {
  if (options == nullptr) return;
  options->isa = RP_ISA_AUTO;
  options->method = RP_METHOD_STABLE;
  options->accel = RP_ACCEL_AUTO;
  options->threads = 0;
  options->shading = RP_SHADING_LAMBERT;
  options->shadows = 1;
}

RPstatus rp_intersect_with(RPscene scene, const RPoptions* options, size_t count, const RPrays* rays,
                           RPhits* hits) {
  constexpr const char* kCall = "rp_intersect_with";
  return guarded_with(kCall, scene, options, [&](const raypack::Options& o) {
    if (rays == nullptr) return null_argument(kCall, "rays");
    if (hits == nullptr) return null_argument(kCall, "hits");
    const raypack::HitStream out{hits->t, hits->sphere, hits->ng_x, hits->ng_y, hits->ng_z};
    return report(raypack::intersect(scene->scene, o, count, stream_of(*rays), out), kCall, "intersect",
                  RP_ERROR_NOT_COMMITTED);
  });
}

RPstatus rp_occluded_with(RPscene scene, const RPoptions* options, size_t count, const RPrays* rays,
                          uint8_t* occluded) {
  constexpr const char* kCall = "rp_occluded_with";
  return guarded_with(kCall, scene, options, [&](const raypack::Options& o) {
    if (rays == nullptr) return null_argument(kCall, "rays");
    return report(raypack::occluded(scene->scene, o, count, stream_of(*rays), occluded), kCall, "occluded",
                  RP_ERROR_NOT_COMMITTED);
  });
}

RPstatus rp_render_with(RPscene scene, const RPcamera* camera, const RPoptions* options, float* rgb) {
  constexpr const char* kCall = "rp_render_with";
  return guarded_with(kCall, scene, options, [&](const raypack::Options& o) {
    if (camera == nullptr) return null_argument(kCall, "camera");
    return report(raypack::render(scene->scene, camera_of(*camera), o, rgb), kCall, "render",
                  RP_ERROR_NOT_COMMITTED);
  });
}

const char* rp_status_message(RPstatus status) {
  switch (int(status)) {
    case RP_OK: return "ok";
    case RP_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RP_ERROR_UNSUPPORTED_ISA: return "ISA not supported by this CPU/OS";
    case RP_ERROR_NOT_COMMITTED: return "scene not committed";
    case RP_ERROR_COMMITTED: return "scene already committed (read-only)";
    case RP_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RP_ERROR_INTERNAL: return "internal error";
  }
  return "unknown status";
}

const char* rp_last_error(void) { return tls_last_error; }

RPisa rp_best_isa(void) { return RPisa(int(raypack::best_isa())); }

int rp_isa_supported(RPisa isa) {
  if (int(isa) < int(RP_ISA_AUTO) || int(isa) > int(RP_ISA_AVX512)) return 0;
  return raypack::isa_supported(raypack::Isa(int(isa))) ? 1 : 0;
}

const char* rp_version(void) { return raypack::version(); }

}  // extern "C"
