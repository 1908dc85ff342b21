// The worker pool: threads that wait between calls (spinning briefly first,
// so back-to-back frames find them awake), one job at a time.
#include "workers.hpp"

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

/// How long an idle worker spins before it sleeps on the condition variable.
constexpr auto kSpin = std::chrono::microseconds(200);
/// Threads the pool keeps at most (more are started per call, as before).
constexpr unsigned kMaxPoolThreads = 256;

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
      slots_ = std::min<unsigned>(threads, unsigned(threads_.size()) + 1);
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
    wanted = std::min(wanted, kMaxPoolThreads);
    while (threads_.size() < wanted) {
      try {
        threads_.emplace_back([this] { loop(); });
      } catch (const std::system_error&) {
        return;  // fewer threads: the job runs on those there are
      }
      threads_.back().detach();  // the pool lives until the process ends
    }
  }

  void loop() {
    uint64_t seen = generation_.load(std::memory_order_acquire);
    for (;;) {
      // Spin a little: the next frame usually comes within microseconds.
      const auto until = std::chrono::steady_clock::now() + kSpin;
      while (generation_.load(std::memory_order_acquire) == seen && std::chrono::steady_clock::now() < until)
        for (int i = 0; i < 64; ++i) _mm_pause();
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_relaxed) != seen; });
      seen = generation_.load(std::memory_order_relaxed);
      if (job_ == nullptr || next_slot_ >= slots_) continue;
      const unsigned w = next_slot_++;
      ++running_;
      const std::function<void(unsigned)>* job = job_;
      lock.unlock();
      (*job)(w);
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
  std::vector<std::thread> threads_;
};

std::mutex g_pool_mutex;
Pool* g_pool = nullptr;  ///< never freed: its threads may still be waiting at exit

Pool* pool() {
  const pid_t self = getpid();
  const std::lock_guard<std::mutex> lock(g_pool_mutex);
  // After fork() the parent's pool has no threads here: leave it, make another.
  if (g_pool == nullptr || g_pool->owner() != self) g_pool = new (std::nothrow) Pool(self);
  return g_pool;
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

void run_workers(unsigned threads, const std::function<void(unsigned)>& work) {
  if (threads <= 1) {
    work(0);
    return;
  }
  Pool* p = pool();
  if (p == nullptr || !p->run(threads, work)) run_own_threads(threads, work);
}

}  // namespace raypack::detail
