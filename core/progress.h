#pragma once
// How long core operations report progress and learn that they should stop. Any front end
// (the GUI's worker thread, the CLI's progress bar, a test) implements this.
#include <atomic>
#include <string>

namespace motionlab {

class ProgressObserver {
 public:
  virtual ~ProgressObserver() = default;
  // fraction in [0, 1], or negative when the total is unknown.
  virtual void progress(double fraction, const std::string& message) {
    (void)fraction;
    (void)message;
  }
  // Polled by long loops; when true they stop at the next safe point.
  virtual bool cancelRequested() const { return false; }
};

// A thread-safe cancellation flag usable from any thread.
class CancellableObserver : public ProgressObserver {
 public:
  void requestCancel() { cancelled_.store(true); }
  bool cancelRequested() const override { return cancelled_.load(); }

 private:
  std::atomic<bool> cancelled_{false};
};

}  // namespace motionlab
