// raypack C++ API: scenes of spheres and distant lights, rendering, and ray streams.
//
// The API takes plain pointers and counts; no SIMD type appears here, so a
// consumer's compiler flags never decide which instruction set runs. The
// library carries a scalar, an AVX2 and an AVX-512 path and picks one at run
// time (see Isa).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace raypack {

namespace detail {
struct SceneData;
}

/// Instruction-set path. Auto picks the best the CPU and OS support, unless
/// the environment variable RAYPACK_ISA (scalar|avx2|avx512|auto) says otherwise.
enum class Isa : int { Auto = 0, Scalar = 1, Avx2 = 2, Avx512 = 3 };

/// Ray/sphere intersection formula. Stable is the default; docs/accuracy.md says
/// what each costs and where each fails.
enum class Method : int { Stable = 0, Naive = 1, Geometric = 2, Precise = 3 };

/// Acceleration structure for intersection. Auto uses the BVH above a
/// measured sphere count (brute force is faster for a handful of spheres);
/// Brute and Bvh force one. Both give bit-identical hits.
enum class Accel : int { Auto = 0, Brute = 1, Bvh = 2 };

/// Surface shading: Lambert (albedo / pi * intensity * colour * max(0, N.L),
/// summed over lights) or the facing ratio max(0, -N.D).
enum class Shading : int { Lambert = 0, Facing = 1 };

enum class StatusCode : int {
  Ok = 0,
  InvalidArgument,  ///< a null pointer, a NaN, a negative radius, ...
  UnsupportedIsa,   ///< the requested ISA is not available on this CPU/OS
  NotCommitted,     ///< the scene is used before commit(), or changed after it
  OutOfMemory,
};

/// Result of every fallible call. `message` names the argument, index and value.
/// A default-constructed Status is success (code Ok, empty message).
struct Status {
  StatusCode code = StatusCode::Ok;
  std::string message;
  bool ok() const { return code == StatusCode::Ok; }
};

/// Default surface albedo: the average reflectance of real-world surfaces.
inline constexpr float kDefaultAlbedo = 0.18f;
/// Radii outside [kMinRadius, kMaxRadius] are rejected: r² must stay a normal float.
inline constexpr float kMinRadius = 1e-18f;
inline constexpr float kMaxRadius = 1e18f;

struct Sphere {
  float center[3] = {0.f, 0.f, 0.f};
  float radius = 1.f;
  float albedo[3] = {kDefaultAlbedo, kDefaultAlbedo, kDefaultAlbedo};
};

/// A light infinitely far away. `direction` is the way the light travels
/// (the surface sees it along L = -direction); it need not be unit length.
struct DistantLight {
  float direction[3] = {0.f, -1.f, 0.f};
  float color[3] = {1.f, 1.f, 1.f};
  float intensity = 1.f;
};

/// Pinhole camera. vfov_deg is the full vertical angle; pixel (x, y) looks
/// through its centre (x + 0.5, y + 0.5); row 0 is the top of the image; the
/// image's right is cross(forward, up), forward = look_at - pos.
struct Camera {
  float pos[3] = {0.f, 0.f, 0.f};
  float look_at[3] = {0.f, 0.f, -1.f};
  float up[3] = {0.f, 1.f, 0.f};
  float vfov_deg = 60.f;
  uint32_t width = 640;
  uint32_t height = 480;
};

/// A scene: spheres and distant lights, read-only after commit().
/// After commit, any number of threads may render or trace against it.
class Scene {
 public:
  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// Adds `count` spheres from SoA arrays. Albedo pointers may be null (0.18).
  /// Centres must be finite, radii in [kMinRadius, kMaxRadius], albedos finite and >= 0.
  Status add_spheres(std::size_t count, const float* cx, const float* cy, const float* cz,
                     const float* radius, const float* albedo_r = nullptr,
                     const float* albedo_g = nullptr, const float* albedo_b = nullptr);
  Status add_sphere(const Sphere& sphere);
  /// Direction must be finite and non-zero; colour and intensity finite and >= 0.
  Status add_distant_light(const DistantLight& light);
  /// Colour of rays that hit nothing; any finite value (a negative one can mark misses).
  Status set_background(float r, float g, float b);
  /// Lays the data out for the kernels and builds the BVH on all cores; the
  /// scene is read-only afterwards.
  Status commit();
  /// commit() with the BVH built on at most `build_threads` threads (0: all
  /// cores). The tree is the same for any thread count.
  Status commit(unsigned build_threads);

  bool committed() const;
  std::size_t sphere_count() const;
  std::size_t light_count() const;
  /// Bytes held by the acceleration structure (the BVH's nodes and leaf
  /// copies of the spheres); 0 before commit.
  std::size_t accel_bytes() const;

  const detail::SceneData& data() const { return *data_; }

 private:
  std::unique_ptr<detail::SceneData> data_;
};

/// How render and the options overloads of intersect and occluded run (the
/// C API's RPoptions; also called Options). The stream calls read isa,
/// method, accel and threads.
struct RenderOptions {
  Isa isa = Isa::Auto;
  Method method = Method::Stable;
  Shading shading = Shading::Lambert;
  bool shadows = true;   ///< one occlusion ray per shaded point and light (render)
  unsigned threads = 0;  ///< 0: all cores; results are the same for any count
  Accel accel = Accel::Auto;
};
/// The options of every call; the same struct (its first name is kept for
/// the library's binary interface).
using Options = RenderOptions;

struct RenderStats {
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;
  double seconds = 0.0;  ///< wall time of the tracing and shading
  Isa isa = Isa::Auto;   ///< the path that ran
};

