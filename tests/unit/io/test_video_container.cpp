// Video files are decoded in the helper process motionlab-video-decode (io/video_container.h):
// a frame range comes back through it exactly as decoded; and a helper that crashes (before the
// header or in the middle of a frame), sends no valid header, or cannot be found gives a
// VideoError naming the file and what happened, with no child process left behind. The
// misbehaving helpers are shell scripts put in its place through MOTIONLAB_VIDEO_DECODER.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/video.h"
#include "test_support.h"

using namespace motionlab;
namespace fs = std::filesystem;
using test_support::errorMessageOf;
using test_support::TempDir;

namespace {

// Sets MOTIONLAB_VIDEO_DECODER for one test and restores the unset state after it.
struct DecoderOverride {
  explicit DecoderOverride(const std::string& path) {
    ::setenv("MOTIONLAB_VIDEO_DECODER", path.c_str(), 1);
  }
  ~DecoderOverride() { ::unsetenv("MOTIONLAB_VIDEO_DECODER"); }
};

// An executable shell script in `dir`.
std::string writeScript(const TempDir& dir, const std::string& name, const std::string& body) {
  const std::string path = dir.write(name, "#!/bin/sh\n" + body + "\n");
  ::chmod(path.c_str(), 0755);
  return path;
}

// A 6-frame 16x8 Motion-JPEG AVI whose frame f is the grey level 30 + 30 f.
std::string writeClip(const TempDir& dir) {
  VideoFrames frames;
  frames.width = 16, frames.height = 8, frames.fps = 10;
  frames.values.resize(6, 16 * 8);
  for (int f = 0; f < 6; ++f) frames.values.row(f).setConstant(30.0 + 30.0 * f);
  const std::string path = dir.file("clip.avi");
  writeVideoFile(path, frames);
  return path;
}

// A helper killed by SIGSEGV: the message starts with the file and names the signal and when.
void expectCrashReport(const std::string& message, const std::string& clip,
                       const std::string& when) {
  EXPECT_EQ(message.rfind(clip + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("killed by signal 11"), std::string::npos) << message;
  EXPECT_NE(message.find(when), std::string::npos) << message;
}

bool noChildLeft() { return ::waitpid(-1, nullptr, WNOHANG) == -1 && errno == ECHILD; }

}  // namespace

TEST(VideoContainer, FrameRangeComesThroughTheHelperAsDecoded) {
  TempDir dir;
  const std::string clip = writeClip(dir);
  VideoReadOptions options;
  options.firstFrame = 2;
  options.lastFrame = 4;
  const VideoFrames range = readVideo(clip, options);
  ASSERT_EQ(range.frames(), 3);
  ASSERT_EQ(range.width, 16);
  for (int f = 0; f < 3; ++f)
    EXPECT_NEAR(range.values.row(f).mean(), 30.0 + 30.0 * (f + 2), 2.0) << "frame " << f;
  EXPECT_TRUE(noChildLeft());
}

TEST(VideoContainer, HelperKilledBeforeTheHeaderIsAnErrorNamingTheFileAndSignal) {
  TempDir dir;
  const std::string clip = writeClip(dir);
  const DecoderOverride crashing(writeScript(dir, "crash.sh", "kill -SEGV $$"));
  for (const std::string& message : {errorMessageOf<VideoError>([&] { readVideo(clip); }),
                                     errorMessageOf<VideoError>([&] { probeVideo(clip); })}) {
    expectCrashReport(message, clip, "before sending the file's header");
  }
  EXPECT_TRUE(noChildLeft());
}

TEST(VideoContainer, HelperKilledInTheMiddleOfAFrameNamesTheLastWholeFrame) {
  TempDir dir;
  const std::string clip = writeClip(dir);
  const std::string real = videoDecoderPath();
  // The real helper's stream less its last 150 bytes (the end record and part of frame 6's
  // pixels), then a crash.
  const std::string full = dir.file("full.bin");
  const DecoderOverride truncating(writeScript(dir, "truncate.sh",
                                               "'" + real + "' \"$@\" > '" + full +
                                                   "'\nhead -c $(( $(stat -c %s '" + full +
                                                   "') - 150 )) '" + full + "'\nkill -SEGV $$"));
  const std::string message = errorMessageOf<VideoError>([&] { readVideo(clip); });
  expectCrashReport(message, clip, "in the middle of a record after frame 5");
  EXPECT_TRUE(noChildLeft());
}

TEST(VideoContainer, ForeignOutputAndAMissingHelperAreRefusedClearly) {
  TempDir dir;
  const std::string clip = writeClip(dir);
  {
    const DecoderOverride foreign(
        writeScript(dir, "foreign.sh", "head -c 200 /dev/zero | tr '\\0' 'x'"));
    const std::string message = errorMessageOf<VideoError>([&] { readVideo(clip); });
    EXPECT_NE(message.find(clip), std::string::npos) << message;
    EXPECT_NE(message.find("sent no valid header"), std::string::npos) << message;
  }
  {
    const DecoderOverride missing(dir.file("no-such-helper"));
    const std::string message = errorMessageOf<VideoError>([&] { readVideo(clip); });
    EXPECT_NE(message.find("MOTIONLAB_VIDEO_DECODER is not an executable file"), std::string::npos)
        << message;
  }
  EXPECT_TRUE(noChildLeft());
}
