// libFuzzer target: MotionLab's side of the video decoder protocol (io/video_container.h,
// io/video_decode_protocol.h): the byte stream a misbehaving helper could send (header, frame
// records, pixels), fed through a pipe to ContainerDecoder, which must refuse what the protocol
// does not allow with a VideoError and never allocate from a claimed size before the bytes
// come. The first input byte picks the frame range (first 0-3, last first..first+3 or -1).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>

#include "io/video.h"
#include "io/video_container.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  // One thread writes the whole input, then reads it: it must fit the pipe's buffer (64 KiB).
  if (size < 1 || size > 60000) return 0;
  const int first = data[0] & 3;
  const int last = (data[0] & 0x80) ? -1 : first + ((data[0] >> 2) & 3);
  int ends[2];
  if (::pipe(ends) != 0) __builtin_trap();
  if (size > 1 && ::write(ends[1], data + 1, size - 1) != static_cast<ssize_t>(size - 1))
    __builtin_trap();
  ::close(ends[1]);
  try {
    ContainerDecoder decoder("fuzz.stream", ends[0], first, last);
    cv::Mat frame;
    int index = -1, previous = -1;
    while (decoder.next(frame, index)) {
      // What next() lets through is what the protocol allows.
      if (index <= previous || index < first || (last >= 0 && index > last)) __builtin_trap();
      if (!frame.empty() && (frame.depth() != CV_8U || frame.rows < 1 || frame.cols < 1))
        __builtin_trap();
      previous = index;
    }
  } catch (const VideoError&) {
  }
  return 0;
}
