// Scene.intersect and Scene.occluded (see streams.hpp). The rays are read in
// place; each chunk's SoA copy (where the arrays are AoS) and its normals'
// AoS copy are made inside the chunk, with the GIL released.
#include "streams.hpp"

#include <emmintrin.h>  // SSE2

#include <algorithm>
#include <cstring>
#include <limits>
#include <vector>

#include "arrays.hpp"
#include "errors.hpp"
#include "stream_chunks.hpp"

namespace raypack::python {
namespace {

constexpr std::size_t K = kChunkRays;

/// The caller's rays, checked against each other.
struct Rays {
  Vec3Array origins, directions;
  RangeArray tnear, tfar;

  Rays(const py::handle& o, const py::handle& d, const py::handle& tn, const py::handle& tf)
      : origins(o, "origins"), directions(d, "directions") {
    if (directions.size() != origins.size())
      throw py::value_error("directions: expected shape (" + std::to_string(origins.size()) +
                            ", 3) like origins, got " + shape_text(py::array::ensure(d)));
    tnear = RangeArray(tn, "tnear", origins.size(), 0.f);
    tfar = RangeArray(tf, "tfar", origins.size(), std::numeric_limits<float>::infinity());
  }
  std::size_t size() const { return origins.size(); }
};

/// One thread's SoA scratch for a chunk: origins, directions, tnear, tfar,
/// a scalar tnear and tfar spread over a chunk, normals.
struct Scratch {
  std::vector<float> floats;
  float *org, *dir, *tnear, *tfar, *tnear_filled, *tfar_filled, *normal;

  void prepare(const Rays& rays) {
    if (!floats.empty()) return;
    floats.resize(13 * K);
    float* p = floats.data();
    org = p, dir = p + 3 * K, tnear = p + 6 * K, tfar = p + 7 * K;
    tnear_filled = p + 8 * K, tfar_filled = p + 9 * K, normal = p + 10 * K;
    std::fill(tnear_filled, tnear_filled + K, rays.tnear.scalar());
    std::fill(tfar_filled, tfar_filled + K, rays.tfar.scalar());
  }

  /// Rays [begin, end) as the C++ API's SoA stream.
  RayStream stream(const Rays& rays, std::size_t begin, std::size_t end) {
    prepare(rays);
    const std::size_t n = end - begin;
    const float* o[3];
    const float* d[3];
    rays.origins.columns(begin, n, org, o);
    rays.directions.columns(begin, n, dir, d);
    return {o[0], o[1], o[2], d[0], d[1], d[2], rays.tnear.values(begin, n, tnear, tnear_filled),
            rays.tfar.values(begin, n, tfar, tfar_filled)};
  }
};

/// The normals in the caller's (M, 3) layout; NaN where nothing was hit.
void interleave_normals(const float* __restrict x, const float* __restrict y, const float* __restrict z,
                        const int32_t* __restrict sphere, std::size_t n, float* __restrict xyz) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t i = 0;
  // Four rays at a time by SSE2 shuffles, as arrays.cpp's deinterleave.
  const __m128 nan4 = _mm_set1_ps(nan);
  for (; i + 4 <= n; i += 4) {
    const __m128 hit = _mm_castsi128_ps(
        _mm_cmpgt_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(sphere + i)), _mm_set1_epi32(-1)));
    auto or_nan = [&](const float* v) { return _mm_or_ps(_mm_and_ps(hit, _mm_loadu_ps(v + i)), _mm_andnot_ps(hit, nan4)); };
    const __m128 vx = or_nan(x), vy = or_nan(y), vz = or_nan(z);
    const __m128 xy01 = _mm_unpacklo_ps(vx, vy);                          // x0 y0 x1 y1
    const __m128 xy23 = _mm_unpackhi_ps(vx, vy);                          // x2 y2 x3 y3
    const __m128 zx = _mm_shuffle_ps(vz, xy01, _MM_SHUFFLE(2, 2, 0, 0));   // z0 z0 x1 x1
    const __m128 yz = _mm_shuffle_ps(xy01, vz, _MM_SHUFFLE(1, 1, 3, 3));   // y1 y1 z1 z1
    const __m128 zx3 = _mm_shuffle_ps(vz, xy23, _MM_SHUFFLE(2, 2, 2, 2));  // z2 z2 x3 x3
    const __m128 yz3 = _mm_shuffle_ps(xy23, vz, _MM_SHUFFLE(3, 3, 3, 3));  // y3 y3 z3 z3
    _mm_storeu_ps(xyz + 3 * i, _mm_shuffle_ps(xy01, zx, _MM_SHUFFLE(2, 0, 1, 0)));     // x0 y0 z0 x1
    _mm_storeu_ps(xyz + 3 * i + 4, _mm_shuffle_ps(yz, xy23, _MM_SHUFFLE(1, 0, 2, 0)));  // y1 z1 x2 y2
    _mm_storeu_ps(xyz + 3 * i + 8, _mm_shuffle_ps(zx3, yz3, _MM_SHUFFLE(2, 0, 2, 0)));  // z2 x3 y3 z3
  }
  for (; i < n; ++i) {
    const bool hit = sphere[i] >= 0;
    xyz[3 * i] = hit ? x[i] : nan;
    xyz[3 * i + 1] = hit ? y[i] : nan;
    xyz[3 * i + 2] = hit ? z[i] : nan;
  }
}

