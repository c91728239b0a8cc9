#pragma once
// How long core operations report progress and learn that they should stop. Any front end
// (the GUI's worker thread, the CLI's progress bar, a test) implements this.
#include <atomic>
#include <cstddef>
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
  // Optimisers (optimizer.h) call this after every evaluation of their objective, on their own
  // thread: `evaluation` counts from 1 in each optimiser run; `best` (`size` values in the
  // optimiser's parameterisation, for GpLatentModel::fit the model's parameters()) is the best
  // point so far, `bestValue` the value minimised there, and `improved` whether this evaluation
  // found it. Lets a front end show a model while one fit() runs; blocking here holds the
  // optimiser where it is (a pause), and a cancel request is seen at the next evaluation.
  virtual void optimiserEvaluation(int evaluation, const double* best, std::size_t size,
                                   double bestValue, bool improved) const {
    (void)evaluation;
    (void)best;
    (void)size;
    (void)bestValue;
    (void)improved;
  }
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
