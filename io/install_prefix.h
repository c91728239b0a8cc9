#pragma once
// Where the running program is installed: the prefix above its bin/ folder, from which the
// bundled data (share/motionlab/data) and the video decoder helper (libexec/motionlab) are
// found next to an installed or relocated binary.
#include <filesystem>
#include <optional>

namespace motionlab {

// <prefix> of /proc/self/exe = <prefix>/bin/<program>; empty when it cannot be read.
std::optional<std::filesystem::path> executablePrefix();

}  // namespace motionlab
