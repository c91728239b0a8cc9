// Atomic saving (see atomic_file.h): exclusive temporary files, rename into place, direct
// writes to devices and FIFOs, and removal of the temporaries when a signal ends the process.
#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <streambuf>

#include "io/parse_error.h"

namespace motionlab {

namespace fs = std::filesystem;

namespace {

// ---- an ostream over a file descriptor ----------------------------------------------------

class DescriptorBuffer : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  bool failed() const { return failed_; }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return drain() ? 0 : -1; }

 private:
  bool drain() {
    const char* data = pbase();
    size_t left = static_cast<size_t>(pptr() - pbase());
    while (left > 0 && !failed_) {
      const ssize_t written = ::write(fd_, data, left);
      if (written < 0 && errno == EINTR) continue;
      if (written <= 0) {
        failed_ = true;
        error_ = written < 0 ? errno : ENOSPC;
        break;
      }
      data += written;
      left -= static_cast<size_t>(written);
    }
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return !failed_;
  }

  int fd_;
  bool failed_ = false;
  int error_ = 0;
  std::array<char, 1 << 16> buffer_{};
};

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() { close(); }
  int get() const { return fd_; }
  int close() {
    if (fd_ < 0) return 0;
    const int result = ::close(fd_);
    fd_ = -1;
    return result;
  }

 private:
  int fd_;
};

// Runs write on the descriptor; throws ParseError naming path on a failed write or fsync.
void writeTo(int fd, const std::string& path, const std::function<void(std::ostream&)>& write,
             bool syncToDisk) {
  DescriptorBuffer buffer(fd);
  std::ostream out(&buffer);
  write(out);
  out.flush();
  if (buffer.failed() || !out)
    throw ParseError(path, 0,
                     std::string("write failed: ") +
                         (buffer.error() ? std::strerror(buffer.error()) : "stream error") +
                         (buffer.error() == ENOSPC ? " (disk full)" : ""));
  if (syncToDisk && ::fsync(fd) != 0 && errno != EINVAL && errno != EROFS)
    throw ParseError(path, 0, std::string("write failed: ") + std::strerror(errno));
}

// ---- removing temporaries when a signal ends the process ------------------------------------

// Paths of the temporaries being written, in fixed storage the signal handler can read: a
// slot is claimed by one writer, filled, then armed; the handler reads armed slots only.
constexpr size_t kSlots = 32, kMaxPath = 4096;
struct TemporarySlot {
  std::atomic<bool> claimed{false};
  std::atomic<bool> armed{false};
  char path[kMaxPath] = {};
};
std::array<TemporarySlot, kSlots> temporarySlots;

// Only signals whose action is the default (end the process) are taken over while a save is
// in progress: a program that handles one itself goes on and finishes the save.
constexpr std::array<int, 3> kCleanupSignals = {SIGINT, SIGTERM, SIGHUP};
std::array<struct sigaction, kCleanupSignals.size()> previousActions;
std::array<bool, kCleanupSignals.size()> installed{};
std::mutex installMutex;
int activeTemporaries = 0;

void removeTemporariesAndDie(int signal) {
  for (TemporarySlot& slot : temporarySlots)
    if (slot.armed.load()) ::unlink(slot.path);
  ::signal(signal, SIG_DFL);
  ::raise(signal);  // blocked until this handler returns, then ends the process as before
}

