// Video readers and writers on OpenCV (io/video.h): video files through the decoder helper
// process (io/video_container.h), image sequences through imgcodecs, raw grey / YUV 4:2:0 read
// byte by byte; the shared per-frame pipeline (grey conversion, crop, INTER_AREA resize, row-major
// flattening) and the writers.
#include "io/video.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <random>
#include <regex>
#include <vector>

#include "io/atomic_file.h"
#include "io/video_container.h"

namespace motionlab {
namespace {

namespace fs = std::filesystem;
constexpr int kMaxSide = 16384;
constexpr long long kMaxValues = 1LL << 31;  // 16 GiB of doubles: refuse before allocating

// A count or size written as decimal digits in a file name or option: VideoError rather than
// std::out_of_range from std::stoi when it has more digits than any real clip.
int parseDigits(const std::string& digits, const std::string& what) {
  if (digits.empty() || digits.size() > 7)
    throw VideoError(what + " '" + digits + "' is out of range");
  return std::stoi(digits);
}

// A count from a container's header (a double in OpenCV): 0 when it is not a sane count, so a
// damaged header cannot overflow the conversion to int.
int propertyCount(double value) {
  return std::isfinite(value) && value >= 0 && value <= 1e8 ? static_cast<int>(value) : 0;
}

// A frame rate from a container's header: 0 (unknown) unless finite and plausible.
double propertyRate(double value) {
  return std::isfinite(value) && value > 0 && value <= 10000 ? value : 0;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

[[noreturn]] void fail(const std::string& path, const std::string& message, int frame = 0) {
  throw VideoError(path + (frame > 0 ? ": frame " + std::to_string(frame) : "") + ": " + message);
}

bool isImage(const fs::path& p) {
  const std::string e = lower(p.extension().string());
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".bmp" || e == ".tif" || e == ".tiff" ||
         e == ".pgm" || e == ".ppm";
}

std::string formatPattern(const std::string& pattern, int index) {
  std::vector<char> buffer(pattern.size() + 32);
  std::snprintf(buffer.data(), buffer.size(), pattern.c_str(), index);
  return buffer.data();
}

// The patterns, compiled once (std::regex compiles on construction: per call it was most of
// the time of reading a small raw file).
const std::regex& integerField() {
  static const std::regex pattern("%0?[0-9]*d");
  return pattern;
}

// The files of an image sequence, in order.
std::vector<std::string> sequenceFiles(const std::string& path) {
  std::vector<std::string> files;
  if (fs::is_directory(path)) {
    for (const auto& entry : fs::directory_iterator(path))
      if (entry.is_regular_file() && isImage(entry.path())) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
  } else {
    if (!std::regex_search(path, integerField()) || std::count(path.begin(), path.end(), '%') != 1)
      fail(path, "an image pattern needs exactly one integer field such as %05d");
    int index = fs::exists(formatPattern(path, 0)) ? 0 : 1;
    for (; fs::exists(formatPattern(path, index)); ++index)
      files.push_back(formatPattern(path, index));
  }
  if (files.empty()) fail(path, "no image frames found (zero frames)");
  return files;
}

bool isPattern(const std::string& path) { return path.find('%') != std::string::npos; }

struct RawLayout {
  bool yuv = false;
  int width = 0, height = 0, frames = 0;
  std::uintmax_t frameBytes = 0;
};

RawLayout rawLayout(const std::string& path, const VideoReadOptions& options) {
  RawLayout layout;
  layout.yuv = lower(fs::path(path).extension().string()) == ".yuv";
  layout.width = options.rawWidth;
  layout.height = options.rawHeight;
  const std::string name = lower(fs::path(path).filename().string());
  std::smatch match;
  if (layout.width <= 0 || layout.height <= 0) {
    static const std::regex sizeInName("(^|[_.-])([0-9]+)x([0-9]+)([_.-]|$)");
    if (std::regex_search(name, match, sizeInName)) {
      // ROWSxCOLS, as the bundled files are named
      layout.height = parseDigits(match[2], path + ": raw frame rows");
      layout.width = parseDigits(match[3], path + ": raw frame columns");
    } else if (layout.yuv && name.find("qcif") != std::string::npos) {
      layout.width = 176, layout.height = 144;
    } else if (layout.yuv && name.find("cif") != std::string::npos) {
      layout.width = 352, layout.height = 288;
    } else {
      fail(path,
           "raw frames need their size: give --raw-size WxH (or name the file ..._ROWSxCOLS_...)");
    }
  }
  if (layout.width < 1 || layout.height < 1 || layout.width > kMaxSide || layout.height > kMaxSide)
    fail(path, "raw frame size " + std::to_string(layout.width) + "x" +
                   std::to_string(layout.height) + " is out of range");
  if (layout.yuv && (layout.width % 2 || layout.height % 2))
    fail(path, "YUV 4:2:0 frames need an even width and height");
  const std::uintmax_t pixels = static_cast<std::uintmax_t>(layout.width) * layout.height;
  layout.frameBytes = layout.yuv ? pixels * 3 / 2 : pixels;
  std::error_code error;
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) fail(path, "cannot read: " + error.message());
  int expected = options.rawFrames;
  static const std::regex countInName("[_.-]([0-9]+)f([_.-]|$)");
  if (expected <= 0 && std::regex_search(name, match, countInName))
    expected = parseDigits(match[1], path + ": raw frame count");
  if (expected > 0) {
    if (bytes != layout.frameBytes * static_cast<std::uintmax_t>(expected))
      fail(path, "size mismatch: " + std::to_string(bytes) + " bytes, but " +
                     std::to_string(expected) + " frames of " + std::to_string(layout.width) + "x" +
                     std::to_string(layout.height) + " need " +
                     std::to_string(layout.frameBytes * static_cast<std::uintmax_t>(expected)));
    layout.frames = expected;
  } else {
    if (bytes % layout.frameBytes)
      fail(path, "size mismatch: " + std::to_string(bytes) + " bytes is not a whole number of " +
                     std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                     " frames (" + std::to_string(layout.frameBytes) + " bytes each)");
    layout.frames = static_cast<int>(bytes / layout.frameBytes);
  }
  if (layout.frames < 1) fail(path, "zero frames");
  return layout;
}

// Applies the options to one decoded frame (8-bit, 1 or 3 channels) and flattens it.
class FramePipeline {
 public:
  FramePipeline(std::string path, const VideoReadOptions& options)
      : path_(std::move(path)), options_(options) {}

