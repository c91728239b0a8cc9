#pragma once
// Saving without ever leaving a half-written file: write to a temporary file beside the
// target (created exclusively, mode 0600 until it is complete), flush and fsync it, then
// rename it over the target. On any failure, and on SIGINT / SIGTERM / SIGHUP while the
// process would die of them, the temporary is removed and the original file (if any) is
// untouched.
//
// Targets that are not regular files are never renamed over: a character device (/dev/null)
// or a FIFO is written directly, anything else (block device, socket) is refused. A symlink
// to a file replaces the file it points to and keeps the link.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace motionlab {

// Calls write(stream); throws ParseError(path, 0, ...) on I/O failure (naming the reason:
// empty path, directory, missing or read-only folder, disk full) and rethrows whatever write
// throws, in both cases leaving no file behind.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// Several files that belong together (an ASF and its AMC): every file is written to its
// temporary first, and only when all of them are complete are they renamed into place, so a
// failed write (disk full, bad data) replaces none of them.
struct AtomicOutput {
  std::string path;
  std::function<void(std::ostream&)> write;
};
void writeFilesAtomically(const std::vector<AtomicOutput>& outputs);

}  // namespace motionlab
