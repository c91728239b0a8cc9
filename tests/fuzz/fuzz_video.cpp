// libFuzzer target: the video readers' own parsing (io/video.h). The first bytes choose what is
// exercised and with which options; the rest is the file:
//  - raw grey / YUV 4:2:0 frames with fuzzed stored size, frame count, crop, resize, range and
//    colour (the size check, the frame-count inference, the per-frame pipeline);
//  - the size and count taken from a fuzzed file name ("clip_12x8_3f.gray", "qcif.yuv");
//  - the --size and --frames option parsers on fuzzed text.
// A container (AVI through OpenCV) is fuzz_video_container's. Findings are crashes, sanitizer
// reports, hangs and memory blow-ups; a VideoError is the reader doing its job.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "fuzz_video_support.h"

namespace {

// A file-name fragment from fuzzed bytes, in the characters the raw-size inference reads.
std::string nameFrom(const uint8_t* data, size_t size) {
  static const char alphabet[] = "0123456789x_f.-qcifQ";
  std::string name;
  for (size_t i = 0; i < size; ++i) name += alphabet[data[i] % (sizeof(alphabet) - 1)];
  return name;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  if (size < 10) return 0;
  const uint8_t mode = data[0] % 6;
  VideoReadOptions options;
  // Small values keep each input fast; negative and out-of-range ones still reach the checks.
  options.rawWidth = static_cast<int8_t>(data[1]);
  options.rawHeight = static_cast<int8_t>(data[2]);
  options.rawFrames = static_cast<int8_t>(data[3]) % 20;
  options.colour = data[4] & 1;
  if (data[4] & 2) {
    options.cropX = static_cast<int8_t>(data[5]) % 16;
    options.cropY = static_cast<int8_t>(data[6]) % 16;
    options.cropWidth = static_cast<int8_t>(data[7]);
    options.cropHeight = static_cast<int8_t>(data[8]);
  }
  if (data[4] & 4) {
    options.width = 1 + data[5] % 24;
    options.height = 1 + data[6] % 24;
  }
  if (data[4] & 8) {
    options.firstFrame = static_cast<int8_t>(data[9]) % 8;
    options.lastFrame = options.firstFrame + static_cast<int8_t>(data[7]) % 8;
  }
  const uint8_t* body = data + 10;
  const size_t bodySize = size - 10;
  std::string path;
  switch (mode) {
    case 0:
    case 1:
    case 2:
      path = fuzz::writeNamed(mode == 2 ? "clip.yuv" : "clip.gray", body, bodySize);
      fuzz::readBoth(path, options);
      break;
    case 3:
    case 4: {  // the size and count come from the name (the options' raw size cleared)
      options.rawWidth = options.rawHeight = options.rawFrames = 0;
      const size_t nameLength = std::min<size_t>(bodySize, data[1] % 20);
      const std::string name =
          nameFrom(body, nameLength) + (mode == 3 ? ".gray" : ".yuv");
      path = fuzz::writeNamed(name, body + nameLength, bodySize - nameLength);
      fuzz::readBoth(path, options);
      break;
    }
    default: {
      const std::string text(reinterpret_cast<const char*>(body), std::min<size_t>(bodySize, 40));
      int width = 0, height = 0, first = 0, last = 0;
      try {
        parseFrameSize(text, width, height, "--size");
        if (width < 1 || height < 1) __builtin_trap();
      } catch (const VideoError&) {
      }
      try {
        parseFrameRange(text, first, last);
        if (first < 0 || (last >= 0 && last < first)) __builtin_trap();
      } catch (const VideoError&) {
      }
      break;
    }
  }
  if (!path.empty()) std::remove(path.c_str());
  return 0;
}
