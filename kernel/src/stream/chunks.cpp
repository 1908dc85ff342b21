// The stream chunk driver: chunks handed to the pool's workers in home shares.
#include "chunks.hpp"

#include <algorithm>
#include <new>
#include <optional>
#include <thread>

#include "../workers.hpp"

namespace raypack::detail {

unsigned stream_threads(std::size_t count, unsigned threads) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t chunks = (count + kStreamChunkRays - 1) / kStreamChunkRays;
  return unsigned(std::max<std::size_t>(1, std::min<std::size_t>({threads, chunks, max_workers()})));
}

std::size_t stream_chunk_rays(std::size_t count, unsigned threads) {
  constexpr std::size_t kPacket = 16;  // every packet width divides it
  const std::size_t t = std::max(1u, threads);
  const std::size_t chunks = ((count + kStreamChunkRays - 1) / kStreamChunkRays + t - 1) / t * t;
  const std::size_t rays = ((count + chunks - 1) / chunks + kPacket - 1) / kPacket * kPacket;
  return std::clamp(rays, kPacket, kStreamChunkRays);
}

void for_stream_chunks(std::size_t count, unsigned threads,
                       const std::function<void(std::size_t, std::size_t, unsigned)>& trace) {
  const std::size_t size = stream_chunk_rays(count, threads);
  auto on_one_thread = [&] {
    for (std::size_t b = 0; b < count; b += size) trace(b, std::min(count, b + size), 0);
  };
  if (threads <= 1) return on_one_thread();
  // Home shares (workers.hpp): a caller that traces the same stream again
  // finds each chunk's rays and hits in the caches of the core that had them.
  std::optional<Shares> shares;
  try {
    shares.emplace((count + size - 1) / size, threads);
  } catch (const std::bad_alloc&) {
    return on_one_thread();  // no memory for the shares: the same answers, on this thread
  }
  run_workers(threads, [&](unsigned worker) {
    shares->run(worker, [&](uint64_t c) {
      const std::size_t b = std::size_t(c) * size;
      trace(b, std::min(count, b + size), worker);
    });
  });
}

}  // namespace raypack::detail