[[noreturn]] void throw_chunk_failure(const ChunkFailure& f) {
  Status s = f.status;
  if (s.code == StatusCode::InvalidArgument) s.message = stream_message(s.message, f.begin);
  throw_status(s);
  throw std::logic_error("unreachable");
}

/// For an empty stream the library still checks the scene, ISA and method.
Status check_empty(const Scene& scene, const StreamOptions& o, bool nearest) {
  float f = 0.f;
  int32_t id = 0;
  uint8_t flag = 0;
  const RayStream rays{&f, &f, &f, &f, &f, &f, &f, &f};
  if (nearest) return raypack::intersect(scene, o.isa, o.method, o.accel, 0, rays, HitStream{&f, &id});
  return raypack::occluded(scene, o.isa, o.method, o.accel, 0, rays, &flag);
}

}  // namespace

py::dict intersect(const SceneHandle& scene, const py::handle& origins, const py::handle& directions,
                   const py::handle& tnear, const py::handle& tfar, const StreamOptions& options) {
  const Rays rays(origins, directions, tnear, tfar);
  const std::size_t m = rays.size();
  py::array_t<float> t{py::ssize_t(m)};
  py::array_t<int32_t> sphere{py::ssize_t(m)};
  py::array_t<float> normal({py::ssize_t(m), py::ssize_t(3)});
  float* t_out = t.mutable_data();
  int32_t* sphere_out = sphere.mutable_data();
  float* normal_out = normal.mutable_data();

  const ChunkFailure failure = scene.read([&](const Scene* s) -> ChunkFailure {
    if (s == nullptr) return {SceneHandle::released_status()};
    if (m == 0) return {check_empty(*s, options, true)};
    return trace_in_chunks<Scratch>(m, options.threads, [&](Scratch& scratch, std::size_t b, std::size_t e) {
      const RayStream stream = scratch.stream(rays, b, e);
      const std::size_t n = e - b;
      float* nx = scratch.normal;
      float* ny = nx + K;
      float* nz = ny + K;
      Status st = raypack::intersect(*s, options.isa, options.method, options.accel, n, stream,
                                     HitStream{t_out + b, sphere_out + b, nx, ny, nz});
      if (!st.ok()) return st;
      interleave_normals(nx, ny, nz, sphere_out + b, n, normal_out + 3 * b);
      return st;
    });
  });
  if (!failure.status.ok()) throw_chunk_failure(failure);
  py::dict result;
  result["t"] = t;
  result["sphere"] = sphere;
  result["normal"] = normal;
  return result;
}

py::array occluded(const SceneHandle& scene, const py::handle& origins, const py::handle& directions,
                   const py::handle& tnear, const py::handle& tfar, const StreamOptions& options) {
  const Rays rays(origins, directions, tnear, tfar);
  const std::size_t m = rays.size();
  py::array result(py::dtype("bool"), std::vector<py::ssize_t>{py::ssize_t(m)});
  // numpy's bool is one byte holding 0 or 1, what the library writes.
  uint8_t* out = static_cast<uint8_t*>(result.mutable_data());

  const ChunkFailure failure = scene.read([&](const Scene* s) -> ChunkFailure {
    if (s == nullptr) return {SceneHandle::released_status()};
    if (m == 0) return {check_empty(*s, options, false)};
    return trace_in_chunks<Scratch>(m, options.threads, [&](Scratch& scratch, std::size_t b, std::size_t e) {
      return raypack::occluded(*s, options.isa, options.method, options.accel, e - b,
                               scratch.stream(rays, b, e), out + b);
    });
  });
  if (!failure.status.ok()) throw_chunk_failure(failure);
  return result;
}

}  // namespace raypack::python
