// The stream chunk driver: chunks taken from a shared counter by the pool's workers.
#include "chunks.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

#include "../workers.hpp"

namespace raypack::detail {

unsigned stream_threads(std::size_t count, unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunks = (count + kStreamChunkRays - 1) / kStreamChunkRays;
  return unsigned(std::max<std::size_t>(1, std::min<std::size_t>({threads, chunks, max_workers()})));
}

void for_stream_chunks(std::size_t count, unsigned threads,
                       const std::function<void(std::size_t, std::size_t, unsigned)>& trace) {
  if (threads <= 1) {
    for (std::size_t b = 0; b < count; b += kStreamChunkRays) trace(b, std::min(count, b + kStreamChunkRays), 0);
    return;
  }
  std::atomic<std::size_t> next{0};
  run_workers(threads, [&](unsigned worker) {
    for (std::size_t b = next.fetch_add(kStreamChunkRays, std::memory_order_relaxed); b < count;
         b = next.fetch_add(kStreamChunkRays, std::memory_order_relaxed))
      trace(b, std::min(count, b + kStreamChunkRays), worker);
  });
}

}  // namespace raypack::detail
