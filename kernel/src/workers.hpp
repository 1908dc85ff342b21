// Worker threads kept between calls: a render or a build hands its work to
// them instead of starting threads every time.
//
// Starting and joining a thread costs a noticeable part of a short frame,
// so the threads live as long as the process.
#pragma once

#include <functional>

namespace raypack::detail {

/// Calls work(w) for w in [0, n) at the same time, n <= threads (and at most
/// max_workers()): the caller
/// runs worker 0, the pool's threads the others. Workers that have not
/// started by the time worker 0 returns are not waited for (work handed out
/// through a shared counter is done by those that came). Returns once every
/// call that started has returned. `work` must not throw.
///
/// Safe from any thread: a second caller while the pool is busy, or a call
/// made from inside a job, gets threads of its own. After fork() the child
/// makes a new pool (the parent's threads do not exist there).
void run_workers(unsigned threads, const std::function<void(unsigned)>& work);

/// The most workers a call gets: four a core (more only adds switching), at
/// most 1024.
unsigned max_workers();

}  // namespace raypack::detail
