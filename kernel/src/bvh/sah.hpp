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
  /// is slow.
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
  /// Three boxes' half areas at once, lane k that of box k (lane 3 is 0): the
  /// extents transposed so each lane is one box. The same operations in the
  /// same order as half_area(lo, hi), so the same bits.
  __m128 half_area3(const __m128 (&lo)[3], const __m128 (&hi)[3]) const {
    __m128 d[3];
    for (int k = 0; k < 3; ++k)
      d[k] = _mm_max_ps(floor_, _mm_mul_ps(_mm_sub_ps(_mm_mul_ps(hi[k], half_), _mm_mul_ps(lo[k], half_)), inv_));
    const __m128 zero = _mm_setzero_ps();
    const __m128 t0 = _mm_unpacklo_ps(d[0], d[1]), t1 = _mm_unpacklo_ps(d[2], zero);  // x0 x1 y0 y1, x2 0 y2 0
    const __m128 t2 = _mm_unpackhi_ps(d[0], d[1]), t3 = _mm_unpackhi_ps(d[2], zero);  // z0 z1 . ., z2 0 . .
    const __m128 dx = _mm_movelh_ps(t0, t1), dy = _mm_movehl_ps(t1, t0), dz = _mm_movelh_ps(t2, t3);
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dy), _mm_mul_ps(dy, dz)), _mm_mul_ps(dz, dx));
  }

 private:
  __m128 half_, inv_, floor_;
};

/// Bounds being grown: the box and the box of doubled centroids, as SSE rows.
struct Bounds {
  __m128 lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
  __m128 hi = _mm_sub_ps(_mm_setzero_ps(), _mm_set1_ps(std::numeric_limits<float>::infinity()));
  __m128 clo = lo, chi = hi;
  void grow(__m128 plo, __m128 phi) {
    const __m128 c = _mm_add_ps(plo, phi);  // the sum centroid2() makes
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

/// A box being grown, as SSE rows (x, y, z, unused); no initial value.
struct Box4 {
  __m128 lo, hi;
  void clear() {
    lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
    hi = _mm_sub_ps(_mm_setzero_ps(), lo);
  }
  void grow(__m128 plo, __m128 phi) { lo = _mm_min_ps(lo, plo), hi = _mm_max_ps(hi, phi); }
  void grow(const Box4& o) { grow(o.lo, o.hi); }
};

/// Bins of one range on each axis: the box of the spheres in each bin and
/// how many there are. Filling them is the hot loop of the build. The sides
/// of the split chosen get their bounds from a pass over their spheres
/// (Builder::bounds): bins that also kept centroid boxes cost more than that.
struct Bins {
  Bins(int bins, const float (&centroid_lo)[3], const float (&scale)[3])
      : nb(bins),
        cmin(_mm_setr_ps(centroid_lo[0], centroid_lo[1], centroid_lo[2], 0.f)),
        cscale(_mm_setr_ps(scale[0], scale[1], scale[2], 0.f)),
        top(_mm_set1_ps(float(bins - 1))) {
    for (int b = 0; b < nb; ++b) {
      for (int k = 0; k < 3; ++k) box[k][b].clear();
      for (int k = 0; k < 4; ++k) count[b][k] = 0;
    }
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
        box[k][b[k]].grow(plo, phi);
        ++count[b[k]][k];
      }
    }
  }
  void merge(const Bins& o) {
    for (int k = 0; k < 3; ++k)
      for (int b = 0; b < nb; ++b) box[k][b].grow(o.box[k][b]), count[b][k] += o.count[b][k];
  }

  int nb;
  __m128 cmin, cscale, top;
  Box4 box[3][kBins];  ///< bins [0, nb) are set
  alignas(16) uint32_t count[kBins][4];  ///< [bin][axis]: one row of counts per bin (lane 3 unused)
};

/// How a split divides a range's spheres on its axis.
enum class SplitKind {
  Binned,  ///< bins [0, bin) of the range's `bins` go left
  Sorted,  ///< the first `bin` spheres in centroid order go left (a small range's exact split)
  Median,  ///< half of the spheres by centroid (depth limit, or no cut of finite cost)
};

/// How a range splits. axis < 0: no split found.
struct Split {
  int axis = -1;
  SplitKind kind = SplitKind::Median;
  int bin = 0;
  double cost = std::numeric_limits<double>::infinity();  ///< relative to the range's area
  int bins = kBins;  ///< Binned: how many bins the range was cut into

  static Split binned(int axis, int bin, int bins, double cost) { return {axis, SplitKind::Binned, bin, cost, bins}; }
  static Split sorted(int axis, int count, double cost) { return {axis, SplitKind::Sorted, count, cost, 0}; }
  static Split median(int axis, double cost) { return {axis, SplitKind::Median, -1, cost, kBins}; }
};

/// Ranks up to 8 keys, ties by id: order[rank] = position. Each key's place
/// is the number of keys before it, counted 8 at a time in SSE: no
/// data-dependent branch (an insertion sort mispredicted about once a
/// sphere). Slots past n hold NaN keys, which nothing precedes.
inline void rank_small(const float (&key)[8], const int32_t (&id)[8], uint32_t n, uint32_t* order) {
  static constexpr auto kBitCount = [] {
    struct Table { uint8_t v[256]; } t{};
    for (int i = 0; i < 256; ++i) t.v[i] = uint8_t((i & 1) + (i >> 1 & 1) + (i >> 2 & 1) + (i >> 3 & 1) + (i >> 4 & 1) + (i >> 5 & 1) + (i >> 6 & 1) + (i >> 7 & 1));
    return t;
  }();
  const __m128 k0 = _mm_loadu_ps(key), k1 = _mm_loadu_ps(key + 4);
  const __m128i i0 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(id));
  const __m128i i1 = _mm_loadu_si128(reinterpret_cast<const __m128i*>(id + 4));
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

