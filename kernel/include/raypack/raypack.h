/* raypack C API: a thin, stable C99 layer over the C++ API (raypack.hpp).
 *
 * Every function checks its arguments and returns an RPstatus; on an error it
 * writes nothing to the caller's outputs, and rp_last_error() holds a message
 * naming the argument, the index and the value. No C++ exception ever leaves
 * this API.
 *
 * Threads: a scene may be filled (add, set, commit) from any thread; those
 * calls are serialised inside the scene. After rp_scene_commit() the scene is
 * read-only and any number of threads may call rp_intersect, rp_occluded and
 * rp_render on it at once. rp_scene_release() must not race with other calls
 * on the same scene. */
#ifndef RAYPACK_RAYPACK_H
#define RAYPACK_RAYPACK_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define RP_API
#elif defined(__GNUC__)
/* The library is built with hidden symbols; only what is marked here is exported. */
#define RP_API __attribute__((visibility("default")))
#else
#define RP_API
#endif

/* In C++ the enums get int as fixed underlying type, so every int value a C
 * caller passes is a valid enum value and can be rejected by the checks. */
#if defined(__cplusplus)
#define RP_ENUM(name) enum name : int
#else
#define RP_ENUM(name) enum name
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** A scene of spheres and distant lights; opaque. */
typedef struct RPsceneImpl* RPscene;

/** Instruction-set path. AUTO picks the best the CPU and OS support, unless the
 *  environment variable RAYPACK_ISA (scalar|avx2|avx512|auto) says otherwise. */
typedef RP_ENUM(RPisa) {
  RP_ISA_AUTO = 0,
  RP_ISA_SCALAR = 1,
  RP_ISA_AVX2 = 2,
  RP_ISA_AVX512 = 3
} RPisa;

/** Ray/sphere intersection formula; STABLE is the default choice. */
typedef RP_ENUM(RPmethod) {
  RP_METHOD_STABLE = 0,
  RP_METHOD_NAIVE = 1,
  RP_METHOD_GEOMETRIC = 2,
  RP_METHOD_PRECISE = 3
} RPmethod;

/** Acceleration structure. AUTO uses the BVH above a measured sphere count
 *  (brute force is faster for a handful of spheres); BRUTE and BVH force one.
 *  Both give bit-identical answers. */
typedef RP_ENUM(RPaccel) {
  RP_ACCEL_AUTO = 0,
  RP_ACCEL_BRUTE = 1,
  RP_ACCEL_BVH = 2
} RPaccel;

/** Surface shading of rp_render_with: Lambert (albedo / pi * intensity *
 *  colour * max(0, N.L), summed over lights) or the facing ratio max(0, -N.D). */
typedef RP_ENUM(RPshading) {
  RP_SHADING_LAMBERT = 0,
  RP_SHADING_FACING = 1
} RPshading;

/** Result of every fallible call; rp_last_error() has the details. */
typedef RP_ENUM(RPstatus) {
  RP_OK = 0,
  RP_ERROR_INVALID_ARGUMENT = 1, /**< a null pointer, NaN, infinity, negative radius, unknown enum, ... */
  RP_ERROR_UNSUPPORTED_ISA = 2,  /**< the requested ISA is not available on this CPU/OS */
  RP_ERROR_NOT_COMMITTED = 3,    /**< the scene is traced or rendered before rp_scene_commit() */
  RP_ERROR_COMMITTED = 4,        /**< the scene is changed (or committed again) after rp_scene_commit() */
  RP_ERROR_OUT_OF_MEMORY = 5,
  RP_ERROR_INTERNAL = 6          /**< an unexpected failure inside raypack (a bug: please report) */
} RPstatus;

/** Caller-made rays as eight SoA arrays of `count` floats each (any alignment).
 *  Origins and directions must be finite; a direction need not be unit length
 *  (its length must lie in [1e-18, 1e18]) and t is measured in units of it.
 *  tnear and tfar must not be NaN; the range [tnear, tfar] is inclusive. */
typedef struct RPrays {
  const float* org_x;
  const float* org_y;
  const float* org_z;
  const float* dir_x;
  const float* dir_y;
  const float* dir_z;
  const float* tnear;
  const float* tfar;
} RPrays;

/** Where nearest hits go, `count` elements each. A miss gives t = +inf and
 *  sphere = -1 (and a zero normal). ng_x/y/z receive the unit geometric
 *  normal; set all three or none (NULL). Outputs must not overlap the rays. */
typedef struct RPhits {
  float* t;
  int32_t* sphere;
  float* ng_x;
  float* ng_y;
  float* ng_z;
} RPhits;

/** Pinhole camera. vfov_deg is the full vertical angle, in (0, 180); pixel
 *  (x, y) looks through its centre (x + 0.5, y + 0.5); row 0 is the top of
 *  the image; the image's right is cross(forward, up), forward = look_at - pos. */
typedef struct RPcamera {
  float pos[3];
  float look_at[3];
  float up[3];
  float vfov_deg;
  uint32_t width;
  uint32_t height;
} RPcamera;