  void add(const cv::Mat& decoded, int frameNumber, VideoFrames& out) {
    if (decoded.empty() || decoded.depth() != CV_8U)
      fail(path_, "cannot be decoded as an 8-bit image", frameNumber);
    cv::Mat image;
    if (options_.colour) {
      if (decoded.channels() == 1)
        cv::cvtColor(decoded, image, cv::COLOR_GRAY2BGR);
      else if (decoded.channels() == 4)
        cv::cvtColor(decoded, image, cv::COLOR_BGRA2BGR);
      else
        image = decoded;
    } else {
      if (decoded.channels() == 3)
        cv::cvtColor(decoded, image, cv::COLOR_BGR2GRAY);
      else if (decoded.channels() == 4)
        cv::cvtColor(decoded, image, cv::COLOR_BGRA2GRAY);
      else
        image = decoded;
    }
    if (options_.cropWidth > 0 || options_.cropHeight > 0) {
      const cv::Rect rect(options_.cropX, options_.cropY, options_.cropWidth, options_.cropHeight);
      if (rect.width < 1 || rect.height < 1 || rect.x < 0 || rect.y < 0 ||
          static_cast<long long>(rect.x) + rect.width > image.cols ||
          static_cast<long long>(rect.y) + rect.height > image.rows)
        fail(path_,
             "crop " + std::to_string(rect.width) + "x" + std::to_string(rect.height) + "+" +
                 std::to_string(rect.x) + "+" + std::to_string(rect.y) + " does not fit the " +
                 std::to_string(image.cols) + "x" + std::to_string(image.rows) + " frame",
             frameNumber);
      image = image(rect);
    }
    if (options_.width > 0 && options_.height > 0 &&
        (image.cols != options_.width || image.rows != options_.height)) {
      cv::Mat resized;
      cv::resize(image, resized, cv::Size(options_.width, options_.height), 0, 0, cv::INTER_AREA);
      image = resized;
    }
    if (!image.isContinuous()) image = image.clone();
    if (out.width == 0) {
      out.width = image.cols;
      out.height = image.rows;
      out.channels = image.channels();
      if (static_cast<long long>(out.pixelValues()) * expectedFrames_ > kMaxValues)
        fail(path_, "too large to load (" + std::to_string(expectedFrames_) + " frames of " +
                        std::to_string(out.pixelValues()) + " values)");
      out.values.resize(std::max(expectedFrames_, 1), out.pixelValues());
    } else if (image.cols != out.width || image.rows != out.height) {
      fail(path_,
           "frame size " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
               " differs from the first frame's " + std::to_string(out.width) + "x" +
               std::to_string(out.height),
           frameNumber);
    }
    if (stored_ >= out.values.rows())
      out.values.conservativeResize(std::max<Eigen::Index>(2 * out.values.rows(), 16),
                                    Eigen::NoChange);
    const unsigned char* data = image.ptr<unsigned char>(0);
    for (Eigen::Index k = 0; k < out.values.cols(); ++k) out.values(stored_, k) = data[k];
    ++stored_;
  }
  void expectFrames(int frames) { expectedFrames_ = frames; }
  void finish(VideoFrames& out) {
    if (stored_ == 0) fail(path_, "zero frames in the requested range");
    out.values.conservativeResize(stored_, Eigen::NoChange);
  }
  // Is 0-based frame `index` in the requested range?
  bool wanted(int index) const {
    return index >= options_.firstFrame && (options_.lastFrame < 0 || index <= options_.lastFrame);
  }

