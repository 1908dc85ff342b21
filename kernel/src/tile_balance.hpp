// Where the last frame's workers met: a scene remembers how many tiles each
// worker of its last render rendered, and the next render of the same shape
// starts its home shares (workers.hpp) there instead of at equal halves.
//
// A frame's cost is seldom even over the image (a sphere in one corner, sky
// elsewhere). With equal shares the worker whose half is cheap finishes it
// early and works into the other's from its far end, in ever smaller takes,
// and where the two meet moves from frame to frame with the timing, so the
// framebuffer lines around it change core. Shares sized by the last frame
// end where the workers met, so each finishes its own share at about the
// time the other does, in whole bands, and the same tiles stay with the same
// core frame after frame. Which worker renders a tile never changes its
// pixels (render.cpp), so this moves only time.
#pragma once

#include <cstdint>
#include <mutex>
#include <vector>

namespace raypack::detail {

class TileBalance {
 public:
  /// Home share sizes for a frame of `tile_count` tiles on `workers`
  /// workers, whose options give `key`: the tiles each worker rendered in
  /// the last frame, if it had the same tile count, workers and key and
  /// every worker rendered some; empty (equal shares) otherwise.
  std::vector<uint64_t> shares_for(uint64_t tile_count, unsigned workers, uint64_t key) const {
    const std::lock_guard<std::mutex> lock(m_);
    if (tile_count != tile_count_ || key != key_ || rendered_.size() != workers) return {};
    for (uint64_t n : rendered_)
      if (n == 0) return {};
    return rendered_;
  }

  /// What the last frame remembered: its tiles per worker, and its tile
  /// count in *tile_count.
  std::vector<uint64_t> last(uint64_t* tile_count) const {
    const std::lock_guard<std::mutex> lock(m_);
    *tile_count = tile_count_;
    return rendered_;
  }

  /// What a frame's workers rendered (rendered[w]: worker w's tiles, adding
  /// up to tile_count).
  void remember(uint64_t tile_count, uint64_t key, const std::vector<uint64_t>& rendered) {
    const std::lock_guard<std::mutex> lock(m_);
    tile_count_ = tile_count, key_ = key;
    rendered_ = rendered;
  }

 private:
  mutable std::mutex m_;  ///< renders of one scene may run on many threads at once
  uint64_t tile_count_ = 0, key_ = 0;
  std::vector<uint64_t> rendered_;
};

}  // namespace raypack::detail