/** How the *_with calls run. Fill it with rp_options_init() and change the
 *  fields wanted, so fields added later get their defaults. The stream calls
 *  read isa, method, accel and threads; rp_render_with reads them all.
 *  threads: 0 uses every core; any other value is the most threads the call
 *  uses (a short stream runs on fewer). Answers and images are bit-identical
 *  for every thread count. shadows is 0 or 1. */
typedef struct RPoptions {
  RPisa isa;
  RPmethod method;
  RPaccel accel;
  uint32_t threads;
  RPshading shading;
  int shadows;
} RPoptions;

/** A new empty scene, or NULL when out of memory (see rp_last_error()). */
RP_API RPscene rp_scene_new(void);
/** Frees the scene; NULL is ignored. */
RP_API void rp_scene_release(RPscene scene);

/** Adds `count` spheres from SoA arrays. Centres must be finite, radii in
 *  [1e-18, 1e18]; albedo pointers may be NULL (0.18), else finite and >= 0. A failed
 *  call adds nothing. count 0 adds nothing and succeeds. */
RP_API RPstatus rp_scene_add_spheres(RPscene scene, size_t count, const float* cx, const float* cy,
                                     const float* cz, const float* radius, const float* albedo_r,
                                     const float* albedo_g, const float* albedo_b);
/** Adds a light infinitely far away. (dir_x, dir_y, dir_z) is the direction the
 *  light travels: finite and non-zero, any length. Colour and intensity finite
 *  and >= 0. Lambert shading: albedo / pi * intensity * colour * max(0, N.L). */
RP_API RPstatus rp_scene_add_distant_light(RPscene scene, float dir_x, float dir_y, float dir_z,
                                           float r, float g, float b, float intensity);
/** The colour of rays that hit nothing (finite); black by default. */
RP_API RPstatus rp_scene_set_background(RPscene scene, float r, float g, float b);
/** Builds what the kernels need; the scene is read-only afterwards. */
RP_API RPstatus rp_scene_commit(RPscene scene);

/** Nearest hit with t in [tnear, tfar] for each of `count` rays, in any order
 *  and any number (0 is fine), on the calling thread (rp_intersect_with
 *  takes a thread count). Among equal t the lowest sphere index wins. A ray
 *  whose range is empty (tnear > tfar) misses. */
RP_API RPstatus rp_intersect(RPscene scene, RPisa isa, RPmethod method, size_t count,
                             const RPrays* rays, RPhits* hits);
/** occluded[i] = 1 where any sphere lies in [tnear, tfar] of ray i, else 0. */
RP_API RPstatus rp_occluded(RPscene scene, RPisa isa, RPmethod method, size_t count,
                            const RPrays* rays, uint8_t* occluded);
/** Renders width * height * 3 linear floats (RGB), row by row from the top,
 *  with Lambert shading. shadows non-zero casts an occlusion ray per shaded
 *  point and light. threads >= 0, 0 means all cores. The image does not
 *  depend on the thread count or the ISA. */
RP_API RPstatus rp_render(RPscene scene, const RPcamera* camera, RPisa isa, RPmethod method,
                          int shadows, int threads, float* rgb);

/** Sets RP_ISA_AUTO, RP_METHOD_STABLE, RP_ACCEL_AUTO, threads 0 (every
 *  core), RP_SHADING_LAMBERT, shadows 1. NULL is ignored. */
RP_API void rp_options_init(RPoptions* options);
/** rp_intersect with the options' ISA, method, acceleration structure and
 *  threads (the stream is cut into chunks traced on the library's worker
 *  threads; every ray gets the same answer as on one thread). A NULL options,
 *  an unknown enum value or shadows other than 0 or 1 is
 *  RP_ERROR_INVALID_ARGUMENT, and rp_last_error() names the field and value. */
RP_API RPstatus rp_intersect_with(RPscene scene, const RPoptions* options, size_t count, const RPrays* rays,
                                  RPhits* hits);
/** rp_occluded with the options, as rp_intersect_with. */
RP_API RPstatus rp_occluded_with(RPscene scene, const RPoptions* options, size_t count, const RPrays* rays,
                                 uint8_t* occluded);
/** rp_render with every option: ISA, method, acceleration structure, threads,
 *  shading and shadows. */
RP_API RPstatus rp_render_with(RPscene scene, const RPcamera* camera, const RPoptions* options, float* rgb);

/** A short, static description of a status ("invalid argument", ...). */
RP_API const char* rp_status_message(RPstatus status);
/** The full message of the last error on the calling thread (which function,
 *  argument, index and value), or "" if there was none. Successful calls leave
 *  it unchanged; the text stays valid until the next error on this thread. */
RP_API const char* rp_last_error(void);
/** The best ISA the CPU and OS support (ignores RAYPACK_ISA). */
RP_API RPisa rp_best_isa(void);
/** 1 if the CPU and OS can run `isa` (AUTO and SCALAR always), else 0. */
RP_API int rp_isa_supported(RPisa isa);
/** The library version, e.g. "0.1.0". */
RP_API const char* rp_version(void);

#ifdef __cplusplus
}
#endif

#undef RP_ENUM

#endif /* RAYPACK_RAYPACK_H */
