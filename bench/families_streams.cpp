// Ray streams as an embedder traces them, raypack's options calls beside
// Embree's rtcIntersect1/16 and rtcOccluded1/16 on the same rays: a diffuse
// bounce and an ambient-occlusion ray (length 2) from every primary hit,
// uniformly random rays through the scene's box, and the camera rays
// themselves. Every path's hit or occlusion flags are checked against
// raypack's one-thread answer (brute force where affordable) first.
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_scenes.hpp"
#include "scenes/scene_desc.hpp"
#include "families.hpp"
#include "suite.hpp"
#ifdef RAYPACK_BENCH_HAVE_EMBREE
#include "baselines/embree_baseline.hpp"
#endif

namespace raypack::bench {
namespace {

/// What the rays are. Bounce, Random and Camera are nearest-hit streams, Ao is any-hit.
enum class Kind { Bounce, Ao, Random, Camera };
constexpr Kind kKinds[] = {Kind::Bounce, Kind::Ao, Kind::Random, Kind::Camera};

const char* family_of(Kind k) {
  switch (k) {
    case Kind::Bounce: return "bounce";
    case Kind::Ao: return "ao";
    case Kind::Random: return "random";
    case Kind::Camera: return "camera-stream";
  }
  return "?";
}

/// Length of the ambient-occlusion rays, in the scenes' units (random-N
/// scenes fill [-2, 2]^3).
constexpr float kAoLength = 2.f;

/// The rays depend on nothing but the scene: the scenes' own generator.
using Random = tools::SplitMix64;

void push(RayArrays& r, const double o[3], const double d[3], float tfar) {
  r.org_x.push_back(float(o[0])), r.org_y.push_back(float(o[1])), r.org_z.push_back(float(o[2]));
  r.dir_x.push_back(float(d[0])), r.dir_y.push_back(float(d[1])), r.dir_z.push_back(float(d[2]));
  r.tnear.push_back(0.f), r.tfar.push_back(tfar);
}

/// A cosine-distributed direction about the unit normal n (Malley's method).
void cosine_direction(const double n[3], Random& rng, double d[3]) {
  const double u1 = rng.uniform(), u2 = rng.uniform();
  const double r = std::sqrt(u1), phi = 2.0 * 3.14159265358979323846 * u2;
  const double lx = r * std::cos(phi), ly = r * std::sin(phi), lz = std::sqrt(std::fmax(0.0, 1.0 - u1));
  // An orthonormal basis around n (Duff et al. 2017).
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1.0 / (sign + n[2]), b = n[0] * n[1] * a;
  const double t[3] = {1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]};
  const double s[3] = {b, sign + n[1] * n[1] * a, -n[1]};
  for (int k = 0; k < 3; ++k) d[k] = lx * t[k] + ly * s[k] + lz * n[k];
}

/// The rays of one scene, made once, and raypack's one-thread answers.
struct StreamSet {
  RayArrays rays[4];
  std::vector<uint8_t> reference[4];  ///< hit (nearest-hit kinds) or occluded flags
};

/// Flags of raypack's one-thread answer (the scene's reference accel), traced
/// in chunks on every core.
std::vector<uint8_t> reference_flags(BenchScene& s, const RayArrays& rays, bool any_hit) {
  const std::size_t n = rays.size();
  std::vector<uint8_t> flags(n);
  std::vector<float> t(n);
  std::vector<int32_t> sphere(n);
  std::string error;
  parallel_chunks(n, 4096, all_cores(), [&](std::size_t b, std::size_t e) {
    const Status st = any_hit ? occluded(s.scene, Isa::Auto, Method::Stable, s.reference_accel, e - b,
                                         rays.stream(b), flags.data() + b)
                              : intersect(s.scene, Isa::Auto, Method::Stable, s.reference_accel, e - b,
                                          rays.stream(b), HitStream{t.data() + b, sphere.data() + b});
    if (!st.ok()) error = st.message;
  });
  if (!error.empty()) throw std::runtime_error("stream reference of " + s.name + ": " + error);
  if (!any_hit)
    for (std::size_t i = 0; i < n; ++i) flags[i] = sphere[i] >= 0;
  return flags;
}

const StreamSet& stream_set(const std::string& scene_name) {
  static std::map<std::string, std::unique_ptr<StreamSet>> cache;
  auto& slot = cache[scene_name];
  if (slot) return *slot;
  BenchScene& s = bench_scene(scene_name);
  auto set = std::make_unique<StreamSet>();
  // Primary hits with normals, in pixel order.
  const RayArrays& primary = s.primary;
  const std::size_t n = primary.size();
  std::vector<float> t(n), nx(n), ny(n), nz(n);
  std::vector<int32_t> sphere(n);
  Options all;
  all.accel = s.reference_accel;
  if (Status st = intersect(s.scene, all, n, primary.stream(), {t.data(), sphere.data(), nx.data(), ny.data(), nz.data()});
      !st.ok())
    throw std::runtime_error("primary hits of " + scene_name + ": " + st.message);
  Random rng{0x5eed0000u + n};
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (sphere[i] < 0) continue;
    const double p[3] = {primary.org_x[i] + double(t[i]) * primary.dir_x[i],
                         primary.org_y[i] + double(t[i]) * primary.dir_y[i],
                         primary.org_z[i] + double(t[i]) * primary.dir_z[i]};
    const double normal[3] = {nx[i], ny[i], nz[i]};
    // Off the surface along the normal, scaled with the point's magnitude (as the shadow rays).
    const double offset = 1e-4 * (1.0 + std::fmax(std::fabs(p[0]), std::fmax(std::fabs(p[1]), std::fabs(p[2]))));
    const double o[3] = {p[0] + normal[0] * offset, p[1] + normal[1] * offset, p[2] + normal[2] * offset};
    double d[3];
    cosine_direction(normal, rng, d);
    push(set->rays[int(Kind::Bounce)], o, d, inf);
    cosine_direction(normal, rng, d);
    push(set->rays[int(Kind::Ao)], o, d, kAoLength);
  }
  // Uniformly random rays through the scene's box: as many as camera rays.
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (const Sphere& sp : s.desc.spheres)
    for (int k = 0; k < 3; ++k)
      lo[k] = std::fmin(lo[k], sp.center[k] - sp.radius), hi[k] = std::fmax(hi[k], sp.center[k] + sp.radius);
  for (std::size_t i = 0; i < n; ++i) {
    double o[3], d[3], len2;
    for (int k = 0; k < 3; ++k) o[k] = lo[k] + (hi[k] - lo[k]) * rng.uniform();
    do {
      for (double& v : d) v = 2.0 * rng.uniform() - 1.0;
      len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    } while (len2 > 1.0 || len2 < 1e-6);
    for (double& v : d) v /= std::sqrt(len2);
    push(set->rays[int(Kind::Random)], o, d, inf);
  }
  set->rays[int(Kind::Camera)] = primary;
  for (Kind k : kKinds) set->reference[int(k)] = reference_flags(s, set->rays[int(k)], k == Kind::Ao);
  slot = std::move(set);
  return *slot;
}

