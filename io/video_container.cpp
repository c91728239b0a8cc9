// Runs motionlab-video-decode on a video file and reads its stream (io/video_container.h):
// spawning with the pipe as the helper's stdout, reads with a stall timeout, checks of every
// record against the protocol before anything is allocated from it, and the helper's exit
// status (a signal names the crash) turned into VideoErrors naming the file.
#include "io/video_container.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>
#include <vector>

#include "io/install_prefix.h"
#include "io/video_decode_protocol.h"

extern char** environ;

namespace motionlab {
namespace {

namespace fs = std::filesystem;
namespace protocol = video_decode;

constexpr int kMaxSide = 16384;
// A helper that sends nothing for this long is stuck (a decoder loop on a damaged file).
constexpr int kStallMilliseconds = 60000;

bool isExecutableFile(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
}

std::string describeStatus(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    const char* name = ::strsignal(signal);
    return "was killed by signal " + std::to_string(signal) + " (" + (name ? name : "unknown") +
           ")";
  }
  if (WIFEXITED(status)) return "stopped with exit status " + std::to_string(WEXITSTATUS(status));
  return "stopped (wait status " + std::to_string(status) + ")";
}

}  // namespace

std::string videoDecoderPath() {
  if (const char* fromEnvironment = std::getenv("MOTIONLAB_VIDEO_DECODER");
      fromEnvironment && *fromEnvironment) {
    if (!isExecutableFile(fromEnvironment))
      throw VideoError(std::string(fromEnvironment) +
                       ": MOTIONLAB_VIDEO_DECODER is not an executable file");
    return fromEnvironment;
  }
  std::vector<fs::path> candidates;
  if (const std::optional<fs::path> prefix = executablePrefix())
    candidates.push_back(*prefix / MOTIONLAB_LIBEXEC_RELATIVE / "motionlab-video-decode");
  candidates.emplace_back(MOTIONLAB_BUILD_VIDEO_DECODER);
  candidates.emplace_back(MOTIONLAB_INSTALL_VIDEO_DECODER);
  for (const fs::path& candidate : candidates)
    if (isExecutableFile(candidate)) return candidate.string();
  throw VideoError("cannot find the video decoder helper motionlab-video-decode (looked in " +
                   candidates.front().parent_path().string() +
                   " and " MOTIONLAB_INSTALL_VIDEO_DECODER
                   "); set MOTIONLAB_VIDEO_DECODER to its path");
}

