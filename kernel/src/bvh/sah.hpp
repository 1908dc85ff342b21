// The binned SAH's pieces for the BVH build (build.cpp, its only user): the
// build's spheres, boxes and ranges, SSE bounds and bins, float surface
// areas and the split a range takes. Baseline code: SSE2 only.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include <emmintrin.h>  // SSE2: part of the x86-64 baseline, no ISA flag needed

namespace raypack::detail::sah {

constexpr int kBins = 16;
/// SAH cost of one box test relative to one sphere test. A node tests its 8
/// boxes in one go, so a child costs much less than a binary node would.
constexpr float kTraversalCost = 0.6f;
/// Ranges this small are split exactly (every cut between the spheres sorted
/// by centroid) rather than binned: cheaper than a bin sweep, and never worse.
constexpr uint32_t kExactSplit = 8;

/// A sphere during the build: its outward-rounded box and scene index.
struct Prim {
  float lo[3];
  uint32_t id;
  float hi[3];
  float pad;
  /// Twice the box centre (lo + hi): binning only needs an order.
  float centroid2(int axis) const { return lo[axis] + hi[axis]; }
  /// The corners as SSE rows (x, y, z, 0). Lane 3 of `lo` is cleared: the
  /// id's bits read as a float are a denormal, and arithmetic on denormals
  /// is slow (it made the whole build a third slower).
  __m128 lo4() const { return _mm_and_ps(_mm_loadu_ps(lo), _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0))); }
  __m128 hi4() const { return _mm_loadu_ps(hi); }
};

struct Box {
  float lo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                 std::numeric_limits<float>::infinity()};
  float hi[3] = {-std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity()};
  /// Half the surface area, in double: huge boxes must not overflow to inf.
  double half_area() const {
    const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
    return x * y + y * z + z * x;
  }
};

/// A range of prims with its box and the bounds of its centroids.
struct Range {
  uint32_t begin, end;
  Box box, centroids;
  uint32_t size() const { return end - begin; }
};

/// Half surface areas in float for the SAH sweeps, scaled by one factor per
/// range (only ratios of areas within a range matter): extents are halved
/// before they are scaled, so no box of finite floats overflows.
class AreaScale {
 public:
  explicit AreaScale(const Box& box) {
    float widest = 0.f;
    for (int k = 0; k < 3; ++k) widest = std::max(widest, box.hi[k] * 0.5f - box.lo[k] * 0.5f);
    const float inv = widest > 0.f ? 1.f / widest : 1.f;
    half_ = _mm_setr_ps(0.5f, 0.5f, 0.5f, 0.f);  // lane 3 (a prim's id bits) drops out
    inv_ = _mm_setr_ps(inv, inv, inv, 0.f);
    floor_ = _mm_setr_ps(0x1p-40f, 0x1p-40f, 0x1p-40f, 0.f);
  }
  /// Extents below 2^-40 of the widest count as 2^-40: in a range far longer
  /// than it is thick (spheres of radius 1e-18 along a line 1e30 long) the
  /// products would underflow to 0, every split would cost the same, and no
  /// leaf would hold more than one sphere. NaN (an infinite box) stays NaN.
  float half_area(__m128 lo, __m128 hi) const {
    const __m128 d = _mm_max_ps(floor_, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(hi, half_), _mm_mul_ps(lo, half_)), inv_));
    const __m128 p = _mm_mul_ps(d, _mm_shuffle_ps(d, d, _MM_SHUFFLE(3, 0, 2, 1)));  // xy, yz, zx, 0
    const __m128 s = _mm_add_ss(p, _mm_shuffle_ps(p, p, _MM_SHUFFLE(3, 3, 3, 1)));
    return _mm_cvtss_f32(_mm_add_ss(s, _mm_movehl_ps(p, p)));
  }
  float half_area(const Box& b) const {
    return half_area(_mm_setr_ps(b.lo[0], b.lo[1], b.lo[2], 0.f), _mm_setr_ps(b.hi[0], b.hi[1], b.hi[2], 0.f));
  }

 private:
  __m128 half_, inv_, floor_;
};

