// The one way posec runs work on several threads: -j resolved once, and a parallel loop that FK,
// the readers, the writers and batch all use, on one pool of threads that the whole process shares.
#pragma once

#include <cstddef>
#include <functional>

namespace posec {

// The threads a run may use: `requested`, or one per core for 0.
[[nodiscard]] unsigned resolve_threads(unsigned requested);

// Runs task(i) for every i in [0, count) on up to `threads` threads (0: one per core), the calling
// thread among them, each taking the next index as it finishes one; returns when all are done. The
// other threads are the process's shared pool's, which grows to the largest `threads` asked for:
// loops started on two threads at once share its workers, and one whose helpers are all busy
// runs on its caller alone. A task may call parallel_for itself. The first exception a task
// throws is rethrown here, after the others have finished.
void parallel_for(std::size_t count, unsigned threads, const std::function<void(std::size_t)>& task);

}  // namespace posec
