// The worker pool: threads that wait between calls, one job at a time. On
// both sides of a job nobody sleeps on the critical path: a worker spins a
// while after every job or wake-up before it sleeps, and the caller spins
// while the last workers finish; a sleeping thread on an idle vCPU is woken
// by an interrupt through the hypervisor, which can cost a short frame more
// than a second thread saves.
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

/// How long a worker spins after a job, or after a wake-up that found none,
/// before it sleeps on the condition variable: frames rendered back to back
/// (an interactive view, a benchmark loop) come within it and find the
/// worker awake. Long beside a wake-up through the hypervisor, short beside
/// the CPU time a frame takes.
constexpr auto kSpin = std::chrono::milliseconds(2);

/// How long the caller spins for its workers' last runs before it sleeps:
/// longer than a run normally takes, so it sleeps only when a worker was
/// descheduled.
constexpr auto kCallerSpin = std::chrono::milliseconds(5);

/// Set on a thread while it runs a job's work, so a nested call never waits
/// on the pool it is part of (it starts threads of its own instead).
thread_local bool t_in_job = false;

/// How long a spin uses only pause instructions before it yields the CPU
/// between looks: long enough for a worker on its own core to see a new
/// job at once; after that, yielding lets a thread that waits for this CPU
/// (on a loaded machine, perhaps the very worker being waited for) run.
constexpr auto kPauseSpin = std::chrono::microseconds(50);

/// Spins until done() or `limit` has passed; true if done().
template <class Done>
bool spin_until(Done done, std::chrono::steady_clock::duration limit) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    for (int i = 0; i < 16; ++i) {
      if (done()) return true;
      _mm_pause();
    }
    const auto spent = std::chrono::steady_clock::now() - start;
    if (spent >= limit) return done();
    if (spent >= kPauseSpin) std::this_thread::yield();
  }
}

class Pool {
 public:
  explicit Pool(pid_t owner) : owner_(owner) {}
  pid_t owner() const { return owner_; }

  /// False if the pool is busy with another caller's job.
  bool run(unsigned threads, const std::function<void(unsigned)>& work) {
    std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    grow(threads - 1);
    bool sleepers;
    {
      const std::lock_guard<std::mutex> lock(m_);
      job_ = &work;
      slots_ = std::min(threads, started_ + 1);
      sleepers = sleeping_ != 0;
      generation_.fetch_add(1, std::memory_order_release);
    }
    // Spinning workers see the generation change; only sleeping ones need
    // the (system) call.
    if (sleepers) wake_.notify_all();
    work(0);
    {
      const std::lock_guard<std::mutex> lock(m_);
      slots_ = 0;  // no worker joins from now on
    }
    if (!spin_until([&] { return running_.load(std::memory_order_acquire) == 0; }, kCallerSpin)) {
      std::unique_lock<std::mutex> lock(m_);
      caller_waits_ = true;
      done_.wait(lock, [&] { return running_.load(std::memory_order_relaxed) == 0; });
      caller_waits_ = false;
    }
    const std::lock_guard<std::mutex> lock(m_);
    job_ = nullptr;
    return true;
  }

 private:
  void grow(unsigned wanted) {
    for (; started_ < wanted; ++started_) {
      try {
        // The thread counts jobs from now: it joins the one about to be
        // published even if it starts running only after that.
        const unsigned slot = started_ + 1;
        const uint64_t seen = generation_.load(std::memory_order_relaxed);
        std::thread([this, slot, seen] { loop(slot, seen); }).detach();  // the pool lives until the process ends
      } catch (const std::system_error&) {
        return;  // fewer threads: the job runs on those there are
      }
    }
  }

  /// A pool thread's life. It is always worker `slot` of the jobs it joins,
  /// so that a job's Shares give it the same part of the work every time.
  void loop(unsigned slot, uint64_t seen) {
    t_in_job = true;  // everything this thread runs is some job's work
    for (;;) {
      // Spin a little first: the next frame usually comes within it.
      spin_until([&] { return generation_.load(std::memory_order_acquire) != seen; }, kSpin);
      std::unique_lock<std::mutex> lock(m_);
      ++sleeping_;
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_relaxed) != seen; });
      --sleeping_;
      seen = generation_.load(std::memory_order_relaxed);
      if (job_ == nullptr || slot >= slots_) continue;
      running_.fetch_add(1, std::memory_order_relaxed);
      const std::function<void(unsigned)>* job = job_;
      lock.unlock();
      (*job)(slot);
      lock.lock();
      // The caller spins on running_ (release: the job's writes are seen) and
      // sleeps on done_ only once it has said so.
      if (running_.fetch_sub(1, std::memory_order_release) == 1 && caller_waits_) done_.notify_one();
    }
  }

  const pid_t owner_;
  std::mutex busy_;  ///< held by the caller whose job runs
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::atomic<uint64_t> generation_{0};
  std::atomic<unsigned> running_{0};  ///< workers inside the job (changed under m_)
  const std::function<void(unsigned)>* job_ = nullptr;
  unsigned slots_ = 0;  ///< workers [1, slots_) may join the job (0 once the caller's part is done)
  unsigned sleeping_ = 0;     ///< workers asleep on wake_
  bool caller_waits_ = false;  ///< the caller sleeps on done_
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

Shares::Shares(uint64_t count, unsigned workers, uint64_t most, ShareOrder order, const uint64_t* sizes)
    : ranges_(new Range[workers]), workers_(workers), most_(std::max<uint64_t>(1, most)), order_(order) {
  // Sizes are taken only when they add up to count exactly (none larger
  // than what is left, so the sum cannot wrap).
  uint64_t total = 0;
  for (unsigned s = 0; sizes != nullptr && s < workers; ++s) {
    if (sizes[s] > count - total) sizes = nullptr;
    else total += sizes[s];
  }
  if (total != count) sizes = nullptr;
  // Without sizes, shares differ by at most one item, the larger first.
  const uint64_t each = count / workers, extra = count % workers;
  uint64_t begin = 0;
  for (unsigned s = 0; s < workers; ++s) {
    const uint64_t end = begin + (sizes != nullptr ? sizes[s] : each + (s < extra ? 1 : 0));
    ranges_[s].span.store(begin | (end << 32), std::memory_order_relaxed);
    begin = end;
  }
}

bool Shares::take(unsigned s, bool front, uint64_t* first, uint64_t* end) {
  std::atomic<uint64_t>& span = ranges_[s].span;
  uint64_t v = span.load(std::memory_order_relaxed);
  for (;;) {
    const uint64_t a = v & 0xffffffffu, b = v >> 32;
    if (a >= b) return false;
    const uint64_t n = std::min(most_, std::max<uint64_t>(1, (b - a) / (2 * uint64_t(workers_))));
    const uint64_t rest = front ? v + n : v - (n << 32);
    if (span.compare_exchange_weak(v, rest, std::memory_order_relaxed)) {
      *first = front ? a : b - n;
      *end = front ? a + n : b;
      return true;
    }
  }
}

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
