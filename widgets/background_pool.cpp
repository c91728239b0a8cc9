// MotionLab's own background thread pool (see background_pool.h).
#include "widgets/background_pool.h"

#include <QThread>
#include <QThreadPool>
#include <algorithm>

namespace motionlab {

QThreadPool* backgroundPool() {
  // A function-local static, as Qt's own global pool: destroyed at exit, after waiting for
  // whatever still runs.
  static QThreadPool pool;
  static const bool configured = [] {
    pool.setObjectName(QStringLiteral("motionlabBackgroundPool"));
    pool.setMaxThreadCount(std::max(2, QThread::idealThreadCount()));
    return true;
  }();
  (void)configured;
  return &pool;
}

}  // namespace motionlab
