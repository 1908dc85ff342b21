// Worker threads kept between calls: a render or a build hands its work to
// them instead of starting threads every time.
//
// Starting and joining a thread costs a noticeable part of a short frame,
// so the threads live as long as the process.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

namespace raypack::detail {

/// Calls work(w) for w in [0, n) at the same time, n <= threads (and at most
/// max_workers()): the caller
/// runs worker 0, the pool's threads the others. Workers that have not
/// started by the time worker 0 returns are not waited for (work handed out
/// in Shares is done by those that came). Returns once every
/// call that started has returned. `work` must not throw.
///
/// Safe from any thread: a second caller while the pool is busy, or a call
/// made from inside a job, gets threads of its own. After fork() the child
/// makes a new pool (the parent's threads do not exist there).
void run_workers(unsigned threads, const std::function<void(unsigned)>& work);

/// The order in which the workers of Shares take items (see there). Each
/// take's items are handed out in ascending order either way.
enum class ShareOrder {
  /// Every worker takes its own share from the front, then helps with the
  /// others' shares from their back.
  Forward,
  /// Workers go in pairs, 2k and 2k + 1, towards each other: 2k takes its
  /// own share from the front and then its partner's from the front, 2k + 1
  /// its own from the back and then its partner's from the back; then each
  /// helps the other shares from their back. The two meet at one point,
  /// wherever that falls, so what each writes stays one contiguous stretch.
  /// For a framebuffer written in tiles: where two cores' stretches touch,
  /// each core's prefetching reaches into the other's lines and the cores
  /// take them from each other (Forward cuts the image into three
  /// stretches, as the helper starts from its partner's back).
  Towards,
};

/// Items [0, count) handed to `workers` workers, each with a home share of
/// contiguous items, taken in `order`. Calls with the same count and
/// workers give a worker mostly the same items each time, so what it
/// writes (a band of the framebuffer, a chunk of hits) stays in its core's
/// caches instead of moving to the other core's every frame; every item is
/// still done when some worker never comes (run_workers).
///
/// A take hands out up to `most` items at once, but never more than a
/// 2 x workers-th of what its share has left: whole runs (a band of tiles)
/// while there is plenty, then ever smaller pieces, so that near the end
/// no worker is still busy with a long run while the others have nothing
/// left to take.
class Shares {
 public:
  /// count < 2^32 (a render's tiles, a stream's chunks); workers >= 1; most
  /// is at least 1 (0 counts as 1). Shares differ by at most one item, or
  /// have the sizes sizes[0, workers) where those are given and add up to
  /// count. Throws std::bad_alloc.
  Shares(uint64_t count, unsigned workers, uint64_t most = 1, ShareOrder order = ShareOrder::Forward,
         const uint64_t* sizes = nullptr);
  /// Worker w's part: calls work(i) for each item it gets.
  template <class Work>
  void run(unsigned w, Work&& work) {
    const bool towards = order_ == ShareOrder::Towards;
    const bool front = !towards || w % 2 == 0;
    // Towards: the partner's share next, from the same end.
    const unsigned partner = towards && (w ^ 1u) < workers_ ? w ^ 1u : w;
    auto drain = [&](unsigned s, bool from_front) {
      for (uint64_t first, end; take(s, from_front, &first, &end);)
        for (uint64_t i = first; i < end; ++i) work(i);
    };
    drain(w, front);
    if (partner != w) drain(partner, front);
    for (unsigned k = 1; k < workers_; ++k)
      if ((w + k) % workers_ != partner) drain((w + k) % workers_, false);
  }

 private:
  /// A share's items not yet taken, [front, back), packed in one word so that
  /// the owner and a helper never take the same item.
  struct alignas(64) Range {
    std::atomic<uint64_t> span{0};  ///< front in the low 32 bits, back in the high
  };
  /// The next items [*first, *end) of share s, from its front or its back;
  /// false when it is empty.
  bool take(unsigned s, bool front, uint64_t* first, uint64_t* end);

  std::unique_ptr<Range[]> ranges_;
  unsigned workers_;
  uint64_t most_;
  ShareOrder order_;
};

/// The most workers a call gets: four a core (more only adds switching), at
/// most 1024.
unsigned max_workers();

}  // namespace raypack::detail
