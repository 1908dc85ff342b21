// How a ray stream is cut up for the worker threads: fixed-size chunks of
// consecutive rays, handed out one at a time in home shares (workers.hpp),
// so every ray is traced exactly once and its answer does not depend on
// which thread took its chunk.
#pragma once

#include <cstddef>
#include <functional>

namespace raypack::detail {

/// The most rays in one chunk: enough work (a millisecond or so) that
/// handing it out costs nothing in comparison, and enough scattered rays for
/// the BVH walk's lists to share nodes (bvh/stream_walk.hpp).
inline constexpr std::size_t kStreamChunkRays = 16384;

/// Rays in each chunk of a stream of `count` rays on `threads` workers: the
/// stream is cut into the fewest chunks of at most kStreamChunkRays that
/// the workers can share evenly (a multiple of `threads`), all of one size
/// but the last. Sizes are multiples of every packet width (1, 8, 16), so a
/// chunk's packets are the packets a one-thread call makes.
std::size_t stream_chunk_rays(std::size_t count, unsigned threads);

/// Threads a stream call of `count` rays uses when asked for `threads` (0:
/// all cores): at most one a chunk and at most the pool's max_workers().
unsigned stream_threads(std::size_t count, unsigned threads);

/// Calls trace(begin, end, worker) for consecutive chunks [begin, end) of
/// [0, count), on up to `threads` workers (the result of stream_threads);
/// worker is in [0, threads) and no two calls with the same worker overlap,
/// so per-worker scratch can be indexed by it. `trace` must not throw.
void for_stream_chunks(std::size_t count, unsigned threads,
                       const std::function<void(std::size_t, std::size_t, unsigned)>& trace);

}  // namespace raypack::detail
