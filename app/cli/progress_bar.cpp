// The CLI progress bar on stderr (see progress_bar.h).
#include "progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace motionlab::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::progress(double fraction, const std::string& message) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (fraction < 0) fraction = 0;
  if (fraction > 1) fraction = 1;
  if (terminal_) {
    if (now - lastDraw_ < std::chrono::milliseconds(100) && fraction < 1) return;
    lastDraw_ = now;
    const int width = 30, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r%s [%s%s] %3d%% %6.1fs %s\033[K", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                 static_cast<int>(fraction * 100), elapsed, message.c_str());
    std::fflush(stderr);
  } else {
    const int tenth = static_cast<int>(fraction * 10);
    if (tenth == lastTenth_) return;
    lastTenth_ = tenth;
    std::fprintf(stderr, "%s: %3d%% after %.1fs %s\n", label_.c_str(), tenth * 10, elapsed,
                 message.c_str());
  }
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (terminal_) std::fprintf(stderr, "\n");
}

}  // namespace motionlab::cli
