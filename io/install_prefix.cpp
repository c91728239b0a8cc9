// executablePrefix (install_prefix.h).
#include "io/install_prefix.h"

#include <system_error>

namespace motionlab {

std::optional<std::filesystem::path> executablePrefix() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return std::nullopt;
  return executable.parent_path().parent_path();
}

}  // namespace motionlab
