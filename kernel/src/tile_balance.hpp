// Where the last frame's workers met: a scene remembers how many tiles each
// worker of its last renders rendered, and the next render of the same shape
// starts its home shares (workers.hpp) there instead of at equal shares.
//
// A frame's cost is seldom even over the image (a sphere in one corner, sky
// elsewhere). With equal shares a worker whose share is cheap finishes it
// early and works on into its partner's share from the boundary, in takes
// that shrink as that share runs out, and where the two meet moves with the
// timing from frame to frame. Shares sized by the last frame end where the
// workers met, so each finishes its own at about the time its partner does,
// mostly in band-long takes, and where they meet moves little from frame to
// frame. Which worker renders a tile never changes its pixels (render.cpp),
// so this moves only time.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

#include "raypack/raypack.hpp"

namespace raypack::detail {

/// What a frame's home shares depend on besides its tile count and
/// workers: the options that move work around the image (the camera does
/// not; a moving view changes little from one frame to the next, and the
/// help at a frame's end makes up the rest), and the profile's cut.
inline uint64_t tile_balance_key(Isa isa, Accel accel, Method method, Shading shading, bool shadows, int cut,
                                 uint32_t tiles_x) {
  // Each field below 16 (cut below 256), tiles_x below 2^26: no two
  // shapes share a key.
  return uint64_t(isa) | uint64_t(accel) << 4 | uint64_t(method) << 8 | uint64_t(shading) << 12 |
         uint64_t(shadows) << 16 | uint64_t(uint8_t(cut)) << 20 | uint64_t(tiles_x) << 28;
}

class TileBalance {
 public:
  /// Home share sizes for a frame of `tile_count` tiles on `workers`
  /// workers with options `key`: the tiles each worker rendered in the last
  /// such frame, if every worker rendered some; empty (equal shares)
  /// otherwise, or while another render holds the memory (renders never
  /// wait on each other, and a child forked while a thread held it still
  /// renders).
  std::vector<uint64_t> shares_for(uint64_t tile_count, unsigned workers, uint64_t key) const {
    const std::unique_lock<std::mutex> lock(m_, std::try_to_lock);
    if (!lock.owns_lock()) return {};
    const Entry* e = find(entries_, tile_count, key);
    if (e == nullptr || e->rendered.size() != workers) return {};
    for (uint64_t n : e->rendered)
      if (n == 0) return {};
    try {
      return e->rendered;
    } catch (const std::bad_alloc&) {
      return {};
    }
  }

  /// What a frame's workers rendered (rendered[w]: worker w's tiles, adding
  /// up to tile_count), in place of the oldest shape remembered. Not
  /// remembered while another render holds the memory or when memory runs out.
  void remember(uint64_t tile_count, uint64_t key, const std::vector<uint64_t>& rendered) {
    const std::unique_lock<std::mutex> lock(m_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    Entry* const known = find(entries_, tile_count, key);
    Entry* const slot = known != nullptr ? known : &entries_[next_];
    try {
      slot->rendered = rendered;  // first: if the copy throws, the entry keeps its old shape
    } catch (const std::bad_alloc&) {
      return;
    }
    if (known == nullptr) next_ = (next_ + 1) % entries_.size();
    slot->tile_count = tile_count, slot->key = key;
  }

  /// The last frame of this tile count and key remembered (for tests).
  std::vector<uint64_t> last(uint64_t tile_count, uint64_t key) const {
    const std::lock_guard<std::mutex> lock(m_);
    const Entry* e = find(entries_, tile_count, key);
    return e != nullptr ? e->rendered : std::vector<uint64_t>{};
  }

 private:
  struct Entry {
    uint64_t tile_count = 0, key = 0;
    std::vector<uint64_t> rendered;
  };
  /// The entry of this shape in `entries` (entries_, const or not), or null (m_ held).
  template <class Entries>
  static auto find(Entries& entries, uint64_t tile_count, uint64_t key) -> decltype(&entries[0]) {
    for (auto& e : entries)
      if (e.tile_count == tile_count && e.key == key) return &e;
    return nullptr;
  }
  mutable std::mutex m_;
  /// Shapes remembered at once: the profile renders its stages' cuts in
  /// turn, one shape each.
  std::array<Entry, 12> entries_;
  std::size_t next_ = 0;  ///< the entry a new shape replaces
};

}  // namespace raypack::detail
