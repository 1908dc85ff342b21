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

/// Items [0, count) handed to `workers` workers, each with a home share:
/// worker w takes the items of its own contiguous share from the front, then
/// helps with the others' shares from their back. Calls with the same count
/// and workers give a worker mostly the same items each time, so what it
/// writes (a band of the framebuffer, a chunk of hits) stays in its core's
/// caches instead of moving to the other core's every frame; every item is
/// still done when some worker never comes (run_workers).
class Shares {
 public:
  /// count < 2^32 (a render's runs, a stream's chunks); workers >= 1. Throws
  /// std::bad_alloc.
  Shares(uint64_t count, unsigned workers);
  /// Worker w's part: calls work(i) for each item it gets.
  template <class Work>
  void run(unsigned w, Work&& work) {
    for (uint64_t i; (i = take(w, true)) != kNone;) work(i);
    for (unsigned k = 1; k < workers_; ++k)
      for (uint64_t i; (i = take((w + k) % workers_, false)) != kNone;) work(i);
  }

 private:
  static constexpr uint64_t kNone = ~uint64_t(0);
  /// A share's items not yet taken, [front, back), packed in one word so that
  /// the owner and a helper never take the same item.
  struct alignas(64) Range {
    std::atomic<uint64_t> span{0};  ///< front in the low 32 bits, back in the high
  };
  /// The next item of share s from its front or its back; kNone when empty.
  uint64_t take(unsigned s, bool front);

  std::unique_ptr<Range[]> ranges_;
  unsigned workers_;
};

/// The most workers a call gets: four a core (more only adds switching), at
/// most 1024.
unsigned max_workers();

}  // namespace raypack::detail
