#pragma once
// Shared by the libFuzzer targets: the parsers read files, so each input is written to one
// per-process file (in /dev/shm when there is one) and the parser is run on that path.
// Only crashes, sanitizer reports, timeouts and memory blow-ups are findings: a ParseError or
// std::invalid_argument is the parser doing its job.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace motionlab::fuzz {

inline std::string inputPath(const std::string& extension) {
  const std::filesystem::path folder = std::filesystem::is_directory("/dev/shm")
                                           ? "/dev/shm"
                                           : std::filesystem::temp_directory_path();
  return (folder / ("motionlab_fuzz_" + std::to_string(::getpid()) + extension)).string();
}

// Writes the input to the per-process file and returns its path.
inline const std::string& writeInput(const uint8_t* data, size_t size,
                                     const std::string& extension) {
  static const std::string path = inputPath(extension);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) __builtin_trap();  // the harness itself is broken
  if (size > 0 && std::fwrite(data, 1, size, file) != size) __builtin_trap();
  std::fclose(file);
  return path;
}

}  // namespace motionlab::fuzz
