#pragma once

#include <cstddef>
#include <functional>

namespace tenon {

// Threads for a computation asked for `requested` (0: one per hardware core), at least 1.
int thread_count(int requested);

// Runs task(0), ..., task(count - 1) on up to `threads` threads (the calling one among them),
// each index once, in no fixed order. Work whose result must not depend on the thread count
// writes each index's result to its own place. The first exception a task throws is rethrown
// here once every thread has stopped; tasks not yet started are then skipped.
void run_parallel(std::size_t count, int threads, const std::function<void(std::size_t)>& task);

}  // namespace tenon
