#pragma once
// Video containers decoded in a child process (motionlab-video-decode, app/video_decoder/;
// the stream is io/video_decode_protocol.h). FFmpeg parses whatever the file holds, and Debian's
// libswscale can be made to read out of bounds (tests/fuzz/findings/); in the helper such a
// crash ends the helper only and becomes a VideoError naming the file. Used by io/video.cpp.
#include <sys/types.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "io/video.h"

namespace motionlab {

struct ContainerHeader {
  bool opened = false;
  double fourcc = 0, frameCount = 0, width = 0, height = 0, fps = 0;
};

// One run of the helper on one file: the header, then (unless probing) frames first..last
// (0-based, inclusive; last -1: to the end). The destructor kills and reaps a helper that still
// runs, so an exception on either side leaves no process behind.
class ContainerDecoder {
 public:
  ContainerDecoder(std::string path, bool probeOnly, int first = 0, int last = -1);
  // Reads a stream already open on `streamFd` (owned from here on) with no helper process:
  // what the fuzz target of the stream parser feeds through a pipe.
  ContainerDecoder(std::string path, int streamFd, int first, int last);
  ~ContainerDecoder();
  ContainerDecoder(const ContainerDecoder&) = delete;
  ContainerDecoder& operator=(const ContainerDecoder&) = delete;

  const ContainerHeader& header() const { return header_; }
  // The next frame (8-bit, 1, 3 or 4 channels; empty when the decoder could not convert it)
  // and its 0-based index; false after the last. The frame's pixels belong to the decoder and
  // stay valid until the next call. VideoError when the helper crashed, stopped,
  // stalled or sent what the protocol does not allow.
  bool next(cv::Mat& frame, int& index);
  // Waits for the helper to exit; VideoError unless it exited with status 0.
  void finish();

 private:
  void readHeader(const std::string& decoder);
  bool readExact(void* data, size_t size, bool endAllowed);
  [[noreturn]] void failStopped(const std::string& during);
  int wait(bool killFirst);

  std::string path_;
  int first_, last_;
  pid_t pid_ = -1;
  int fd_ = -1;
  int lastIndex_ = -1;       // of the last frame record
  int lastWholeFrame_ = -1;  // of the last frame received with all its pixels
  ContainerHeader header_;
  std::vector<unsigned char> pixels_;
};

}  // namespace motionlab
