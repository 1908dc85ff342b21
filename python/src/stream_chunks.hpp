// A ray stream cut into contiguous chunks traced on several threads.
//
// numpy gives rays as (M, 3) rows; the library takes SoA columns. Each
// worker gathers one chunk into SoA scratch of its own and traces it with
// the library's one-thread call, so the gather runs on every core and no
// copy of the whole stream is made (the library's threaded call would need
// the whole stream as columns first). The chunks and their workers are the
// library's own (kernel/src/stream/chunks.hpp), as the C++ stream calls'.
// Every ray's result depends on that ray alone, so the output is the same
// bits for any thread count and any chunk order.
#pragma once

#include <atomic>
#include <cstddef>
#include <mutex>
#include <new>
#include <vector>

#include <raypack/raypack.hpp>

#include "stream/chunks.hpp"  // the library's chunk driver (kernel/src)

namespace raypack::python {

/// Rays per chunk, the library's: the SoA scratch of one chunk (thirteen
/// floats a ray) stays in a core's L2 cache.
inline constexpr std::size_t kChunkRays = detail::kStreamChunkRays;

/// The failure of the lowest failing chunk, and that chunk's first ray.
struct ChunkFailure {
  Status status;
  std::size_t begin = 0;
};

/// Runs trace(scratch, begin, end) -> Status over [0, count) in the library's
/// chunks (detail::for_stream_chunks: the worker pool, home shares, threads 0
/// for every core, the calling thread one of the workers), each worker with
/// a Scratch of its own. After a failure no chunk above it starts, and every
/// chunk below it still runs, so the failure reported is the first in the
/// stream whatever the thread count.
template <class Scratch, class Trace>
ChunkFailure trace_in_chunks(std::size_t count, unsigned threads, const Trace& trace) {
  const unsigned workers = detail::stream_threads(count, threads);
  std::atomic<std::size_t> first_failed{count};  // begin of the lowest failing chunk
  std::mutex failure_lock;
  ChunkFailure failure;

  auto fail = [&](std::size_t begin, Status status) {
    std::lock_guard<std::mutex> lock(failure_lock);
    if (begin < first_failed.load()) {
      failure.status = std::move(status);
      failure.begin = begin;
      first_failed.store(begin);
    }
  };
  std::vector<Scratch> scratch;
  try {
    scratch.resize(workers);
  } catch (const std::bad_alloc&) {
    return {{StatusCode::OutOfMemory, "out of memory for the ray chunks' scratch"}};
  }
  // The callback must not throw (for_stream_chunks).
  detail::for_stream_chunks(count, workers, [&](std::size_t begin, std::size_t end, unsigned w) {
    if (begin >= first_failed.load()) return;
    try {
      Status s = trace(scratch[w], begin, end);
      if (!s.ok()) fail(begin, std::move(s));
    } catch (const std::bad_alloc&) {
      fail(0, {StatusCode::OutOfMemory, "out of memory for the ray chunks' scratch"});
    }
  });
  return failure;
}

}  // namespace raypack::python
