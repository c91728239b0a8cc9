// libFuzzer target: the video readers' own parsing (io/video.h). The first bytes choose what is
// exercised and with which options; the rest is the file:
//  - raw grey / YUV 4:2:0 frames with fuzzed stored size, frame count, crop, resize, range and
//    colour (the size check, the frame-count inference, the per-frame pipeline);
//  - the size and count taken from a fuzzed file name ("clip_12x8_3f.gray", "qcif.yuv");
//  - the --size and --frames option parsers on fuzzed text;
//  - a fuzzed AVI container through OpenCV's FFmpeg backend, small and short (our handling of
//    what the container header claims: counts, rates, frame sizes).
// Findings are crashes, sanitizer reports, hangs and memory blow-ups; a VideoError is the reader
// doing its job.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "io/video.h"

namespace {

std::string shmFolder() {
  return std::filesystem::is_directory("/dev/shm") ? "/dev/shm"
                                                   : std::filesystem::temp_directory_path().string();
}

// Writes `size` bytes to a per-process file with the given name and returns its path.
std::string writeNamed(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path =
      shmFolder() + "/motionlab_fuzz_video_" + std::to_string(::getpid()) + "_" + name;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) __builtin_trap();  // the harness itself is broken
  if (size > 0 && std::fwrite(data, 1, size, file) != size) __builtin_trap();
  std::fclose(file);
  return path;
}

// A file-name fragment from fuzzed bytes, in the characters the raw-size inference reads.
std::string nameFrom(const uint8_t* data, size_t size) {
  static const char alphabet[] = "0123456789x_f.-qcifQ";
  std::string name;
  for (size_t i = 0; i < size; ++i) name += alphabet[data[i] % (sizeof(alphabet) - 1)];
  return name;
}

void readBoth(const std::string& path, const motionlab::VideoReadOptions& options) {
  try {
    (void)motionlab::probeVideo(path, options);
  } catch (const motionlab::VideoError&) {
  }
  try {
    const motionlab::VideoFrames frames = motionlab::readVideo(path, options);
    if (frames.values.rows() != frames.frames() || frames.values.cols() != frames.pixelValues())
      __builtin_trap();  // the reader returned a shape its own header contradicts
  } catch (const motionlab::VideoError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  if (size < 10) return 0;
  const uint8_t mode = data[0] % 8;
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
      path = writeNamed(mode == 2 ? "clip.yuv" : "clip.gray", body, bodySize);
      readBoth(path, options);
      break;
    case 3:
    case 4: {  // the size and count come from the name (the options' raw size cleared)
      options.rawWidth = options.rawHeight = options.rawFrames = 0;
      const size_t nameLength = std::min<size_t>(bodySize, data[1] % 20);
      const std::string name =
          nameFrom(body, nameLength) + (mode == 3 ? ".gray" : ".yuv");
      path = writeNamed(name, body + nameLength, bodySize - nameLength);
      readBoth(path, options);
      break;
    }
    case 5: {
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
    default: {  // a container: at most 4 frames, resized small
      options.width = 8, options.height = 8;
      options.firstFrame = 0, options.lastFrame = 3;
      options.cropWidth = options.cropHeight = 0;
      path = writeNamed("clip.avi", body, bodySize);
      readBoth(path, options);
      break;
    }
  }
  if (!path.empty()) std::remove(path.c_str());
  return 0;
}
