#include "io/atomic_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "io/parse_error.h"

namespace motionlab {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (fs::is_directory(target)) throw ParseError(path, 0, "is a directory");
  std::random_device device;
  const fs::path temporary = target.parent_path() / (target.filename().string() + ".tmp" +
                                                     std::to_string(device() % 1000000));
  try {
    {
      std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
      if (!out)
        throw ParseError(path, 0, "cannot create file (does the folder exist and is it writable?)");
      write(out);
      out.flush();
      if (!out) throw ParseError(path, 0, "write failed (disk full?)");
    }
    std::error_code error;
    fs::rename(temporary, target, error);
    if (error) throw ParseError(path, 0, "cannot replace file: " + error.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
}

}  // namespace motionlab
