// A ray stream cut into contiguous chunks traced on several threads.
//
// numpy gives rays as (M, 3) rows; the library takes SoA columns. Each
// worker gathers one chunk into SoA scratch of its own and traces it with
// the library's one-thread call, so the gather runs on every core and no
// copy of the whole stream is made (the library's threaded call would need
// the whole stream as columns first). The workers are the library's pool,
// which renders and the C++ stream calls use too. Every ray's result
// depends on that ray alone, so the output is the same bits for any thread
// count and any chunk order.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <new>
#include <thread>

#include <raypack/raypack.hpp>

#include "workers.hpp"  // the library's worker pool and home shares (kernel/src)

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
/// most kChunkRays, on `threads` of the library's pool workers (0: every
/// core; the calling thread is one of them), each with a Scratch of its own.
/// Chunks are handed out in the library's home shares (detail::Shares), so
/// a core traces mostly the same chunks call after call and finds their
/// output lines in its own cache. After a failure no chunk above it starts,
/// and every chunk below it still runs, so the failure reported is the
/// first in the stream whatever the thread count.
template <class Scratch, class Trace>
ChunkFailure trace_in_chunks(std::size_t count, unsigned threads, const Trace& trace) {
  const std::size_t chunks = (count + kChunkRays - 1) / kChunkRays;
  const unsigned workers = unsigned(std::min<std::size_t>(
      {thread_count(threads), std::max<std::size_t>(chunks, 1), detail::max_workers()}));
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
  try {
    detail::Shares shares(chunks, workers);
    detail::run_workers(workers, [&](unsigned w) {
      try {
        Scratch scratch;
        shares.run(w, [&](uint64_t c) {
          if (c >= first_failed.load()) return;
          const std::size_t begin = std::size_t(c) * kChunkRays;
          Status s = trace(scratch, begin, std::min(count, begin + kChunkRays));
          if (!s.ok()) fail(std::size_t(c), std::move(s));
        });
      } catch (const std::bad_alloc&) {
        fail(0, {StatusCode::OutOfMemory, "out of memory for the ray chunks' scratch"});
      }
    });
  } catch (const std::bad_alloc&) {
    fail(0, {StatusCode::OutOfMemory, "out of memory for the ray chunks' shares"});
  }
  return failure;
}

}  // namespace raypack::python