void report_rays(benchmark::State& state, std::size_t n) {
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(n));
  state.counters["rays"] = double(n);
}

/// One run's answers over a stream: hits (nearest-hit kinds) or flags (Ao).
struct StreamAnswers {
  explicit StreamAnswers(std::size_t n) : t(n), sphere(n), flags(n) {}
  std::vector<float> t;
  std::vector<int32_t> sphere;
  std::vector<uint8_t> flags;
};

/// Checks one `run` against the set's reference flags (for nearest-hit kinds a
/// hit is the flag), then times `run`.
template <class Run>
void check_then_time(benchmark::State& state, const std::string& key, const BenchScene& s, const StreamSet& set,
                     Kind kind, StreamAnswers& out, const Run& run) {
  const std::size_t n = out.flags.size();
  const CheckResult& verdict = checked(key, [&] {
    if (Status st = run(); !st.ok()) return CheckResult{false, st.message};
    if (kind != Kind::Ao)
      for (std::size_t i = 0; i < n; ++i) out.flags[i] = out.sphere[i] >= 0;
    return compare_flags(set.reference[int(kind)], out.flags);
  });
  if (!require(state, verdict)) return;
  for (auto _ : state) run();
  report_rays(state, n);
  label_reference(state, s.reference_accel);
}

void bm_raypack_stream(benchmark::State& state, std::string scene_name, Kind kind, Isa isa, unsigned threads,
                       std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const StreamSet& set = stream_set(scene_name);
  const RayArrays& rays = set.rays[int(kind)];
  const std::size_t n = rays.size();
  StreamAnswers out(n);
  Options options;
  options.isa = isa, options.threads = threads;
  check_then_time(state, key, s, set, kind, out, [&] {
    return kind == Kind::Ao ? occluded(s.scene, options, n, rays.stream(), out.flags.data())
                            : intersect(s.scene, options, n, rays.stream(), {out.t.data(), out.sphere.data()});
  });
}

