// A ray stream cut into contiguous chunks traced on several threads.
//
// The C++ stream calls take no thread count yet; until the library has a
// threaded stream call, this is the one place the binding spreads a stream
// over cores. Every ray's result depends on that ray alone, so the output is
// the same bits for any thread count and any chunk order.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

#include <raypack/raypack.hpp>

namespace raypack::python {

/// Rays per chunk: the SoA scratch of one chunk (eleven floats a ray) stays
/// in a core's L2 cache, and a stream still splits into many chunks.
inline constexpr std::size_t kChunkRays = 4096;

/// threads 0: every core.
inline unsigned thread_count(unsigned threads) {
  if (threads != 0) return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : cores;
}

/// The failure of the lowest failing chunk, and that chunk's first ray.
struct ChunkFailure {
  Status status;
  std::size_t begin = 0;
};

/// Runs trace(scratch, begin, end) -> Status over [0, count) in chunks of at
/// most kChunkRays, on `threads` threads (0: every core; the calling thread
/// is one of them), each thread with a Scratch of its own. Chunks are handed
/// out in increasing order; after a failure no later chunk starts, so the
/// failure reported is the first in the stream whatever the thread count.
template <class Scratch, class Trace>
ChunkFailure trace_in_chunks(std::size_t count, unsigned threads, const Trace& trace) {
  const std::size_t chunks = (count + kChunkRays - 1) / kChunkRays;
  const unsigned workers = unsigned(std::min<std::size_t>(thread_count(threads), std::max<std::size_t>(chunks, 1)));
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> first_failed{chunks};
  std::mutex failure_lock;
  ChunkFailure failure;

  auto fail = [&](std::size_t chunk, Status status) {
    std::lock_guard<std::mutex> lock(failure_lock);
    if (chunk < first_failed.load()) {
      failure.status = std::move(status);
      failure.begin = chunk * kChunkRays;
      first_failed.store(chunk);
    }
  };
  auto work = [&] {
    try {
      Scratch scratch;
      for (std::size_t c = next++; c < chunks && c < first_failed.load(); c = next++) {
        const std::size_t begin = c * kChunkRays;
        Status s = trace(scratch, begin, std::min(count, begin + kChunkRays));
        if (!s.ok()) fail(c, std::move(s));
      }
    } catch (const std::bad_alloc&) {
      fail(0, {StatusCode::OutOfMemory, "out of memory for the ray chunks' scratch"});
    }
  };

  std::vector<std::thread> helpers;
  try {
    for (unsigned w = 1; w < workers; ++w) helpers.emplace_back(work);
  } catch (const std::system_error&) {
    // Fewer threads than asked: the ones started and the caller do the work.
  }
  work();
  for (std::thread& t : helpers) t.join();
  return failure;
}

}  // namespace raypack::python
