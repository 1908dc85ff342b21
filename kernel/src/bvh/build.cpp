// Binned-SAH build of the 8-wide sphere BVH: each node takes the child with the
// largest surface area and splits it until it has 8 children or every child
// would rather be a leaf (as Embree's BVH8 builders do). The root's subtrees
// are built on worker threads, each into its own arrays, and spliced in child
// order: exactly the serial depth-first layout, so the tree depends only on
// the spheres, never on the thread count. The SAH's own pieces (bounds, bins,
// areas, the exact split of small ranges) are in sah.hpp.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include <emmintrin.h>  // SSE2: part of the x86-64 baseline, no ISA flag needed

#include "../float_bits.hpp"
#include "bvh.hpp"
#include "sah.hpp"
#include "../workers.hpp"

namespace raypack::detail {
namespace {

using namespace sah;

/// Past this node depth splits are object medians, which bound the depth.
constexpr std::size_t kSahDepthLimit = 48;
/// Leaves this small are not split further just to fill a node's free slots.
constexpr uint32_t kSlotLeaf = 2;

/// With several threads, ranges of at least kBlockedRange spheres are bounded,
/// binned and partitioned in blocks of kBlock, on all of them. The bins are exact
/// (min, max, sums) and a partition's order never reaches the tree (see
/// emit_leaf), so the tree is the same on any number of threads. Smaller
/// ranges stay serial: below kBlockedRange the blocks' merge costs more than
/// the second thread saves.
constexpr uint32_t kBlock = 1u << 14;
constexpr uint32_t kBlockedRange = 4 * kBlock;

/// Calls fn(begin, end, worker) for the blocks of kBlock indices in [0, count)
/// on up to `threads` threads (the caller is worker 0). fn must not throw.
template <class Fn>
void for_each_block(std::size_t count, unsigned threads, Fn&& fn) {
  const std::size_t blocks = (count + kBlock - 1) / kBlock;
  std::atomic<std::size_t> next{0};
  auto work = [&](unsigned w) {
    for (std::size_t b; (b = next.fetch_add(1)) < blocks;)
      fn(uint32_t(b * kBlock), uint32_t(std::min(count, (b + 1) * kBlock)), w);
  };
  run_workers(unsigned(std::min<std::size_t>(threads, blocks)), work);
}

class Builder {
 public:
  /// `spheres` = {cx, cy, cz, radius}: only read to recognise exact duplicates.
  /// `scratch` (as many prims as `prims`; null unless blocked ranges can
  /// occur) is where blocked partitions scatter a range, at the range's own
  /// positions.
  Builder(BigVector<Prim>& prims, Bvh& bvh, const float* const* spheres, Prim* scratch, unsigned threads = 1)
      : prims_(prims), bvh_(bvh), spheres_(spheres), scratch_(scratch), threads_(threads) {}

  Range whole() const {
    Range r{0, uint32_t(prims_.size()), {}, {}};
    bounds(r);
    return r;
  }

  struct Child {
    Range range;
    Split split;
    bool leaf;
  };

  /// The root node (always a node, even over a single leaf) and the tree
  /// below it: the root's big ranges in blocks, then its subtrees, on the
  /// builder's threads.
  void build_root(const Range& range);

 private:
  /// Splits `first` into up to 8 children (the node's layout, nothing emitted).
  std::size_t plan_node(const Child& first, std::size_t depth, Child (&children)[kBvhWidth]);
  uint32_t build_node(const Child& first, std::size_t depth);
  static bool is_inner(const Child& c) { return !(c.leaf || c.range.size() <= kBvhMaxLeaf); }
  void write_node(uint32_t index, const Child (&children)[kBvhWidth], std::size_t count,
                  const uint32_t (&refs)[kBvhWidth]);
  /// Appends a subtree built into its own Bvh (node 0 its root), moving its
  /// node and leaf references by where it lands; returns its root's index.
  uint32_t splice(const Bvh& sub);

  /// A range's box and centroid box, from its spheres (in blocks on the
  /// builder's threads for a big range: min and max do not depend on order).
  void bounds(Range& r) const {
    Bounds b;
    if (r.size() < kBlockedRange || threads_ == 1) {
      for (uint32_t i = r.begin; i < r.end; ++i) b.grow(prims_[i].lo4(), prims_[i].hi4());
    } else {
      std::vector<Bounds> partial(threads_);
      for_each_block(r.size(), threads_, [&](uint32_t b0, uint32_t b1, unsigned w) {
        for (uint32_t i = r.begin + b0; i < r.begin + b1; ++i) partial[w].grow(prims_[i].lo4(), prims_[i].hi4());
      });
      for (const Bounds& p : partial) b.grow(p);
    }
    b.store(r);
  }

