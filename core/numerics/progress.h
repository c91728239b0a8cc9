#pragma once
// How long core operations report progress and learn that they should stop. Any front end
// (the GUI's worker thread, the CLI's progress bar, a test) implements this.
#include <atomic>
#include <cstddef>
#include <string>
#include <utility>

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

// Passes one stage's progress on as a part of a longer run: fractions f in [0, 1] become
// offset + span * f (negative ones, "unknown", pass through), messages get `prefix`, and
// cancellation is the outer observer's. A null outer observer makes it silent.
class ScaledProgress : public ProgressObserver {
 public:
  ScaledProgress(ProgressObserver* outer, double offset, double span, std::string prefix)
      : outer_(outer), offset_(offset), span_(span), prefix_(std::move(prefix)) {}
  void progress(double fraction, const std::string& message) override {
    if (outer_ != nullptr)
      outer_->progress(fraction < 0 ? fraction : offset_ + span_ * fraction, prefix_ + message);
  }
  bool cancelRequested() const override { return outer_ != nullptr && outer_->cancelRequested(); }

 private:
  ProgressObserver* outer_;
  double offset_, span_;
  std::string prefix_;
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
