#pragma once
// A ProgressObserver that draws a progress bar on stderr (only when stderr is a terminal;
// otherwise one line per 10%), so that long CLI commands show where they are.
#include <chrono>
#include <string>

#include "core/numerics/progress.h"

namespace motionlab::cli {

class ProgressBar : public CancellableObserver {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar() override;
  void progress(double fraction, const std::string& message) override;
  void finish();

 private:
  std::string label_;
  bool terminal_;
  int lastTenth_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace motionlab::cli
