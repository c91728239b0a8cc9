// The video readers and writers (io/video.h) on frames made here: raw grey files with known
// bytes, PNG sequences (folder and printf pattern) written by writePngFrames, a Motion-JPEG
// AVI written by writeVideoFile; crop, resize, frame range, colour; the row-major flattening
// and its inverse; and the errors for bad input.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/video.h"
#include "test_support.h"

using namespace motionlab;
namespace fs = std::filesystem;
using test_support::errorMessageOf;

namespace {

// A temporary folder removed at the end of the test.
struct TempFolder {
  TempFolder() : path(test_support::TempPath("video_dir").str()) { fs::create_directories(path); }
  ~TempFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::string operator/(const std::string& name) const { return path + "/" + name; }
  std::string path;
};

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// Frames whose pixel (f, r, c) is 10 f + 4 r + c, small enough to stay below 256.
VideoFrames rampFrames(int frames, int height, int width) {
  VideoFrames v;
  v.width = width, v.height = height, v.fps = 10;
  v.values.resize(frames, width * height);
  for (int f = 0; f < frames; ++f)
    for (int r = 0; r < height; ++r)
      for (int c = 0; c < width; ++c) v.values(f, v.column(r, c)) = 10 * f + 4 * r + c;
  return v;
}

}  // namespace

TEST(Video, FlatteningIsRowMajorWithChannelsInnermostAndInvertsExactly) {
  VideoFrames v;
  v.width = 5, v.height = 3, v.channels = 3;
  EXPECT_EQ(v.column(0, 0, 0), 0);
  EXPECT_EQ(v.column(0, 1, 0), 3);
  EXPECT_EQ(v.column(1, 0, 2), 17);
  for (Eigen::Index k = 0; k < v.pixelValues(); ++k) {
    const VideoFrames::Pixel p = v.pixelOf(k);
    EXPECT_EQ(v.column(p.row, p.col, p.channel), k);
  }
}

TEST(Video, RawGrayReadsKnownBytesWithTheSizeGivenOrInferredFromTheName) {
  TempFolder dir;
  std::vector<unsigned char> bytes(2 * 3 * 4);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<unsigned char>(7 * i);
  const std::string named = dir / "clip_2f_3x4_u8.gray";  // 3 rows of 4 pixels
  writeBytes(named, bytes);
  const VideoFrames v = readVideo(named);
  ASSERT_EQ(v.frames(), 2);
  EXPECT_EQ(v.height, 3);
  EXPECT_EQ(v.width, 4);
  for (int f = 0; f < 2; ++f)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(v.values(f, v.column(r, c)), bytes[static_cast<size_t>(f * 12 + r * 4 + c)]);
  const std::string plain = dir / "clip.gray";
  writeBytes(plain, bytes);
  VideoReadOptions options;
  options.rawWidth = 4, options.rawHeight = 3;
  options.firstFrame = 1;
  const VideoFrames second = readVideo(plain, options);
  ASSERT_EQ(second.frames(), 1);
  EXPECT_EQ(second.values(0, 0), bytes[12]);
  EXPECT_EQ(probeVideo(plain, options).frames, 2);
}

TEST(Video, RawErrorsNameTheFileAndTheMismatch) {
  TempFolder dir;
  const std::string path = dir / "odd.gray";
  writeBytes(path, std::vector<unsigned char>(25));
  VideoReadOptions options;
  options.rawWidth = 4, options.rawHeight = 3;
  const std::string mismatch = errorMessageOf<VideoError>([&] { readVideo(path, options); });
  EXPECT_NE(mismatch.find(path), std::string::npos) << mismatch;
  EXPECT_NE(mismatch.find("size mismatch"), std::string::npos) << mismatch;
  options.rawFrames = 3;
  EXPECT_NE(errorMessageOf<VideoError>([&] { readVideo(path, options); }).find("3 frames"),
            std::string::npos);
  EXPECT_NE(errorMessageOf<VideoError>([&] { readVideo(path); }).find("--raw-size"),
            std::string::npos);
  const std::string empty = dir / "empty.gray";
  writeBytes(empty, {});
  options.rawFrames = 0;
  EXPECT_NE(errorMessageOf<VideoError>([&] { readVideo(empty, options); }).find("zero frames"),
            std::string::npos);
}

TEST(Video, PngSequenceRoundTripsExactlyAsFolderAndPattern) {
  TempFolder dir;
  const VideoFrames frames = rampFrames(3, 4, 6);
  writePngFrames(dir / "f%03d.png", frames);
  EXPECT_TRUE(fs::exists(dir / "f000.png"));
  EXPECT_TRUE(fs::exists(dir / "f002.png"));
  const VideoFrames folder = readVideo(dir.path);
  const VideoFrames pattern = readVideo(dir / "f%03d.png");
  EXPECT_EQ(folder.values, frames.values);
  EXPECT_EQ(pattern.values, frames.values);
  EXPECT_EQ(folder.width, 6);
  EXPECT_EQ(folder.height, 4);
  EXPECT_EQ(probeVideo(dir.path).frames, 3);
  // Frame range, colour (3 equal channels for a grey image), crop, then an INTER_AREA resize.
  VideoReadOptions options;
  options.firstFrame = 1, options.lastFrame = 2;
  options.colour = true;
  const VideoFrames colour = readVideo(dir.path, options);
  ASSERT_EQ(colour.frames(), 2);
  EXPECT_EQ(colour.channels, 3);
  EXPECT_EQ(colour.values(0, colour.column(2, 3, 0)), 10 + 8 + 3);
  EXPECT_EQ(colour.values(0, colour.column(2, 3, 2)), 10 + 8 + 3);
  VideoReadOptions crop;
  crop.cropX = 2, crop.cropY = 0, crop.cropWidth = 4, crop.cropHeight = 4;
  crop.width = 2, crop.height = 2;
  const VideoFrames small = readVideo(dir.path, crop);
  EXPECT_EQ(small.width, 2);
  // Top-left 2x2 block of the crop: pixels (0..1, 2..3) of frame 0 = 2, 3, 6, 7; mean 4.5,
  // rounded by the 8-bit resize.
  EXPECT_NEAR(small.values(0, 0), 4.5, 0.51);
}