/// Renders width * height * 3 linear floats, row by row from the top.
/// The image is bit-identical for any thread count and any ISA.
Status render(const Scene& scene, const Camera& camera, const RenderOptions& options, float* rgb,
              RenderStats* stats = nullptr);

/// Caller-made rays as SoA arrays. Directions need not be unit length (they
/// must be finite and non-zero); t is measured in units of the given direction.
struct RayStream {
  const float* org_x;
  const float* org_y;
  const float* org_z;
  const float* dir_x;
  const float* dir_y;
  const float* dir_z;
  const float* tnear;
  const float* tfar;
};

/// Where nearest hits go. ng_x/y/z (the unit geometric normal) may be null.
struct HitStream {
  float* t;
  int32_t* sphere;  ///< -1 for a miss
  float* ng_x = nullptr;
  float* ng_y = nullptr;
  float* ng_z = nullptr;
};

/// Nearest hit with t in [tnear, tfar] for each of `count` rays.
Status intersect(const Scene& scene, Isa isa, Method method, std::size_t count,
                 const RayStream& rays, const HitStream& hits);
/// occluded[i] = 1 where any sphere lies in [tnear, tfar] of ray i, else 0.
Status occluded(const Scene& scene, Isa isa, Method method, std::size_t count,
                const RayStream& rays, uint8_t* occluded);
/// As above with the acceleration structure chosen (the overloads without it use Auto).
Status intersect(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                 const RayStream& rays, const HitStream& hits);
Status occluded(const Scene& scene, Isa isa, Method method, Accel accel, std::size_t count,
                const RayStream& rays, uint8_t* occluded);

/// Nearest hits on up to options.threads threads (0: all cores): the stream
/// is cut into chunks traced on the library's worker threads. Every ray gets
/// the same sphere and t bits as on one thread, whatever the count and split.
Status intersect(const Scene& scene, const Options& options, std::size_t count, const RayStream& rays,
                 const HitStream& hits);
/// Occlusion on up to options.threads threads, as the intersect overload above.
Status occluded(const Scene& scene, const Options& options, std::size_t count, const RayStream& rays,
                uint8_t* occluded);

/// True if the CPU and OS can run the path (Auto and Scalar always).
bool isa_supported(Isa isa);
/// The best path the CPU and OS support, ignoring RAYPACK_ISA.
Isa best_isa();
/// What Isa::Auto resolves to: RAYPACK_ISA if set, else best_isa().
Status resolve_isa(Isa requested, Isa* chosen);
const char* isa_name(Isa isa);
/// Parses "scalar", "avx2", "avx512" or "auto"; false if unknown.
bool parse_isa(const std::string& name, Isa* isa);
const char* method_name(Method method);
const char* accel_name(Accel accel);
/// Parses "auto", "brute" or "bvh"; false if unknown.
bool parse_accel(const std::string& name, Accel* accel);
bool parse_method(const std::string& name, Method* method);
/// SIMD width of a path: 1, 8 or 16.
unsigned isa_width(Isa isa);

/// The CPU's brand string (CPUID), e.g. for benchmark context.
std::string cpu_name();

/// Accel::Auto renders through the BVH scenes with more spheres than this on
/// `isa` (Auto: the path Auto picks here): the measured crossover of brute
/// force and the BVH for renders, one per ISA (`raypack info` prints them;
/// docs/acceleration.md says how they are measured).
std::size_t bvh_crossover(Isa isa = Isa::Auto);

/// The same for the ray-stream calls (intersect, occluded), which cull
/// nothing per tile and so cross at fewer spheres than renders: streams of
/// scattered rays, and (the next) streams whose rays all share one origin.
std::size_t bvh_stream_crossover(Isa isa = Isa::Auto);
std::size_t bvh_one_origin_stream_crossover(Isa isa = Isa::Auto);

/// What Accel::Auto looks at in a committed scene, and what it chose
/// (docs/mixed-scales.md). Huge spheres (radius over 64 times the typical
/// one, at most 8 of them) stay out of the BVH's tree and the shadow grids'
/// cells and are tested on their own; Auto compares the other spheres'
/// count with the crossover, and for a render below it, how many spheres
/// brute force's tile culling would test per sphere it keeps.
struct SceneShape {
  std::size_t spheres = 0;
  std::size_t huge_spheres = 0;
  float typical_radius = 0.f;   ///< the radius 7/8 of the spheres are below
  float largest_radius = 0.f;
  float box_lo[3] = {0.f, 0.f, 0.f}, box_hi[3] = {0.f, 0.f, 0.f};  ///< the spheres' box without the huge ones
  std::size_t lights = 0;
  std::size_t grid_cells = 0;        ///< the shadow grids' cells, all lights together
  std::size_t grid_longest_list = 0; ///< the most spheres one cell lists
  double grid_mean_list = 0.0;       ///< spheres listed per non-empty cell
  /// With a camera: the spheres brute force's tile culling keeps per 16x16
  /// tile of that view, on average over the image. Where the spheres
  /// besides the huge ones outnumber it over 1,000 to one (a view mostly of
  /// sky), Auto renders through the BVH whatever the count.
  double listed_per_tile = 0.0;
  bool render_uses_bvh = false;      ///< Auto's choice for renders on the given ISA (of the view, if given)
  bool stream_uses_bvh = false;      ///< and for ray streams of scattered rays
  bool one_origin_stream_uses_bvh = false;  ///< and for streams whose rays share one origin
};
/// The shape of a committed scene on `isa` (Auto: the path Auto picks), and
/// with a camera (may be null), of that view.
Status scene_shape(const Scene& scene, Isa isa, SceneShape* shape, const Camera* camera = nullptr);

const char* version();
const char* xsimd_version();

}  // namespace raypack
