#pragma once
// Lowers the calling thread's scheduling priority for as long as the object lives (Linux:
// nice +10 for this thread only; elsewhere nothing). Training, AIS estimates and overlay
// decodings use it so that the GUI thread, the GL rasteriser threads (llvmpipe) and the X
// server win the CPU whenever they need it: on a 2-core machine a training thread at the
// same priority delays every repaint. The work still gets every cycle nobody else wants.

namespace motionlab {

class BackgroundPriority {
 public:
  BackgroundPriority();
  ~BackgroundPriority();
  BackgroundPriority(const BackgroundPriority&) = delete;
  BackgroundPriority& operator=(const BackgroundPriority&) = delete;

  static constexpr int kNiceIncrement = 10;

 private:
  int previous_ = 0;
  bool changed_ = false;
};

}  // namespace motionlab