 private:
  std::string path_;
  VideoReadOptions options_;
  int expectedFrames_ = 0;
  Eigen::Index stored_ = 0;
};

std::string fourccName(double code) {
  const auto c = static_cast<std::uint32_t>(code);
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char ch = static_cast<char>((c >> (8 * i)) & 0xff);
    if (ch > 32 && ch < 127) s += ch;
  }
  return s.empty() ? "unknown" : lower(s);
}

void checkOptions(const std::string& path, const VideoReadOptions& options) {
  if (options.firstFrame < 0 || (options.lastFrame >= 0 && options.lastFrame < options.firstFrame))
    fail(path, "frame range " + std::to_string(options.firstFrame + 1) + ":" +
                   std::to_string(options.lastFrame + 1) + " is empty");
  if ((options.width > 0) != (options.height > 0) || options.width > kMaxSide ||
      options.height > kMaxSide || options.width < 0 || options.height < 0)
    fail(path, "the output size needs a positive width and height");
}

bool isRaw(const std::string& path) {
  const std::string e = lower(fs::path(path).extension().string());
  return e == ".gray" || e == ".yuv" || e == ".raw";
}

}  // namespace

void parseFrameSize(const std::string& text, int& width, int& height, const std::string& what) {
  std::smatch match;
  static const std::regex widthByHeight("([0-9]{1,5})x([0-9]{1,5})");
  if (!std::regex_match(text, match, widthByHeight))
    throw VideoError(what + " '" + text + "' is not WIDTHxHEIGHT (e.g. 160x90)");
  width = std::stoi(match[1]);
  height = std::stoi(match[2]);
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw VideoError(what + " '" + text + "' is out of range (1..16384)");
}

void parseFrameRange(const std::string& text, int& first, int& last) {
  std::smatch match;
  static const std::regex range("([0-9]{1,7}):([0-9]{0,7})");
  if (!std::regex_match(text, match, range))
    throw VideoError("frame range '" + text + "' is not A:B (1-based, inclusive; B may be empty)");
  first = std::stoi(match[1]) - 1;
  last = match[2].length() ? std::stoi(match[2]) - 1 : -1;
  if (first < 0 || (last >= 0 && last < first))
    throw VideoError("frame range '" + text + "' is empty (frames are numbered from 1)");
}

VideoInfo probeVideo(const std::string& path, const VideoReadOptions& options) {
  VideoInfo info;
  if (!isPattern(path) && !fs::exists(path)) fail(path, "no such file or folder");
  if (isRaw(path)) {
    const RawLayout layout = rawLayout(path, options);
    info.kind = layout.yuv ? "raw yuv420" : "raw gray";
    info.codec = layout.yuv ? "yuv420p" : "gray8";
    info.frames = layout.frames, info.width = layout.width, info.height = layout.height;
  } else if (isPattern(path) || fs::is_directory(path)) {
    const std::vector<std::string> files = sequenceFiles(path);
    const cv::Mat first = cv::imread(files.front(), cv::IMREAD_UNCHANGED);
    if (first.empty()) fail(files.front(), "unreadable image", 1);
    info.kind = "image sequence";
    info.codec = lower(fs::path(files.front()).extension().string().substr(1)) + " sequence";
    info.frames = static_cast<int>(files.size()), info.width = first.cols, info.height = first.rows;
  } else {
    ContainerDecoder decoder(path, true);
    const ContainerHeader& header = decoder.header();
    if (!header.opened) fail(path, "cannot open as a video (unknown container or codec)");
    info.kind = "video file";
    info.codec = fourccName(header.fourcc);
    info.frames = propertyCount(header.frameCount);
    info.width = propertyCount(header.width);
    info.height = propertyCount(header.height);
    info.fps = propertyRate(header.fps);
    decoder.finish();
  }
  return info;
}

