// libFuzzer target: a fuzzed AVI container through OpenCV's FFmpeg backend (io/video.h), small
// and short: our handling of what the container header claims (counts, rates, frame sizes).
// Apart from fuzz_video because every input starts FFmpeg (~170 inputs/s against thousands for
// the raw readers). Findings are crashes, sanitizer reports, hangs and memory blow-ups.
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
