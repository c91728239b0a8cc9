#pragma once
// The byte stream between MotionLab and its container decoder, motionlab-video-decode
// (app/video_decoder/): video files are decoded in that helper process, so that a crash inside
// the system's FFmpeg (tests/fuzz/findings/: an out-of-bounds read in Debian's libswscale)
// ends the helper, not MotionLab, and becomes an error naming the file (io/video_container.h).
// Both ends run on the same machine from the same build: native byte order, no versioning
// beyond the magic.
//
//   header:  char magic[8] = "MLVDEC1", int32 opened (0: FFmpeg cannot open the file),
//            double fourcc, frameCount, width, height, fps (as cv::VideoCapture::get says)
//   frames:  int32 index (0-based, increasing), rows, cols, channels (1, 3 or 4), then
//            rows * cols * channels bytes, row-major, interleaved (OpenCV's BGR[A] order)
//   end:     int32 index = -1
//
// Command line: motionlab-video-decode --probe PATH (the header only)
//               motionlab-video-decode --frames FIRST LAST PATH (frames FIRST..LAST, 0-based,
//               inclusive; LAST = -1: to the end)
#include <cstdint>

namespace motionlab::video_decode {

constexpr char kMagic[8] = {'M', 'L', 'V', 'D', 'E', 'C', '1', '\0'};
constexpr std::int32_t kEndOfFrames = -1;

struct Header {
  char magic[8];
  std::int32_t opened;
  std::int32_t reserved;  // keeps the doubles aligned; 0
  double fourcc, frameCount, width, height, fps;
};

struct FrameRecord {
  std::int32_t index, rows, cols, channels;
};

// Exit statuses of the helper besides 0.
constexpr int kExitUsage = 2;
constexpr int kExitWriteFailed = 3;

}  // namespace motionlab::video_decode