/// Bounds being grown: the box and the box of doubled centroids, as SSE rows.
struct Bounds {
  __m128 lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 hi = _mm_sub_ps(_mm_setzero_ps(), _mm_set1_ps(std::numeric_limits<float>::infinity()));
  __m128 clo = lo, chi = hi;
  void grow(__m128 plo, __m128 phi) { grow(plo, phi, _mm_add_ps(plo, phi)); }  // the sum centroid2() makes
  void grow(__m128 plo, __m128 phi, __m128 c) {
    lo = _mm_min_ps(lo, plo), hi = _mm_max_ps(hi, phi);
    clo = _mm_min_ps(clo, c), chi = _mm_max_ps(chi, c);
  }
  void grow(const Bounds& o) {
    lo = _mm_min_ps(lo, o.lo), hi = _mm_max_ps(hi, o.hi);
    clo = _mm_min_ps(clo, o.clo), chi = _mm_max_ps(chi, o.chi);
  }
  void store(Range& r) const {
    alignas(16) float v[4][4];
    _mm_store_ps(v[0], lo), _mm_store_ps(v[1], hi), _mm_store_ps(v[2], clo), _mm_store_ps(v[3], chi);
    for (int k = 0; k < 3; ++k) {
      r.box.lo[k] = v[0][k], r.box.hi[k] = v[1][k];
      r.centroids.lo[k] = v[2][k], r.centroids.hi[k] = v[3][k];
    }
  }
};

/// Bins of one range on each axis, as SSE boxes (x, y, z, unused): the box
/// of the spheres in each bin, the box of their doubled centroids (so a
/// split's two sides get their bounds from the bins, not from another pass)
/// and how many there are. Filling them is the hot loop of the build; a bin's
/// four boxes sit together, so each axis needs one address.
struct Bins {
  Bins(int bins, const float (&centroid_lo)[3], const float (&scale)[3])
      : nb(bins),
        cmin(_mm_setr_ps(centroid_lo[0], centroid_lo[1], centroid_lo[2], 0.f)),
        cscale(_mm_setr_ps(scale[0], scale[1], scale[2], 0.f)),
        top(_mm_set1_ps(float(bins - 1))) {
    for (int k = 0; k < 3; ++k)
      for (int b = 0; b < nb; ++b) count[k][b] = 0;
  }
  void add(const Prim* first, const Prim* last) {
    for (const Prim* p = first; p != last; ++p) {
      const __m128 plo = p->lo4(), phi = p->hi4();
      // Clamp in float before converting, exactly as apply_split() does: NaN
      // and negative go to bin 0, anything past the top (inf included) to nb - 1.
      const __m128 c = _mm_add_ps(plo, phi);  // the same sum centroid2() makes
      const __m128 v = _mm_mul_ps(_mm_sub_ps(c, cmin), cscale);
      const __m128i bin = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), top));
      alignas(16) int32_t b[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(b), bin);
      for (int k = 0; k < 3; ++k) {
        box[k][b[k]].grow(plo, phi, c);
        ++count[k][b[k]];
      }
    }
  }
  void merge(const Bins& o) {
    for (int k = 0; k < 3; ++k)
      for (int b = 0; b < nb; ++b) box[k][b].grow(o.box[k][b]), count[k][b] += o.count[k][b];
  }

  int nb;
  __m128 cmin, cscale, top;
  Bounds box[3][kBins];
  uint32_t count[3][kBins];
};

/// How a range splits: bins [0, bin) of `axis` go left, or with bins == 0 the
/// first `bin` spheres in centroid order; bin < 0 is an object median.
/// axis < 0: no split found.
struct Split {
  Split() = default;
  Split(int axis_, int bin_, double cost_, int bins_ = kBins) : axis(axis_), bin(bin_), cost(cost_), bins(bins_) {}
  int axis = -1;
  int bin = 0;
  double cost = std::numeric_limits<double>::infinity();  ///< relative to the range's area
  int bins = kBins;  ///< how many bins the range was cut into (0: sorted, exact)
  Bounds left, right;  ///< of the two sides, for a binned split (from its bins)
};