// Registers a temporary for removal on a fatal signal for as long as it lives.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(const std::string& path) : path_(path) {
    for (size_t s = 0; s < kSlots && path.size() < kMaxPath; ++s) {
      bool expected = false;
      TemporarySlot& slot = temporarySlots[s];
      if (!slot.claimed.compare_exchange_strong(expected, true)) continue;
      std::memcpy(slot.path, path.c_str(), path.size() + 1);
      slot.armed.store(true);
      slot_ = static_cast<int>(s);
      break;
    }
    const std::lock_guard<std::mutex> lock(installMutex);
    if (activeTemporaries++ == 0) {
      struct sigaction action {};
      action.sa_handler = removeTemporariesAndDie;
      sigemptyset(&action.sa_mask);
      for (size_t i = 0; i < kCleanupSignals.size(); ++i) {
        ::sigaction(kCleanupSignals[i], nullptr, &previousActions[i]);
        installed[i] =
            previousActions[i].sa_handler == SIG_DFL && !(previousActions[i].sa_flags & SA_SIGINFO);
        if (installed[i]) ::sigaction(kCleanupSignals[i], &action, nullptr);
      }
    }
  }
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;
  ~TemporaryGuard() {
    release();
    const std::lock_guard<std::mutex> lock(installMutex);
    if (--activeTemporaries == 0)
      for (size_t i = 0; i < kCleanupSignals.size(); ++i)
        if (installed[i]) ::sigaction(kCleanupSignals[i], &previousActions[i], nullptr);
  }
  // The temporary has been renamed into place (or removed): nothing to clean up.
  void release() {
    if (slot_ < 0) return;
    TemporarySlot& slot = temporarySlots[static_cast<size_t>(slot_)];
    slot.armed.store(false);
    slot.claimed.store(false);
    slot_ = -1;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

// ---- one output -----------------------------------------------------------------------------

mode_t defaultFileMode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

// One output being written: either a temporary beside the (resolved) target, or the target
// itself when it is a device or FIFO.
struct PendingOutput {
  std::string path;                           // as the caller named it, for messages
  fs::path target;                            // where the file ends up (a symlink's target)
  std::unique_ptr<TemporaryGuard> temporary;  // null for a direct write
};

void removeTemporary(PendingOutput& output) {
  if (!output.temporary) return;
  ::unlink(output.temporary->path().c_str());
  output.temporary.reset();
}

// Writes one output's content: into a fresh temporary, or straight into a device or FIFO.
PendingOutput prepare(const AtomicOutput& output) {
  const std::string& path = output.path;
  if (path.empty()) throw ParseError("\"\"", 0, "empty output file name");
  PendingOutput pending{path, fs::path(path), nullptr};
  struct stat info {};
  if (::stat(path.c_str(), &info) == 0) {
    if (S_ISDIR(info.st_mode)) throw ParseError(path, 0, "is a directory");
    if (S_ISCHR(info.st_mode) || S_ISFIFO(info.st_mode)) {
      // /dev/null, a terminal or a pipe: written as it is, never replaced. A FIFO without a
      // reader would block the open forever; O_NONBLOCK makes that an error instead.
      const int flags = O_WRONLY | O_CLOEXEC | (S_ISFIFO(info.st_mode) ? O_NONBLOCK : 0);
      Descriptor fd(::open(path.c_str(), flags));
      if (fd.get() < 0)
        throw ParseError(path, 0,
                         std::string("cannot open for writing: ") + std::strerror(errno) +
                             (errno == ENXIO ? " (a FIFO nobody reads)" : ""));
      if (S_ISFIFO(info.st_mode))
        ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
      writeTo(fd.get(), path, output.write, false);
      return pending;
    }
    if (!S_ISREG(info.st_mode))
      throw ParseError(path, 0, "is not a regular file (a block device or socket?); not replaced");
    std::error_code error;
    if (fs::is_symlink(fs::symlink_status(path, error))) {
      const fs::path resolved = fs::canonical(path, error);
      if (!error) pending.target = resolved;
    }
  }
  const fs::path folder =
      pending.target.has_parent_path() ? pending.target.parent_path() : fs::path(".");
  std::string name = (folder / (pending.target.filename().string() + ".tmpXXXXXX")).string();
  // mkstemp: O_CREAT | O_EXCL with mode 0600, so a planted file or symlink is never followed.
  Descriptor fd(::mkostemp(name.data(), O_CLOEXEC));
  if (fd.get() < 0)
    throw ParseError(
        path, 0,
        std::string("cannot create file: ") + std::strerror(errno) +
            (errno == ENOENT ? " (the folder does not exist)" : "") +
            (errno == EACCES || errno == EROFS ? " (the folder is not writable)" : ""));
  pending.temporary = std::make_unique<TemporaryGuard>(name);
  try {
    const mode_t mode =
        ::stat(pending.target.c_str(), &info) == 0 ? (info.st_mode & 07777) : defaultFileMode();
    ::fchmod(fd.get(), mode);
    writeTo(fd.get(), path, output.write, true);
    if (fd.close() != 0)
      throw ParseError(path, 0, std::string("write failed: ") + std::strerror(errno));
  } catch (...) {
    removeTemporary(pending);
    throw;
  }
  return pending;
}

void commit(PendingOutput& output) {
  if (!output.temporary) return;
  if (::rename(output.temporary->path().c_str(), output.target.c_str()) != 0) {
    const int error = errno;
    removeTemporary(output);
    throw ParseError(output.path, 0, std::string("cannot replace file: ") + std::strerror(error));
  }
  output.temporary.reset();
}

}  // namespace

void writeFilesAtomically(const std::vector<AtomicOutput>& outputs) {
  std::vector<PendingOutput> pending;
  pending.reserve(outputs.size());
  try {
    for (const AtomicOutput& output : outputs) pending.push_back(prepare(output));
    for (PendingOutput& output : pending) commit(output);
  } catch (...) {
    for (PendingOutput& output : pending) removeTemporary(output);
    throw;
  }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  writeFilesAtomically({AtomicOutput{path, write}});
}

}  // namespace motionlab