TEST(Video, SequenceErrorsNameTheUnreadableFrameAndEmptyFolders) {
  TempFolder dir;
  writePngFrames(dir / "f%03d.png", rampFrames(3, 4, 6));
  writeBytes(dir / "f001.png", {1, 2, 3, 4});  // not a PNG
  const std::string message = errorMessageOf<VideoError>([&] { readVideo(dir.path); });
  EXPECT_NE(message.find("f001.png"), std::string::npos) << message;
  EXPECT_NE(message.find("frame 2"), std::string::npos) << message;
  TempFolder empty;
  EXPECT_NE(errorMessageOf<VideoError>([&] { readVideo(empty.path); }).find("zero frames"),
            std::string::npos);
  VideoReadOptions range;
  range.firstFrame = 5;
  writePngFrames(empty / "g%d.png", rampFrames(2, 4, 6));
  EXPECT_NE(errorMessageOf<VideoError>([&] { readVideo(empty.path, range); }).find("exceeds"),
            std::string::npos);
}

TEST(Video, AviRoundTripKeepsTheFramesWithinJpegLoss) {
  TempFolder dir;
  VideoFrames frames;
  frames.width = 32, frames.height = 16, frames.fps = 12;
  frames.values.resize(4, 32 * 16);
  for (int f = 0; f < 4; ++f)
    for (int r = 0; r < 16; ++r)
      for (int c = 0; c < 32; ++c) frames.values(f, frames.column(r, c)) = 40 + 20 * f + 3 * c;
  const std::string path = dir / "clip.avi";
  writeVideoFile(path, frames);
  const VideoInfo info = probeVideo(path);
  EXPECT_EQ(info.width, 32);
  EXPECT_EQ(info.height, 16);
  EXPECT_NEAR(info.fps, 12, 1e-6);
  const VideoFrames back = readVideo(path);
  ASSERT_EQ(back.frames(), 4);
  EXPECT_LT((back.values - frames.values).cwiseAbs().mean(), 3.0);
  // Nothing is left beside the target.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Video, UnknownContainerAndUnknownOutputFormatAreRefused) {
  TempFolder dir;
  const std::string garbage = dir / "not_a_video.avi";
  writeBytes(garbage, std::vector<unsigned char>(100, 42));
  const std::string message = errorMessageOf<VideoError>([&] { readVideo(garbage); });
  EXPECT_NE(message.find(garbage), std::string::npos) << message;
  EXPECT_NE(message.find("cannot open as a video"), std::string::npos) << message;
  EXPECT_NE(errorMessageOf<VideoError>([&] {
              writeVideoFile(dir / "x.webm", rampFrames(1, 2, 2));
            }).find("unknown video format"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "x.webm"));
  EXPECT_NE(
      errorMessageOf<VideoError>([&] { readVideo(dir / "missing.mp4"); }).find("no such file"),
      std::string::npos);
}

TEST(Video, RawFloat32IsLittleEndianRowMajor) {
  TempFolder dir;
  Eigen::MatrixXd values(2, 2);
  values << 1.0, -2.5, 255.0, 0.125;
  const std::string path = dir / "p.f32";
  writeRawFloat32(path, values);
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(bytes.size(), 16u);
  const float expected[4] = {1.0f, -2.5f, 255.0f, 0.125f};
  for (int i = 0; i < 4; ++i) {
    std::uint32_t bits = 0;
    for (int b = 0; b < 4; ++b) bits |= static_cast<std::uint32_t>(bytes[i * 4 + b]) << (8 * b);
    float value;
    std::memcpy(&value, &bits, 4);
    EXPECT_EQ(value, expected[i]);
  }
}

TEST(Video, SizeAndRangeArgumentsParseOrNameTheBadText) {
  int w = 0, h = 0, first = 0, last = 0;
  parseFrameSize("160x90", w, h, "--size");
  EXPECT_EQ(w, 160);
  EXPECT_EQ(h, 90);
  EXPECT_NE(errorMessageOf<VideoError>([&] {
              parseFrameSize("160*90", w, h, "--size");
            }).find("'160*90'"),
            std::string::npos);
  parseFrameRange("3:7", first, last);
  EXPECT_EQ(first, 2);
  EXPECT_EQ(last, 6);
  parseFrameRange("2:", first, last);
  EXPECT_EQ(last, -1);
  EXPECT_NE(errorMessageOf<VideoError>([&] { parseFrameRange("7:3", first, last); }).find("empty"),
            std::string::npos);
}
