#pragma once
// A small fork-join helper for the GP core's data-parallel sums. Work is split into a fixed
// number of tasks chosen by the caller (never by the thread count), and each task writes its
// own output, so results are bitwise the same whatever the number of threads.
#include <functional>

namespace motionlab {

// Threads the core may use: MOTIONLAB_THREADS when set to a positive integer, else the
// hardware concurrency (at least 1).
int coreThreadCount();

// Runs task(0) .. task(count - 1) on up to `threads` threads (0: coreThreadCount()), the
// calling thread among them, and returns when all are done. The first exception a task
// throws is rethrown here (after every started task has finished).
void parallelFor(int count, const std::function<void(int)>& task, int threads = 0);

// Process-wide allocator setting for programs that run the GP core (call once, first thing in
// main): keep freed heap memory for reuse instead of returning it to the system and taking
// it back, page fault by page fault, on the next bound evaluation (the temporal prior alone
// frees ~16 MB of S blocks per evaluation on CMU-35). Measured: VGPDS bound + gradient
// 0.091-0.115 s -> 0.080 s on two threads. glibc only; elsewhere it does nothing.
void keepFreedMemoryForReuse();

}  // namespace motionlab