#ifdef RAYPACK_BENCH_HAVE_EMBREE
constexpr embree::Api kApis[] = {embree::Api::One, embree::Api::Sixteen};

const embree::EmbreeScene& embree_scene(const std::string& scene_name, unsigned threads) {
  static std::map<std::string, std::unique_ptr<embree::EmbreeScene>> cache;
  auto& slot = cache[scene_name + "/" + std::to_string(threads)];
  if (!slot) slot = std::make_unique<embree::EmbreeScene>(baseline_desc(bench_scene(scene_name), "embree"), threads);
  return *slot;
}

void bm_embree_stream(benchmark::State& state, std::string scene_name, Kind kind, embree::Api api, unsigned threads,
                      std::string key) {
  BenchScene& s = bench_scene(scene_name);
  const StreamSet& set = stream_set(scene_name);
  const embree::EmbreeScene& e = embree_scene(scene_name, threads);
  const RayArrays& rays = set.rays[int(kind)];
  const std::size_t n = rays.size();
  StreamAnswers out(n);
  check_then_time(state, key, s, set, kind, out, [&] {
    parallel_chunks(n, 4096, threads, [&](std::size_t b, std::size_t end) {
      if (kind == Kind::Ao) {
        e.occluded(api, rays, b, end, out.flags.data());
      } else {
        e.intersect(api, rays, b, end, out.t.data(), out.sphere.data(), kind == Kind::Camera);
      }
    });
    return Status{};
  });
}
#endif

std::vector<std::string> stream_scenes() {
  if (suite().size == SuiteSize::Short) return {"random-512", "random-65536"};
  return {"random-1", "random-64", "random-512", "random-4096", "random-65536", "random-1048576"};
}

}  // namespace

void register_stream_families() {
  const SuiteConfig& cfg = suite();
  const Isa isas[] = {Isa::Avx2, Isa::Avx512};
  for (const std::string& scene : stream_scenes())
    for (Kind kind : kKinds)
      for (unsigned threads : cfg.thread_counts) {
        for (Isa isa : isas) {
          const std::string variant = std::string(isa_name(isa)) + ".stable.auto";
          const std::string name = bench_name(family_of(kind), "raypack", variant, scene, threads);
          if (!isa_supported(isa)) {
            register_skipped(name, std::string("this CPU/OS has no ") + isa_name(isa));
            continue;
          }
          timing(benchmark::RegisterBenchmark(name.c_str(), bm_raypack_stream, scene, kind, isa, threads, name),
                 threads);
        }
#ifdef RAYPACK_BENCH_HAVE_EMBREE
        for (embree::Api api : kApis) {
          const std::string name = bench_name(family_of(kind), "embree", embree::api_name(api), scene, threads);
          timing(benchmark::RegisterBenchmark(name.c_str(), bm_embree_stream, scene, kind, api, threads, name),
                 threads);
        }
#endif
      }
}

}  // namespace raypack::bench
