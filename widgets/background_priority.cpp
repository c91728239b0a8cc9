// Lowers a background thread's scheduling priority while it lives (see background_priority.h).
#include "widgets/background_priority.h"

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#endif

namespace motionlab {

#ifdef __linux__

namespace {

// On Linux the nice value belongs to each thread: PRIO_PROCESS with a thread id.
id_t currentThread() { return static_cast<id_t>(syscall(SYS_gettid)); }

}  // namespace

BackgroundPriority::BackgroundPriority() {
  errno = 0;
  const int now = getpriority(PRIO_PROCESS, currentThread());
  if (now == -1 && errno != 0) return;
  previous_ = now;
  changed_ = setpriority(PRIO_PROCESS, currentThread(), now + kNiceIncrement) == 0;
}

BackgroundPriority::~BackgroundPriority() {
  // Raising the priority back needs no privilege only up to the thread's original value
  // (RLIMIT_NICE); a failure leaves a pool thread a little nicer, which is harmless.
  if (changed_) (void)setpriority(PRIO_PROCESS, currentThread(), previous_);
}

#else

BackgroundPriority::BackgroundPriority() = default;
BackgroundPriority::~BackgroundPriority() = default;

#endif

}  // namespace motionlab
