// motionlab-video-decode: decodes one video container with OpenCV's FFmpeg capture and writes
// its header and frames to stdout in the stream of io/video_decode_protocol.h. MotionLab runs
// it as a child process (io/video_container.cpp) so that a decoder crash cannot take the
// application, and the user's unsaved work, with it. It is not meant to be run by hand.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>

#include "io/video_decode_protocol.h"

namespace {

namespace protocol = motionlab::video_decode;

// Writes all of `size` bytes to stdout; exits when the reader has gone or the pipe failed.
void writeAll(const void* data, size_t size) {
  const auto* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(STDOUT_FILENO, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) std::_Exit(protocol::kExitWriteFailed);
    bytes += written;
    size -= static_cast<size_t>(written);
  }
}

bool parseIndex(const char* text, long& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtol(text, &end, 10);
  return errno == 0 && end != text && *end == '\0' && value >= -1 && value < (1L << 30);
}

int usage() {
  std::fprintf(stderr,
               "usage: motionlab-video-decode --probe PATH\n"
               "       motionlab-video-decode --frames FIRST LAST PATH\n"
               "(a helper of MotionLab: it writes binary frames to stdout)\n");
  return protocol::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  const bool probe = argc == 3 && std::string(argv[1]) == "--probe";
  long first = 0, last = -1;
  if (!probe && !(argc == 5 && std::string(argv[1]) == "--frames" && parseIndex(argv[2], first) &&
                  parseIndex(argv[3], last) && first >= 0))
    return usage();
  if (::isatty(STDOUT_FILENO)) return usage();
  const std::string path = argv[argc - 1];

  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  protocol::Header header{};
  std::memcpy(header.magic, protocol::kMagic, sizeof header.magic);
  header.opened = capture.isOpened() ? 1 : 0;
  if (header.opened) {
    header.fourcc = capture.get(cv::CAP_PROP_FOURCC);
    header.frameCount = capture.get(cv::CAP_PROP_FRAME_COUNT);
    header.width = capture.get(cv::CAP_PROP_FRAME_WIDTH);
    header.height = capture.get(cv::CAP_PROP_FRAME_HEIGHT);
    header.fps = capture.get(cv::CAP_PROP_FPS);
  }
  writeAll(&header, sizeof header);
  if (!header.opened || probe) return 0;

  cv::Mat frame;
  for (long index = 0; last < 0 || index <= last; ++index) {
    if (!capture.read(frame)) break;
    if (index < first) continue;
    // An empty or non-8-bit frame is sent as 0 x 0 so the reader names it.
    const bool usable = !frame.empty() && frame.depth() == CV_8U &&
                        (frame.channels() == 1 || frame.channels() == 3 || frame.channels() == 4);
    if (usable && !frame.isContinuous()) frame = frame.clone();
    const protocol::FrameRecord record{static_cast<std::int32_t>(index), usable ? frame.rows : 0,
                                       usable ? frame.cols : 0, usable ? frame.channels() : 1};
    writeAll(&record, sizeof record);
    if (usable) writeAll(frame.data, frame.total() * frame.elemSize());
  }
  const protocol::FrameRecord end{protocol::kEndOfFrames, 0, 0, 0};
  writeAll(&end, sizeof end);
  return 0;
}
