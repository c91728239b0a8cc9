#pragma once
// Reading and writing video for the GP models (OpenCV core / imgproc / imgcodecs / videoio
// only; never highgui). Sources:
//  - a video file (AVI, MP4, ... through OpenCV's FFmpeg backend, in the helper process
//    motionlab-video-decode: io/video_container.h);
//  - an image sequence: a folder (its PNG / JPEG / BMP / TIFF files in name order) or a printf
//    pattern such as "frames/%05d.png" (numbered from 0 or 1 until the first gap);
//  - raw 8-bit grey ".gray" (frames one after another, each height rows of width pixels,
//    row-major, no header) and planar YUV 4:2:0 ".yuv" (Y, then U and V at half size): the
//    size from the options or, failing that, from the file name ("_128x128_" = ROWSxCOLS,
//    "_60f_" = frames; "qcif" / "cif" for YUV), the frame count given or inferred from the
//    size, which must then divide the file exactly.
// Every frame is decoded in colour and converted with cv::cvtColor BGR->GRAY for grey clips,
// cropped, resized (cv::INTER_AREA), then flattened row-major (core/experiments/video_frames.h).
// Errors: VideoError naming the file and, where it applies, the frame (1-based).
#include <stdexcept>
#include <string>

#include "core/experiments/video_frames.h"

namespace motionlab {

class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct VideoReadOptions {
  bool colour = false;  // 3 values per pixel (B, G, R) instead of grey
  // Crop rectangle in the decoded frame's pixels (width 0: no crop), applied before resizing.
  int cropX = 0, cropY = 0, cropWidth = 0, cropHeight = 0;
  int width = 0, height = 0;  // resize to this (0: keep the size)
  int firstFrame = 0;         // 0-based, inclusive
  int lastFrame = -1;         // 0-based, inclusive; -1: to the end
  // Raw files (.gray / .yuv): the stored frame size and count (0: from the name / the size).
  int rawWidth = 0, rawHeight = 0, rawFrames = 0;
};

// What is known about a source without decoding every frame (dataset info).
struct VideoInfo {
  std::string kind;  // "video file", "image sequence", "raw gray", "raw yuv420"
  std::string codec;
  int frames = 0, width = 0, height = 0;
  double fps = 0;
};

// The container decoder helper, motionlab-video-decode, that probeVideo / readVideo run for
// video files: $MOTIONLAB_VIDEO_DECODER, else <exe>/../libexec/motionlab/ (an installed or
// relocated binary), else the build tree's, else the configured install prefix's. VideoError
// when none is an executable file.
std::string videoDecoderPath();

VideoInfo probeVideo(const std::string& path, const VideoReadOptions& options = {});
VideoFrames readVideo(const std::string& path, const VideoReadOptions& options = {});

// Parses "WxH" (both positive, at most 16384); VideoError naming `what` otherwise.
void parseFrameSize(const std::string& text, int& width, int& height, const std::string& what);
// Parses "A:B" (1-based, inclusive, B may be empty for "to the end") into 0-based first/last.
void parseFrameRange(const std::string& text, int& first, int& last);

// Writers. Values are grey levels, rounded and clipped to 0..255 for the 8-bit formats. Each
// writes to a temporary beside the target and renames it, so a failure leaves nothing.
// .mp4 (MPEG-4 part 2, "mp4v") or .avi (Motion JPEG), chosen by the extension.
void writeVideoFile(const std::string& path, const VideoFrames& frames);
// One PNG per frame: `pattern` a printf pattern with one integer ("out/%04d.png", numbered
// from 0). All frames are encoded in memory before any file is written.
void writePngFrames(const std::string& pattern, const VideoFrames& frames);
// Raw little-endian float32, frames x rows x cols (x channels), row-major, no header.
void writeRawFloat32(const std::string& path, const Eigen::MatrixXd& values);

}  // namespace motionlab