/// A small range's scene indices, 0 past its end (ids fit in int32: count <= BvhRef::kFirstMask).
inline void small_ids(const Prim* prims, const Range& r, int32_t (&id)[8]) {
  for (uint32_t i = 0; i < 8; ++i) id[i] = i < r.size() ? int32_t(prims[r.begin + i].id) : 0;
}

/// Orders a small range by doubled centroid on `axis`, ties by scene index:
/// order[rank] = position in the range.
inline void sort_small(const Prim* prims, const Range& r, int axis, uint32_t* order) {
  static_assert(kExactSplit == 8, "sort_small ranks 8 keys in two SSE rows");
  float key[8];
  int32_t id[8];
  for (uint32_t i = 0; i < 8; ++i)
    key[i] = i < r.size() ? prims[r.begin + i].centroid2(axis) : std::numeric_limits<float>::quiet_NaN();
  small_ids(prims, r, id);
  rank_small(key, id, r.size(), order);
}

/// The exact SAH split of a range of at most kExactSplit spheres: every cut
/// between them sorted by centroid, on each axis. The three axes' sweeps run
/// side by side (lane k axis k) and their costs are then scanned axis by
/// axis, cut by cut, so ties go as in a sweep of one axis after another.
inline Split exact_split(const Prim* prims, const Range& r) {
  const uint32_t n = r.size();
  const Prim* p = prims + r.begin;
  const AreaScale area(r.box);
  const float inv_area = 1.f / std::max(area.half_area(r.box), std::numeric_limits<float>::min());
  if (n == 2) {
    // One cut, the same whatever the axis (a + b is b + a in float): the
    // first axis on which the two centroids differ.
    // A NaN cost (an infinite box) is no split, as in the sweep's cost < best.
    for (int k = 0; k < 3; ++k)
      if (r.centroids.lo[k] != r.centroids.hi[k]) {
        const float a0 = area.half_area(p[0].lo4(), p[0].hi4()), a1 = area.half_area(p[1].lo4(), p[1].hi4());
        const double cost = kTraversalCost + double((a0 * 1.f + a1 * 1.f) * inv_area);
        if (cost < std::numeric_limits<double>::infinity()) return Split::sorted(k, 1, cost);
        break;
      }
    return Split::median(0, kTraversalCost + double(n));  // both centroids equal, or no finite cost
  }
  __m128 lo[kExactSplit], hi[kExactSplit];
  alignas(16) float c[kExactSplit][4];
  for (uint32_t i = 0; i < n; ++i) {
    lo[i] = p[i].lo4(), hi[i] = p[i].hi4();
    _mm_store_ps(c[i], _mm_add_ps(lo[i], hi[i]));  // the sums centroid2() makes
  }
  int32_t id[8];
  small_ids(prims, r, id);
  uint32_t order[3][kExactSplit];
  for (int k = 0; k < 3; ++k) {
    float key[8];
    for (uint32_t i = 0; i < 8; ++i) key[i] = i < n ? c[i][k] : std::numeric_limits<float>::quiet_NaN();
    rank_small(key, id, n, order[k]);
  }
  const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128 ninf = _mm_sub_ps(_mm_setzero_ps(), inf);
  alignas(16) float right_cost[kExactSplit][4], cost[kExactSplit][4];
  __m128 acc_lo[3] = {inf, inf, inf}, acc_hi[3] = {ninf, ninf, ninf};
  for (uint32_t i = n - 1; i > 0; --i) {
    for (int k = 0; k < 3; ++k)
      acc_lo[k] = _mm_min_ps(acc_lo[k], lo[order[k][i]]), acc_hi[k] = _mm_max_ps(acc_hi[k], hi[order[k][i]]);
    _mm_store_ps(right_cost[i], _mm_mul_ps(area.half_area3(acc_lo, acc_hi), _mm_set1_ps(float(n - i))));
  }
  for (int k = 0; k < 3; ++k) acc_lo[k] = inf, acc_hi[k] = ninf;
  const __m128 inv = _mm_set1_ps(inv_area);
  for (uint32_t i = 1; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      acc_lo[k] = _mm_min_ps(acc_lo[k], lo[order[k][i - 1]]), acc_hi[k] = _mm_max_ps(acc_hi[k], hi[order[k][i - 1]]);
    const __m128 left = _mm_mul_ps(area.half_area3(acc_lo, acc_hi), _mm_set1_ps(float(i)));
    _mm_store_ps(cost[i], _mm_mul_ps(_mm_add_ps(left, _mm_load_ps(right_cost[i])), inv));
  }
  int best_axis = -1;
  uint32_t best_cut = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (r.centroids.lo[k] == r.centroids.hi[k]) continue;
    for (uint32_t i = 1; i < n; ++i) {
      const double cut = kTraversalCost + double(cost[i][k]);
      if (cut < best_cost) best_axis = k, best_cut = i, best_cost = cut;
    }
  }
  if (best_axis < 0) return Split::median(0, kTraversalCost + double(n));  // all centroids equal
  return Split::sorted(best_axis, int(best_cut), best_cost);
}

}  // namespace raypack::detail::sah
