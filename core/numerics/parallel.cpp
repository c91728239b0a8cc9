// The fork-join helper for the GP core's data-parallel sums (see parallel.h).
#include "core/numerics/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace motionlab {

int coreThreadCount() {
  if (const char* text = std::getenv("MOTIONLAB_THREADS")) {
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (end != text && *end == '\0' && value > 0) return static_cast<int>(std::min(value, 256L));
  }
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware == 0 ? 1 : static_cast<int>(hardware);
}

void parallelFor(int count, const std::function<void(int)>& task, int threads) {
  if (count <= 0) return;
  const int workers = std::min(count, threads > 0 ? threads : coreThreadCount());
  if (workers <= 1) {
    for (int i = 0; i < count; ++i) task(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto work = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        task(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failureMutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  // Blocks up to 64 MB come from the heap (not fresh mappings), and up to 256 MB of free heap
  // top is kept rather than trimmed. Setting these turns off glibc's dynamic thresholds.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
#endif
}

}  // namespace motionlab
