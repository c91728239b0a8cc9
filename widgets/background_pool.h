#pragma once
// The thread pool MotionLab's own background jobs run on (QtConcurrent::run(backgroundPool(),
// ...)): training statistics, reconstructions, overlays, file loading, exports. Not Qt's global
// pool, because Qt 6.4's raster paint engine splits large fills and image scaling into tasks on
// QThreadPool::globalInstance() and waits for them on the GUI thread: with our long jobs
// holding the global pool's threads (two on a 2-core machine), a paint of one video panel
// waited 55-104 ms with 0.1 ms of CPU (measured under xvfb with strace: the GUI thread in a
// futex wait until a pool thread came free). Our jobs queue here instead; Qt's paint tasks
// find the global pool free.
class QThreadPool;

namespace motionlab {

// Created on first use, as many threads as QThread::idealThreadCount() (at least 2).
QThreadPool* backgroundPool();

}  // namespace motionlab