ContainerDecoder::ContainerDecoder(std::string path, bool probeOnly, int first, int last)
    : path_(std::move(path)), first_(first), last_(last) {
  const std::string decoder = videoDecoderPath();
  int pipeEnds[2];
  if (::pipe2(pipeEnds, O_CLOEXEC) != 0)
    throw VideoError(path_ +
                     ": cannot create a pipe to the video decoder: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeEnds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<std::string> arguments{decoder};
  if (probeOnly) {
    arguments.insert(arguments.end(), {"--probe", path_});
  } else {
    arguments.insert(arguments.end(),
                     {"--frames", std::to_string(first), std::to_string(last), path_});
  }
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const int spawned =
      ::posix_spawn(&pid_, decoder.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipeEnds[1]);
  if (spawned != 0) {
    ::close(pipeEnds[0]);
    pid_ = -1;
    throw VideoError(path_ + ": cannot start the video decoder " + decoder + ": " +
                     std::strerror(spawned));
  }
  fd_ = pipeEnds[0];
  try {
    readHeader(decoder);
  } catch (...) {
    // No destructor runs for a constructor that throws: reap the helper here.
    ::close(fd_);
    fd_ = -1;
    wait(true);
    throw;
  }
}

void ContainerDecoder::readHeader(const std::string& decoder) {
  protocol::Header raw{};
  if (!readExact(&raw, sizeof raw, true)) failStopped("before sending the file's header");
  if (std::memcmp(raw.magic, protocol::kMagic, sizeof raw.magic) != 0 ||
      (raw.opened != 0 && raw.opened != 1))
    throw VideoError(path_ + ": the video decoder " + decoder + " sent no valid header (" +
                     "a different version of motionlab-video-decode?)");
  header_.opened = raw.opened == 1;
  header_.fourcc = raw.fourcc, header_.frameCount = raw.frameCount;
  header_.width = raw.width, header_.height = raw.height, header_.fps = raw.fps;
}

ContainerDecoder::ContainerDecoder(std::string path, int streamFd, int first, int last)
    : path_(std::move(path)), first_(first), last_(last), fd_(streamFd) {
  try {
    readHeader("stream");
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

ContainerDecoder::~ContainerDecoder() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) wait(true);
}

bool ContainerDecoder::readExact(void* data, size_t size, bool endAllowed) {
  auto* bytes = static_cast<char*>(data);
  size_t got = 0;
  while (got < size) {
    pollfd readable{fd_, POLLIN, 0};
    const int ready = ::poll(&readable, 1, kStallMilliseconds);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0)
      throw VideoError(path_ + ": the video decoder sent nothing for " +
                       std::to_string(kStallMilliseconds / 1000) +
                       " s and was stopped (a damaged file?)");
    const ssize_t n = ::read(fd_, bytes + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw VideoError(path_ + ": reading from the video decoder: " + std::strerror(errno));
    if (n == 0) {
      if (got == 0 && endAllowed) return false;
      failStopped("in the middle of a record");
    }
    got += static_cast<size_t>(n);
  }
  return true;
}

void ContainerDecoder::failStopped(const std::string& during) {
  const int status = wait(false);
  const std::string frame =
      lastWholeFrame_ >= 0 ? " after frame " + std::to_string(lastWholeFrame_ + 1) : "";
  throw VideoError(path_ + ": the video decoder " + describeStatus(status) + " " + during + frame +
                   "; the file is damaged or holds data the system's FFmpeg cannot " +
                   "decode safely (MotionLab decodes video in a separate process, so it went on)");
}

int ContainerDecoder::wait(bool killFirst) {
  if (pid_ <= 0) return 0;
  if (killFirst) ::kill(pid_, SIGKILL);
  int status = 0;
  // The helper has closed its end of the pipe, so it is exiting; give it a few seconds.
  for (int tries = 0; tries < 500; ++tries) {
    const pid_t reaped = ::waitpid(pid_, &status, WNOHANG);
    if (reaped == pid_ || (reaped < 0 && errno != EINTR)) {
      pid_ = -1;
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  return status;
}

bool ContainerDecoder::next(cv::Mat& frame, int& index) {
  protocol::FrameRecord record{};
  if (!readExact(&record, sizeof record, true)) failStopped("before the end of the frames");
  if (record.index == protocol::kEndOfFrames) return false;
  const bool empty = record.rows == 0 && record.cols == 0;
  if (record.index <= lastIndex_ || record.index < first_ || (last_ >= 0 && record.index > last_) ||
      record.rows < 0 || record.rows > kMaxSide || record.cols < 0 || record.cols > kMaxSide ||
      (!empty && (record.rows == 0 || record.cols == 0)) ||
      (record.channels != 1 && record.channels != 3 && record.channels != 4))
    throw VideoError(path_ + ": the video decoder sent a frame record the protocol does not " +
                     "allow (frame " + std::to_string(record.index) + ", " +
                     std::to_string(record.cols) + "x" + std::to_string(record.rows) + "x" +
                     std::to_string(record.channels) + ")");
  lastIndex_ = record.index;
  index = record.index;
  if (empty) {
    frame.release();
    lastWholeFrame_ = record.index;
    return true;
  }
  // Grown as the bytes arrive (1 MiB at a time), so a record that claims a huge frame and
  // then ends costs nothing; the buffer's capacity is kept for the next frame.
  const size_t total = static_cast<size_t>(record.rows) * static_cast<size_t>(record.cols) *
                       static_cast<size_t>(record.channels);
  constexpr size_t kChunk = size_t{1} << 20;
  pixels_.clear();
  while (pixels_.size() < total) {
    const size_t got = pixels_.size();
    pixels_.resize(std::min(total, got + kChunk));
    readExact(pixels_.data() + got, pixels_.size() - got, false);
  }
  frame = cv::Mat(record.rows, record.cols, CV_8UC(record.channels), pixels_.data());
  lastWholeFrame_ = record.index;
  return true;
}

void ContainerDecoder::finish() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  const int status = wait(false);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
    throw VideoError(path_ + ": the video decoder " + describeStatus(status) +
                     " after sending the frames");
}

}  // namespace motionlab