  Split find_split(const Range& r, std::size_t depth) const;
  void apply_split(const Range& r, const Split& s, Range& left, Range& right);
  /// Partitions a range in place, spheres where goes_left(prim) first; returns
  /// where the right side starts.
  template <class Left>
  uint32_t partition_in_place(const Range& r, const Left& goes_left);
  /// The same in blocks on the builder's threads, through the scratch.
  template <class Left>
  uint32_t partition_blocked(const Range& r, const Left& goes_left);
  Child make_child(const Range& range, std::size_t depth) {
    const Range r = drop_duplicates(range);
    Child c{r, find_split(r, depth), false};
    // SAH: a leaf costs one sphere test per sphere; a split costs a box test
    // plus its children weighted by the chance of entering them.
    c.leaf = r.size() == 1 || (r.size() <= kBvhMaxLeaf && double(r.size()) <= c.split.cost);
    return c;
  }
  /// A range of spheres that are all bit-for-bit the same sphere becomes the
  /// one with the lowest index: every ray meets them all at the same t and
  /// the lowest index wins that tie, so the others can never be reported
  /// (a sphere repeated a million times costs one sphere, not a million).
  Range drop_duplicates(const Range& r) {
    if (r.size() < 2) return r;
    for (int k = 0; k < 3; ++k)
      if (r.centroids.lo[k] != r.centroids.hi[k]) return r;
    const uint32_t first = prims_[r.begin].id;
    uint32_t lowest = r.begin;
    for (uint32_t i = r.begin; i < r.end; ++i) {
      const uint32_t id = prims_[i].id;
      for (int k = 0; k < 4; ++k)  // bits, not ==: -0 and +0 may round differently
        if (std::memcmp(&spheres_[k][id], &spheres_[k][first], sizeof(float)) != 0) return r;
      if (id < prims_[lowest].id) lowest = i;
    }
    std::swap(prims_[r.begin], prims_[lowest]);
    Range one{r.begin, r.begin + 1, {}, {}};
    bounds(one);
    return one;
  }
  /// Whether a child may still be split to fill a free slot of its node: a
  /// slot costs nothing (the 8 boxes are tested in one go), a sphere test does.
  static bool can_fill_free_slot(const Child& c) { return c.range.size() > 1 && (!c.leaf || c.range.size() > kSlotLeaf); }
  /// A leaf lists its spheres by scene index. Everything else in the tree
  /// depends only on which spheres each range holds, never on their order in
  /// it, so the partitions are free to reorder (and do, differently on one
  /// thread and on several).
  uint32_t emit_leaf(const Range& r) {
    auto& ids = bvh_.spheres.id;
    const uint32_t first = uint32_t(ids.size());
    for (uint32_t i = r.begin; i < r.end; ++i) {
      const int32_t id = int32_t(prims_[i].id);
      std::size_t j = ids.size();
      ids.push_back(id);
      for (; j > first && ids[j - 1] > id; --j) ids[j] = ids[j - 1];
      ids[j] = id;
    }
    return BvhRef::leaf(first, r.size());
  }

