// The worker pool: threads that wait between calls (spinning briefly first,
// so back-to-back frames find them awake), one job at a time.
#include "workers.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include <emmintrin.h>  // _mm_pause (SSE2: part of the x86-64 baseline)
#include <unistd.h>

namespace raypack::detail {
namespace {

/// How long a worker that has just run a job spins before it sleeps on the
/// condition variable (one woken without a job to take sleeps again at once).
constexpr auto kSpin = std::chrono::microseconds(200);

/// Set on a thread while it runs a job's work, so a nested call never waits
/// on the pool it is part of (it starts threads of its own instead).
thread_local bool t_in_job = false;

class Pool {
 public:
  explicit Pool(pid_t owner) : owner_(owner) {}
  pid_t owner() const { return owner_; }

  /// False if the pool is busy with another caller's job.
  bool run(unsigned threads, const std::function<void(unsigned)>& work) {
    std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    grow(threads - 1);
    {
      const std::lock_guard<std::mutex> lock(m_);
      job_ = &work;
      slots_ = std::min(threads, started_ + 1);
      next_slot_ = 1;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    work(0);
    std::unique_lock<std::mutex> lock(m_);
    slots_ = next_slot_;  // no worker joins from now on
    done_.wait(lock, [&] { return running_ == 0; });
    job_ = nullptr;
    return true;
  }

 private:
  void grow(unsigned wanted) {
    for (; started_ < wanted; ++started_) {
      try {
        std::thread([this] { loop(); }).detach();  // the pool lives until the process ends
      } catch (const std::system_error&) {
        return;  // fewer threads: the job runs on those there are
      }
    }
  }

  void loop() {
    t_in_job = true;  // everything this thread runs is some job's work
    uint64_t seen = generation_.load(std::memory_order_acquire);
    bool worked = false;
    for (;;) {
      // After a job, spin a little: the next frame usually comes within
      // microseconds. A thread that found no slot goes straight to sleep.
      if (worked) {
        const auto until = std::chrono::steady_clock::now() + kSpin;
        while (generation_.load(std::memory_order_acquire) == seen && std::chrono::steady_clock::now() < until)
          for (int i = 0; i < 64; ++i) _mm_pause();
      }
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_relaxed) != seen; });
      seen = generation_.load(std::memory_order_relaxed);
      worked = false;
      if (job_ == nullptr || next_slot_ >= slots_) continue;
      const unsigned w = next_slot_++;
      ++running_;
      const std::function<void(unsigned)>* job = job_;
      lock.unlock();
      (*job)(w);
      worked = true;
      lock.lock();
      if (--running_ == 0) done_.notify_one();
    }
  }

  const pid_t owner_;
  std::mutex busy_;  ///< held by the caller whose job runs
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::atomic<uint64_t> generation_{0};
  const std::function<void(unsigned)>* job_ = nullptr;
  unsigned slots_ = 0, next_slot_ = 0, running_ = 0;
  unsigned started_ = 0;  ///< threads started (only run() grows it, holding busy_)
};

/// Never freed: its threads may still be waiting at exit. Swapped in without
/// a lock, so a fork() at any moment leaves the child nothing held.
std::atomic<Pool*> g_pool{nullptr};

Pool* pool() {
  const pid_t self = getpid();
  Pool* p = g_pool.load(std::memory_order_acquire);
  if (p != nullptr && p->owner() == self) return p;
  // None yet, or after fork() the parent's, whose threads do not exist here:
  // leave it and install another (unless another caller just did).
  Pool* fresh = new (std::nothrow) Pool(self);
  if (fresh == nullptr) return nullptr;
  if (g_pool.compare_exchange_strong(p, fresh, std::memory_order_acq_rel)) return fresh;
  delete fresh;
  return p != nullptr && p->owner() == self ? p : nullptr;
}

/// Threads started for this call only: the pool is busy or could not be made.
void run_own_threads(unsigned threads, const std::function<void(unsigned)>& work) {
  std::vector<std::thread> own;
  try {
    own.reserve(threads - 1);
    for (unsigned w = 1; w < threads; ++w) own.emplace_back(work, w);
  } catch (const std::exception&) {
    // Fewer threads than asked (system_error, bad_alloc): the others share the work.
  }
  work(0);
  for (std::thread& t : own) t.join();
}

}  // namespace

unsigned max_workers() {
  static const unsigned cap = std::min(1024u, 4 * std::max(1u, std::thread::hardware_concurrency()));
  return cap;
}

void run_workers(unsigned threads, const std::function<void(unsigned)>& work) {
  threads = std::min(threads, max_workers());
  if (threads <= 1) {
    work(0);
    return;
  }
  if (t_in_job) {  // called from inside a job (nested): never wait on the pool
    run_own_threads(threads, work);
    return;
  }
  Pool* p = pool();
  if (p == nullptr) {
    run_own_threads(threads, work);
    return;
  }
  t_in_job = true;
  const bool ran = p->run(threads, work);
  t_in_job = false;
  if (!ran) run_own_threads(threads, work);
}

}  // namespace raypack::detail
