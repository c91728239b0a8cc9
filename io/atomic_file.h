#pragma once
// Saving without ever leaving a half-written file: write to a temporary file beside the
// target, flush, then rename over it. On any failure the temporary is removed and the
// original file (if any) is untouched.
#include <functional>
#include <ostream>
#include <string>

namespace motionlab {

// Calls write(stream); throws ParseError(path, 0, ...) on I/O failure and rethrows whatever
// write throws, in both cases leaving no file behind.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace motionlab
