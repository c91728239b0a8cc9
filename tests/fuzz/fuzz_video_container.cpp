// libFuzzer target: a fuzzed AVI container read by io/video.h, small and short: decoded by the
// helper process motionlab-video-decode (OpenCV's FFmpeg backend), then our handling of what
// the container header claims (counts, rates, frame sizes). Apart from fuzz_video because every
// input starts the helper twice (~1.3 inputs/s under ASan). A crash inside FFmpeg is now the
// helper's and a VideoError here; findings are crashes, sanitizer reports, hangs and memory
// blow-ups in this process.
#include <cstdio>

#include "fuzz_video_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  VideoReadOptions options;
  options.width = 8;  // at most 4 frames, resized small
  options.height = 8;
  options.firstFrame = 0;
  options.lastFrame = 3;
  const std::string path = fuzz::writeNamed("clip.avi", data, size);
  fuzz::readBoth(path, options);
  std::remove(path.c_str());
  return 0;
}