  BigVector<Prim>& prims_;
  Bvh& bvh_;
  const float* const* spheres_;
  Prim* scratch_;
  unsigned threads_;  ///< for blocked ranges: the root's builder has them all, subtrees' one
};

Split Builder::find_split(const Range& r, std::size_t depth) const {
  Split best;
  if (r.size() < 2) return best;
  if (depth > kSahDepthLimit) {
    // Object median on the widest centroid axis.
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (r.centroids.hi[k] - r.centroids.lo[k] > r.centroids.hi[axis] - r.centroids.lo[axis]) axis = k;
    return Split::median(axis, kTraversalCost + double(r.size()));
  }
  if (r.size() <= kExactSplit) return exact_split(prims_.data(), r);
  // Ranges under kBins spheres get one bin per sphere.
  const int nb = int(std::min<uint32_t>(kBins, r.size()));
  float scale[3];
  for (int k = 0; k < 3; ++k) {
    const float extent = r.centroids.hi[k] - r.centroids.lo[k];
    scale[k] = extent > 0.f ? float(nb) * (1.f - 1.f / 1024.f) / extent : 0.f;
  }
  Bins bins(nb, r.centroids.lo, scale);
  if (r.size() < kBlockedRange || threads_ == 1) {
    bins.add(&prims_[r.begin], &prims_[0] + r.end);
  } else {
    // Fixed blocks, each worker into its own bins, merged: min, max and sums
    // are exact, so the bins do not depend on which worker took which block.
    std::vector<Bins> partial;
    partial.reserve(threads_);
    for (unsigned w = 0; w < threads_; ++w) partial.emplace_back(nb, r.centroids.lo, scale);
    for_each_block(r.size(), threads_, [&](uint32_t b0, uint32_t b1, unsigned w) {
      partial[w].add(&prims_[r.begin + b0], &prims_[r.begin] + b1);
    });
    for (const Bins& p : partial) bins.merge(p);
  }
  // The sweeps run the three axes side by side, lane k axis k: cost[b] is the
  // float part of the cost of cutting before bin b, scanned axis by axis after.
  const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
  const __m128 ninf = _mm_sub_ps(_mm_setzero_ps(), inf);
  const auto& bin = bins.box;
  const AreaScale area(r.box);
  const float inv_area = 1.f / std::max(area.half_area(r.box), std::numeric_limits<float>::min());
  alignas(16) float right_cost[kBins][4], cost[kBins][4];
  alignas(16) uint32_t left_count[kBins][4];
  __m128 acc_lo[3] = {inf, inf, inf}, acc_hi[3] = {ninf, ninf, ninf};
  __m128i n = _mm_setzero_si128();
  for (int b = nb - 1; b > 0; --b) {
    for (int k = 0; k < 3; ++k) acc_lo[k] = _mm_min_ps(acc_lo[k], bin[k][b].lo), acc_hi[k] = _mm_max_ps(acc_hi[k], bin[k][b].hi);
    n = _mm_add_epi32(n, _mm_load_si128(reinterpret_cast<const __m128i*>(bins.count[b])));
    const __m128 empty = _mm_castsi128_ps(_mm_cmpeq_epi32(n, _mm_setzero_si128()));
    _mm_store_ps(right_cost[b], _mm_andnot_ps(empty, _mm_mul_ps(area.half_area3(acc_lo, acc_hi), _mm_cvtepi32_ps(n))));
  }
  for (int k = 0; k < 3; ++k) acc_lo[k] = inf, acc_hi[k] = ninf;
  n = _mm_setzero_si128();
  const __m128 inv = _mm_set1_ps(inv_area);
  for (int b = 1; b < nb; ++b) {
    for (int k = 0; k < 3; ++k) acc_lo[k] = _mm_min_ps(acc_lo[k], bin[k][b - 1].lo), acc_hi[k] = _mm_max_ps(acc_hi[k], bin[k][b - 1].hi);
    n = _mm_add_epi32(n, _mm_load_si128(reinterpret_cast<const __m128i*>(bins.count[b - 1])));
    _mm_store_si128(reinterpret_cast<__m128i*>(left_count[b]), n);
    const __m128 left = _mm_mul_ps(area.half_area3(acc_lo, acc_hi), _mm_cvtepi32_ps(n));
    _mm_store_ps(cost[b], _mm_mul_ps(_mm_add_ps(left, _mm_load_ps(right_cost[b])), inv));
  }
  int best_axis = -1, best_bin = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (scale[k] == 0.f) continue;
    for (int b = 1; b < nb; ++b) {
      if (left_count[b][k] == 0 || left_count[b][k] == r.size()) continue;
      const double c = kTraversalCost + double(cost[b][k]);
      if (c < best_cost) best_axis = k, best_bin = b, best_cost = c;
    }
  }
  if (best_axis >= 0) best = Split::binned(best_axis, best_bin, nb, best_cost);
  if (best.axis < 0) return Split::median(0, kTraversalCost + double(r.size()));  // all centroids equal
  return best;
}

template <class Left>
uint32_t Builder::partition_in_place(const Range& r, const Left& goes_left) {
  // Branchless Lomuto: the sides fall at random, so a branch here would
  // mispredict half the time.
  uint32_t l = r.begin;
  for (uint32_t i = r.begin; i < r.end; ++i) {
    const Prim p = prims_[i];
    prims_[i] = prims_[l];
    prims_[l] = p;
    l += uint32_t(goes_left(p));
  }
  return l;
}

template <class Left>
uint32_t Builder::partition_blocked(const Range& r, const Left& goes_left) {
  // Stable: count each block's left spheres, then every block scatters its
  // spheres into the scratch at their places, and the range is copied back.
  std::vector<uint32_t> offset((r.size() + kBlock - 1) / kBlock + 1, 0);
  for_each_block(r.size(), threads_, [&](uint32_t b0, uint32_t b1, unsigned) {
    uint32_t n = 0;
    for (uint32_t i = r.begin + b0; i < r.begin + b1; ++i) n += uint32_t(goes_left(prims_[i]));
    offset[b0 / kBlock + 1] = n;
  });
  for (std::size_t b = 1; b < offset.size(); ++b) offset[b] += offset[b - 1];
  const uint32_t mid = r.begin + offset.back();
  for_each_block(r.size(), threads_, [&](uint32_t b0, uint32_t b1, unsigned) {
    uint32_t l = r.begin + offset[b0 / kBlock], g = mid + (b0 - offset[b0 / kBlock]);
    for (uint32_t i = r.begin + b0; i < r.begin + b1; ++i) {
      const Prim& p = prims_[i];
      if (goes_left(p)) scratch_[l++] = p; else scratch_[g++] = p;
    }
  });
  for_each_block(r.size(), threads_, [&](uint32_t b0, uint32_t b1, unsigned) {
    std::copy(scratch_ + r.begin + b0, scratch_ + r.begin + b1, prims_.begin() + r.begin + b0);
  });
  return mid;
}

void Builder::apply_split(const Range& r, const Split& s, Range& left, Range& right) {
  const int k = s.axis;
  uint32_t mid;
  if (s.kind == SplitKind::Median) {
    // Median by centroid (ties broken by scene index, so the order is fixed).
    mid = r.begin + r.size() / 2;
    std::nth_element(prims_.begin() + r.begin, prims_.begin() + mid, prims_.begin() + r.end,
                     [k](const Prim& a, const Prim& b) {
                       const float ca = a.centroid2(k), cb = b.centroid2(k);
                       return ca < cb || (ca == cb && a.id < b.id);
                     });
  } else if (s.kind == SplitKind::Sorted) {
    // The exact split of a small range: its first s.bin spheres in centroid order.
    uint32_t order[kExactSplit];
    sort_small(prims_.data(), r, k, order);
    Prim sorted[kExactSplit];
    for (uint32_t i = 0; i < r.size(); ++i) sorted[i] = prims_[r.begin + order[i]];
    std::copy(sorted, sorted + r.size(), prims_.begin() + r.begin);
    mid = r.begin + uint32_t(s.bin);
  } else {
    // By bin, computed as find_split bins.
    const float lo = r.centroids.lo[k];
    const float scale = float(s.bins) * (1.f - 1.f / 1024.f) / (r.centroids.hi[k] - lo);
    const float top = float(s.bins - 1);
    auto goes_left = [&](const Prim& p) {
      float v = (p.centroid2(k) - lo) * scale;  // clamped as the SSE binning clamps
      v = v > 0.f ? v : 0.f;
      v = v < top ? v : top;
      return int(v) < s.bin;
    };
    mid = r.size() >= kBlockedRange && threads_ > 1 ? partition_blocked(r, goes_left) : partition_in_place(r, goes_left);
  }
  left = Range{r.begin, mid, {}, {}};
  right = Range{mid, r.end, {}, {}};
  bounds(left);
  bounds(right);
}

std::size_t Builder::plan_node(const Child& first, std::size_t depth, Child (&children)[kBvhWidth]) {
  std::size_t count = 1;
  children[0] = first;
  while (count < kBvhWidth) {
    // Split the largest child that may still be split.
    std::size_t pick = kBvhWidth;
    double area = -1.0;
    for (std::size_t c = 0; c < count; ++c)
      if (can_fill_free_slot(children[c]) && children[c].range.box.half_area() > area)
        pick = c, area = children[c].range.box.half_area();
    if (pick == kBvhWidth) break;
    Range left, right;
    apply_split(children[pick].range, children[pick].split, left, right);
    children[pick] = make_child(left, depth + 1);
    children[count++] = make_child(right, depth + 1);
  }
  return count;
}

void Builder::write_node(uint32_t index, const Child (&children)[kBvhWidth], std::size_t count,
                         const uint32_t (&refs)[kBvhWidth]) {
  BvhNode& node = bvh_.nodes[index];  // after any recursion: the vector may have grown
  for (std::size_t c = 0; c < kBvhWidth; ++c) {
    const Box& b = children[c < count ? c : 0].range.box;
    node.lo_x[c] = b.lo[0], node.lo_y[c] = b.lo[1], node.lo_z[c] = b.lo[2];
    node.hi_x[c] = b.hi[0], node.hi_y[c] = b.hi[1], node.hi_z[c] = b.hi[2];
    node.child[c] = c < count ? refs[c] : refs[0];
  }
  node.count = uint32_t(count);
}

uint32_t Builder::build_node(const Child& first, std::size_t depth) {
  const uint32_t index = uint32_t(bvh_.nodes.size());
  bvh_.nodes.push_back(BvhNode{});  // zeroed, padding too: trees compare byte for byte
  bvh_.depth = std::max(bvh_.depth, depth + 1);
  Child children[kBvhWidth];
  const std::size_t count = plan_node(first, depth, children);
  uint32_t refs[kBvhWidth] = {};
  for (std::size_t c = 0; c < count; ++c)
    refs[c] = is_inner(children[c]) ? build_node(children[c], depth + 1) : emit_leaf(children[c].range);
  write_node(index, children, count, refs);
  return index;
}

uint32_t Builder::splice(const Bvh& sub) {
  const uint32_t node_base = uint32_t(bvh_.nodes.size());
  const uint32_t sphere_base = uint32_t(bvh_.spheres.id.size());
  for (BvhNode node : sub.nodes) {
    for (std::size_t c = 0; c < kBvhWidth; ++c) {
      const uint32_t ref = node.child[c];
      node.child[c] = BvhRef::is_leaf(ref) ? BvhRef::leaf(BvhRef::first(ref) + sphere_base, BvhRef::count(ref))
                                           : ref + node_base;
    }
    bvh_.nodes.push_back(node);
  }
  bvh_.spheres.id.insert(bvh_.spheres.id.end(), sub.spheres.id.begin(), sub.spheres.id.end());
  bvh_.depth = std::max(bvh_.depth, sub.depth);
  return node_base;
}

void Builder::build_root(const Range& range) {
  bvh_.nodes.push_back(BvhNode{});  // zeroed, padding too: trees compare byte for byte
  bvh_.depth = 1;
  Child children[kBvhWidth];
  const std::size_t count = plan_node(make_child(range, 0), 0, children);
  // Each inner child's subtree goes into its own Bvh; the children's prim
  // ranges are disjoint, so the builders never touch the same prims.
  Bvh subtrees[kBvhWidth];
  std::size_t jobs[kBvhWidth], job_count = 0;
  for (std::size_t c = 0; c < count; ++c)
    if (is_inner(children[c])) jobs[job_count++] = c;
  // Largest first, so the threads finish at about the same time (an
  // insertion sort of at most 8: std::sort trips g++ 12's -Warray-bounds here).
  for (std::size_t i = 1; i < job_count; ++i)
    for (std::size_t j = i; j > 0 && children[jobs[j]].range.size() > children[jobs[j - 1]].range.size(); --j)
      std::swap(jobs[j], jobs[j - 1]);
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < job_count;) {
      try {
        const std::size_t c = jobs[j];
        // Room for the subtree's nodes: n / 12 covers 8-wide nodes over
        // leaves of 2 to 4 spheres, with some to spare.
        subtrees[c].nodes.reserve(children[c].range.size() / 12 + 8);
        subtrees[c].spheres.id.reserve(children[c].range.size());
        Builder sub(prims_, subtrees[c], spheres_, scratch_);
        sub.build_node(children[c], 1);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  run_workers(unsigned(std::min<std::size_t>(threads_, job_count)), [&](unsigned) { work(); });
  if (failure) std::rethrow_exception(failure);
  // Splice in child order: leaves and subtrees land where the serial
  // depth-first build puts them.
  std::size_t nodes = bvh_.nodes.size(), spheres = bvh_.spheres.id.size();
  for (std::size_t c = 0; c < count; ++c)
    nodes += subtrees[c].nodes.size(), spheres += is_inner(children[c]) ? subtrees[c].spheres.id.size() : children[c].range.size();
  bvh_.nodes.reserve(nodes);
  bvh_.spheres.id.reserve(spheres + BvhLeafSpheres::kPad);
  uint32_t refs[kBvhWidth] = {};
  for (std::size_t c = 0; c < count; ++c) {
    if (is_inner(children[c])) {
      refs[c] = splice(subtrees[c]);
      subtrees[c] = Bvh{};  // give the memory back as soon as it is copied
    } else {
      refs[c] = emit_leaf(children[c].range);
    }
  }
  write_node(0, children, count, refs);
}

/// c - r and c + r rounded outward (one float step, enough after one
/// rounding to nearest): the box holds the exact sphere.
float down(float v) { return float_next_down(v); }
float up(float v) { return float_next_up(v); }

}  // namespace

std::unique_ptr<Bvh> build_bvh(std::size_t count, const float* cx, const float* cy, const float* cz,
                               const float* radius, const float* radius2, unsigned threads, const uint32_t* huge,
                               std::size_t huge_count) {
  auto bvh = std::make_unique<Bvh>();
  if (count == 0 || count > BvhRef::kFirstMask) return count == 0 ? std::move(bvh) : nullptr;
  if (huge_count >= count) huge_count = 0;  // the tree needs a sphere
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  // The tree holds every sphere but the huge ones (ascending scene indices).
  const std::size_t tree_count = count - huge_count;
  BigVector<uint32_t> tree_ids(huge_count != 0 ? tree_count : 0);
  for (std::size_t i = 0, h = 0, j = 0; huge_count != 0 && i < count; ++i) {
    if (h < huge_count && huge[h] == i) {
      ++h;
    } else {
      tree_ids[j++] = uint32_t(i);
    }
  }
  BigVector<Prim> prims(tree_count);
  const float* centre[3] = {cx, cy, cz};
  for_each_block(tree_count, threads, [&](uint32_t begin, uint32_t end, unsigned) {
    for (uint32_t j = begin; j < end; ++j) {
      const uint32_t i = huge_count != 0 ? tree_ids[j] : j;
      Prim& p = prims[j];
      for (int k = 0; k < 3; ++k) p.lo[k] = down(centre[k][i] - radius[i]), p.hi[k] = up(centre[k][i] + radius[i]);
      p.id = i;
      p.pad = 0.f;
    }
  });
  tree_ids = BigVector<uint32_t>{};
  const float* spheres[4] = {cx, cy, cz, radius};
  BigVector<Prim> scratch(count >= kBlockedRange && threads > 1 ? count : 0);
  Builder builder(prims, *bvh, spheres, scratch.data(), threads);
  const Range all = builder.whole();
  for (int k = 0; k < 3; ++k) bvh->root_lo[k] = all.box.lo[k], bvh->root_hi[k] = all.box.hi[k];
  {
    // The radius an eighth of the tree's spheres are below (huge.hpp's rank rule).
    BigVector<float> radii(tree_count);
    for (std::size_t j = 0; j < tree_count; ++j) radii[j] = radius[prims[j].id];
    const std::size_t rank = (tree_count - 1) / 8;
    std::nth_element(radii.begin(), radii.begin() + std::ptrdiff_t(rank), radii.end());
    bvh->local_margin_above = 0.5f * radii[rank];
  }
  builder.build_root(all);
  scratch = BigVector<Prim>{};
  // The leaf rows: each sphere's floats by its scene index, the huge spheres
  // after the tree's, then the padding (copies of the last sphere, never read
  // as hits: lanes past a leaf's count are masked).
  BvhLeafSpheres& leaves = bvh->spheres;
  bvh->tree_count = leaves.id.size();
  for (std::size_t h = 0; h < huge_count; ++h) leaves.id.push_back(int32_t(huge[h]));
  bvh->huge_count = huge_count;
  leaves.count = leaves.id.size();
  const std::size_t padded = leaves.count + BvhLeafSpheres::kPad;
  leaves.id.resize(padded, leaves.id.back());
  const float* source[5] = {cx, cy, cz, radius, radius2};
  FloatArray* rows[5] = {&leaves.cx, &leaves.cy, &leaves.cz, &leaves.radius, &leaves.radius2};
  for (FloatArray* row : rows) row->resize(padded);
  // One pass for all five rows, the loads of the sphere 16 places on
  // prefetched: the scene indices of a tree order are scattered, and the five
  // loads of a sphere miss the cache together.
  constexpr uint32_t kAhead = 16;
  for_each_block(padded, threads, [&](uint32_t begin, uint32_t end, unsigned) {
    for (uint32_t j = begin; j < end; ++j) {
      if (j + kAhead < end)
        for (int k = 0; k < 5; ++k) __builtin_prefetch(source[k] + leaves.id[j + kAhead]);
      const std::size_t i = std::size_t(leaves.id[j]);
      for (int k = 0; k < 5; ++k) (*rows[k])[j] = source[k][i];
    }
  });
  bvh->nodes.shrink_to_fit();
  return bvh;
}

}  // namespace raypack::detail