VideoFrames readVideo(const std::string& path, const VideoReadOptions& options) {
  checkOptions(path, options);
  if (!isPattern(path) && !fs::exists(path)) fail(path, "no such file or folder");
  VideoFrames out;
  FramePipeline pipeline(path, options);
  if (isRaw(path)) {
    const RawLayout layout = rawLayout(path, options);
    const int last = options.lastFrame < 0 ? layout.frames - 1 : options.lastFrame;
    if (options.firstFrame >= layout.frames || last >= layout.frames)
      fail(path, "frame range " + std::to_string(options.firstFrame + 1) + ":" +
                     std::to_string(last + 1) + " exceeds the " + std::to_string(layout.frames) +
                     " frames");
    pipeline.expectFrames(last - options.firstFrame + 1);
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot open");
    in.seekg(static_cast<std::streamoff>(layout.frameBytes) * options.firstFrame);
    std::vector<unsigned char> bytes(layout.frameBytes);
    for (int f = options.firstFrame; f <= last; ++f) {
      if (!in.read(reinterpret_cast<char*>(bytes.data()),
                   static_cast<std::streamsize>(bytes.size())))
        fail(path, "file ends early", f + 1);
      cv::Mat frame;
      if (layout.yuv) {
        const cv::Mat planar(layout.height * 3 / 2, layout.width, CV_8UC1, bytes.data());
        if (options.colour)
          cv::cvtColor(planar, frame, cv::COLOR_YUV2BGR_I420);
        else
          frame = planar.rowRange(0, layout.height).clone();  // the luma plane
      } else {
        frame = cv::Mat(layout.height, layout.width, CV_8UC1, bytes.data()).clone();
      }
      pipeline.add(frame, f + 1, out);
    }
    out.codec = layout.yuv ? "yuv420p" : "gray8";
  } else if (isPattern(path) || fs::is_directory(path)) {
    const std::vector<std::string> files = sequenceFiles(path);
    const int count = static_cast<int>(files.size());
    const int last = options.lastFrame < 0 ? count - 1 : options.lastFrame;
    if (options.firstFrame >= count || last >= count)
      fail(path, "frame range " + std::to_string(options.firstFrame + 1) + ":" +
                     std::to_string(last + 1) + " exceeds the " + std::to_string(count) +
                     " images");
    pipeline.expectFrames(last - options.firstFrame + 1);
    for (int f = options.firstFrame; f <= last; ++f) {
      const cv::Mat image = cv::imread(files[static_cast<size_t>(f)], cv::IMREAD_COLOR);
      if (image.empty()) fail(files[static_cast<size_t>(f)], "unreadable image", f + 1);
      pipeline.add(image, f + 1, out);
    }
    out.codec = lower(fs::path(files.front()).extension().string().substr(1)) + " sequence";
  } else {
    // Decoded in a helper process: a crash inside FFmpeg becomes a VideoError here.
    ContainerDecoder decoder(path, false, options.firstFrame, options.lastFrame);
    const ContainerHeader& header = decoder.header();
    if (!header.opened) fail(path, "cannot open as a video (unknown container or codec)");
    const double rate = propertyRate(header.fps);
    out.fps = rate > 0 ? rate : 25.0;
    out.codec = fourccName(header.fourcc);
    const int reported = propertyCount(header.frameCount);
    if (reported > 0) {
      const int last = options.lastFrame < 0 ? reported - 1 : std::min(options.lastFrame, reported);
      pipeline.expectFrames(std::max(1, last - options.firstFrame + 1));
    }
    cv::Mat frame;
    int index = 0;
    while (decoder.next(frame, index))
      if (pipeline.wanted(index)) pipeline.add(frame, index + 1, out);
    decoder.finish();
  }
  pipeline.finish(out);
  if (options.lastFrame >= 0 && out.frames() != options.lastFrame - options.firstFrame + 1)
    fail(path, "frame range " + std::to_string(options.firstFrame + 1) + ":" +
                   std::to_string(options.lastFrame + 1) + " exceeds the " +
                   std::to_string(options.firstFrame + out.frames()) + " frames");
  return out;
}

