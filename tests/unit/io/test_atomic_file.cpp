// Atomic saving (io/atomic_file.h): devices and FIFOs are written, never replaced; symlinks
// and file modes survive; a pair is written both-or-neither; a signal during a save leaves
// no temporary behind; and the reader side refuses FIFOs and directories without blocking.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>
#include "test_support.h"

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/parse_error.h"
#include "io/text_reader.h"

using namespace motionlab;
namespace fs = std::filesystem;

namespace {

using AtomicTempDir = motionlab::test_support::TempDir;

std::string contentOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

auto writes(const std::string& text) {
  return [text](std::ostream& out) { out << text; };
}

std::string messageOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const ParseError& error) {
    return error.what();
  }
  return "(no error)";
}

}  // namespace

TEST(AtomicFile, ReplacesAFileAndLeavesNoTemporary) {
  const AtomicTempDir dir;
  writeFileAtomically(dir.file("a.txt"), writes("first"));
  writeFileAtomically(dir.file("a.txt"), writes("second"));
  EXPECT_EQ(contentOf(dir.file("a.txt")), "second");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, NewFilesGetTheUmaskModeAndReplacedFilesKeepTheirs) {
  const AtomicTempDir dir;
  const mode_t previous = ::umask(022);
  writeFileAtomically(dir.file("new.txt"), writes("x"));
  ::umask(previous);
  struct stat info {};
  ASSERT_EQ(::stat(dir.file("new.txt").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0644u);  // not the temporary's 0600
  ASSERT_EQ(::chmod(dir.file("new.txt").c_str(), 0640), 0);
  writeFileAtomically(dir.file("new.txt"), writes("y"));
  ASSERT_EQ(::stat(dir.file("new.txt").c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0640u);
}

TEST(AtomicFile, DevicesAreWrittenDirectlyNeverReplaced) {
  writeFileAtomically("/dev/null", writes("discarded"));
  struct stat info {};
  ASSERT_EQ(::stat("/dev/null", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode)) << "/dev/null was replaced by a regular file";
  // /dev/full fails every write with ENOSPC: the error says so.
  const std::string message = messageOf([] { writeFileAtomically("/dev/full", writes("x")); });
  EXPECT_NE(message.find("/dev/full"), std::string::npos) << message;
  EXPECT_NE(message.find("disk full"), std::string::npos) << message;
  ASSERT_EQ(::stat("/dev/full", &info), 0);
  EXPECT_TRUE(S_ISCHR(info.st_mode));
}

TEST(AtomicFile, AFifoWithoutReaderIsAnErrorNotAHangAndStaysAFifo) {
  const AtomicTempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string message = messageOf([&] { writeFileAtomically(fifo, writes("x")); });
  EXPECT_NE(message.find("FIFO nobody reads"), std::string::npos) << message;
  struct stat info {};
  ASSERT_EQ(::stat(fifo.c_str(), &info), 0);
  EXPECT_TRUE(S_ISFIFO(info.st_mode));
  EXPECT_EQ(dir.names(), std::vector<std::string>{"pipe"});
}

TEST(AtomicFile, ASymlinkKeepsPointingAtTheReplacedFile) {
  const AtomicTempDir dir;
  writeFileAtomically(dir.file("real.txt"), writes("old"));
  fs::create_symlink(dir.file("real.txt"), dir.file("link.txt"));
  writeFileAtomically(dir.file("link.txt"), writes("new"));
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(contentOf(dir.file("real.txt")), "new");
}

TEST(AtomicFile, EmptyNamesDirectoriesAndMissingFoldersGiveClearErrors) {
  const AtomicTempDir dir;
  EXPECT_NE(messageOf([] { writeFileAtomically("", writes("x")); }).find("empty output file name"),
            std::string::npos);
  const std::string folder = dir.file("sub");
  fs::create_directory(folder);
  const std::string isDirectory = messageOf([&] { writeFileAtomically(folder, writes("x")); });
  EXPECT_NE(isDirectory.find("sub: is a directory"), std::string::npos) << isDirectory;
  const std::string missing =
      messageOf([&] { writeFileAtomically(dir.file("no/such/x.txt"), writes("x")); });
  EXPECT_NE(missing.find("x.txt: cannot create file"), std::string::npos) << missing;
  EXPECT_NE(missing.find("does not exist"), std::string::npos) << missing;
}

TEST(AtomicFile, AFailingWriterLeavesTheOldFileAndNoTemporary) {
  const AtomicTempDir dir;
  writeFileAtomically(dir.file("a.txt"), writes("old"));
  EXPECT_THROW(writeFileAtomically(dir.file("a.txt"),
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("writer failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(contentOf(dir.file("a.txt")), "old");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"a.txt"});
}

TEST(AtomicFile, APairIsWrittenBothOrNeither) {
  const AtomicTempDir dir;
  writeFilesAtomically(
      {{dir.file("m.asf"), writes("asf 1")}, {dir.file("m.amc"), writes("amc 1")}});
  EXPECT_EQ(contentOf(dir.file("m.asf")), "asf 1");
  EXPECT_EQ(contentOf(dir.file("m.amc")), "amc 1");
  // The second file fails (as on a full disk): the first must not have been replaced.
  EXPECT_THROW(writeFilesAtomically(
                   {{dir.file("m.asf"), writes("asf 2")},
                    {dir.file("m.amc"), [](std::ostream&) { throw std::runtime_error("full"); }}}),
               std::runtime_error);
  EXPECT_EQ(contentOf(dir.file("m.asf")), "asf 1");
  EXPECT_EQ(contentOf(dir.file("m.amc")), "amc 1");
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"m.amc", "m.asf"}));
}

// A process killed by SIGTERM or SIGINT in the middle of a save leaves neither the target
// nor the temporary behind (the death test runs the save in a child process).
TEST(AtomicFileDeathTest, ASignalDuringASaveRemovesTheTemporary) {
  for (const int signal : {SIGTERM, SIGINT}) {
    const AtomicTempDir dir;
    const std::string target = dir.file("out.model");
    EXPECT_EXIT(
        {
          writeFileAtomically(target, [signal](std::ostream& out) {
            out << std::string(1 << 20, 'x');
            out.flush();
            ::raise(signal);
          });
        },
        ::testing::KilledBySignal(signal), "");
    EXPECT_TRUE(dir.names().empty()) << dir.names().front();
  }
}

TEST(TextReader, RefusesDirectoriesAndFifosWithoutBlocking) {
  const AtomicTempDir dir;
  fs::create_directory(dir.file("folder"));
  EXPECT_NE(messageOf([&] { TextReader reader(dir.file("folder")); }).find("is a directory"),
            std::string::npos);
  const std::string fifo = dir.file("pipe.bvh");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(messageOf([&] { TextReader reader(fifo); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { TextReader reader(""); }).find("empty file name"), std::string::npos);
}