/// Orders a small range by doubled centroid on `axis`, ties by scene index:
/// order[rank] = position in the range.
inline void sort_small(const Prim* prims, const Range& r, int axis, uint32_t* order) {
  // Each sphere's place is the number of spheres before it, counted 8 at a
  // time in SSE: no data-dependent branch (an insertion sort mispredicted
  // about once a sphere). Unused slots hold NaN keys, which nothing precedes.
  static constexpr auto kBitCount = [] {
    struct Table { uint8_t v[256]; } t{};
    for (int i = 0; i < 256; ++i) t.v[i] = uint8_t((i & 1) + (i >> 1 & 1) + (i >> 2 & 1) + (i >> 3 & 1) + (i >> 4 & 1) + (i >> 5 & 1) + (i >> 6 & 1) + (i >> 7 & 1));
    return t;
  }();
  static_assert(kExactSplit == 8, "sort_small compares 8 keys in two SSE rows");
  const uint32_t n = r.size();
  alignas(16) float key[8];
  alignas(16) int32_t id[8];
  for (uint32_t i = 0; i < 8; ++i) {
    key[i] = i < n ? prims[r.begin + i].centroid2(axis) : std::numeric_limits<float>::quiet_NaN();
    id[i] = i < n ? int32_t(prims[r.begin + i].id) : 0;  // ids fit: count <= BvhRef::kFirstMask
  }
  const __m128 k0 = _mm_load_ps(key), k1 = _mm_load_ps(key + 4);
  const __m128i i0 = _mm_load_si128(reinterpret_cast<const __m128i*>(id));
  const __m128i i1 = _mm_load_si128(reinterpret_cast<const __m128i*>(id + 4));
  for (uint32_t i = 0; i < n; ++i) {
    const __m128 ki = _mm_set1_ps(key[i]);
    const __m128i ii = _mm_set1_epi32(id[i]);
    auto before = [&](__m128 kj, __m128i ij) {
      const __m128 tie = _mm_and_ps(_mm_cmpeq_ps(kj, ki), _mm_castsi128_ps(_mm_cmplt_epi32(ij, ii)));
      return _mm_movemask_ps(_mm_or_ps(_mm_cmplt_ps(kj, ki), tie));
    };
    order[kBitCount.v[before(k0, i0) | before(k1, i1) << 4]] = i;
  }
}

/// The exact SAH split of a range of at most kExactSplit spheres: every cut
/// between them sorted by centroid, on each axis.
inline Split exact_split(const Prim* prims, const Range& r) {
  const uint32_t n = r.size();
  const AreaScale area(r.box);
  const float inv_area = 1.f / std::max(area.half_area(r.box), std::numeric_limits<float>::min());
  Split best;
  for (int k = 0; k < 3; ++k) {
    if (r.centroids.lo[k] == r.centroids.hi[k]) continue;
    uint32_t order[kExactSplit];
    sort_small(prims, r, k, order);
    float right_cost[kExactSplit];
    Bounds right;
    for (uint32_t i = n - 1; i > 0; --i) {
      const Prim& p = prims[r.begin + order[i]];
      right.grow(p.lo4(), p.hi4());
      right_cost[i] = area.half_area(right.lo, right.hi) * float(n - i);
    }
    Bounds left;
    for (uint32_t i = 1; i < n; ++i) {
      const Prim& p = prims[r.begin + order[i - 1]];
      left.grow(p.lo4(), p.hi4());
      const double cost = kTraversalCost + double((area.half_area(left.lo, left.hi) * float(i) + right_cost[i]) * inv_area);
      if (cost < best.cost) best = Split{k, int(i), cost, 0};
    }
    // Two spheres split one way whatever the axis, at the same cost: the
    // other axes would find the same split (the commonest exact range).
    if (n == 2) break;
  }
  if (best.axis < 0) best = Split{0, -1, kTraversalCost + double(n)};  // all centroids equal
  return best;
}

}  // namespace raypack::detail::sah