namespace {

cv::Mat frameImage(const VideoFrames& frames, int f) {
  if (frames.channels != 1 && frames.channels != 3)
    throw VideoError("frames must have 1 or 3 channels");
  if (frames.values.cols() != frames.pixelValues())
    throw VideoError("frame data hold " + std::to_string(frames.values.cols()) +
                     " values per frame, " + std::to_string(frames.width) + "x" +
                     std::to_string(frames.height) + "x" + std::to_string(frames.channels) +
                     " needs " + std::to_string(frames.pixelValues()));
  cv::Mat image(frames.height, frames.width, frames.channels == 1 ? CV_8UC1 : CV_8UC3);
  unsigned char* data = image.ptr<unsigned char>(0);
  for (Eigen::Index k = 0; k < frames.values.cols(); ++k) {
    const double v = frames.values(f, k);
    data[k] =
        static_cast<unsigned char>(std::isfinite(v) ? std::clamp(std::lround(v), 0L, 255L) : 0);
  }
  return image;
}

fs::path temporaryBeside(const fs::path& target) {
  std::random_device device;
  return target.parent_path() /
         (".tmp" + std::to_string(device() % 1000000) + "_" + target.filename().string());
}

}  // namespace

void writeVideoFile(const std::string& path, const VideoFrames& frames) {
  const std::string e = lower(fs::path(path).extension().string());
  int fourcc = 0;
  if (e == ".mp4")
    fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  else if (e == ".avi")
    fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  else
    fail(path, "unknown video format '" + e + "' (expected .mp4 or .avi)");
  if (frames.frames() < 1) fail(path, "no frames to write");
  const fs::path temporary = temporaryBeside(path);
  try {
    cv::VideoWriter writer(temporary.string(), cv::CAP_FFMPEG, fourcc,
                           frames.fps > 0 ? frames.fps : 25.0,
                           cv::Size(frames.width, frames.height), frames.channels == 3);
    if (!writer.isOpened()) fail(path, "cannot create the video (codec or folder unavailable)");
    for (int f = 0; f < frames.frames(); ++f) writer.write(frameImage(frames, f));
    writer.release();
    std::error_code error;
    fs::rename(temporary, path, error);
    if (error) fail(path, "cannot replace file: " + error.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

void writePngFrames(const std::string& pattern, const VideoFrames& frames) {
  if (std::count(pattern.begin(), pattern.end(), '%') != 1 ||
      !std::regex_search(pattern, integerField()))
    fail(pattern, "a PNG frame pattern needs exactly one integer field such as %04d");
  std::vector<std::vector<unsigned char>> encoded(static_cast<size_t>(frames.frames()));
  for (int f = 0; f < frames.frames(); ++f)
    if (!cv::imencode(".png", frameImage(frames, f), encoded[static_cast<size_t>(f)]))
      fail(pattern, "PNG encoding failed", f + 1);
  for (int f = 0; f < frames.frames(); ++f)
    writeFileAtomically(formatPattern(pattern, f), [&](std::ostream& out) {
      const auto& bytes = encoded[static_cast<size_t>(f)];
      out.write(reinterpret_cast<const char*>(bytes.data()),
                static_cast<std::streamsize>(bytes.size()));
    });
}

void writeRawFloat32(const std::string& path, const Eigen::MatrixXd& values) {
  writeFileAtomically(path, [&](std::ostream& out) {
    std::vector<unsigned char> row(static_cast<size_t>(values.cols()) * 4);
    for (Eigen::Index r = 0; r < values.rows(); ++r) {
      for (Eigen::Index c = 0; c < values.cols(); ++c) {
        const float v = static_cast<float>(values(r, c));
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        for (int b = 0; b < 4; ++b)
          row[static_cast<size_t>(c) * 4 + static_cast<size_t>(b)] =
              static_cast<unsigned char>((bits >> (8 * b)) & 0xff);
      }
      out.write(reinterpret_cast<const char*>(row.data()),
                static_cast<std::streamsize>(row.size()));
    }
  });
}

}  // namespace motionlab
