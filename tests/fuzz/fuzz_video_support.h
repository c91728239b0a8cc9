#pragma once
// Shared by the two video fuzz targets (fuzz_video: raw frames, names and option parsers;
// fuzz_video_container: an AVI through OpenCV): each input becomes a file with the name the
// reader needs, and both readers run on it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "io/video.h"

namespace motionlab::fuzz {

inline std::string shmFolder() {
  return std::filesystem::is_directory("/dev/shm") ? "/dev/shm"
                                                   : std::filesystem::temp_directory_path().string();
}

// Writes `size` bytes to a per-process file with the given name and returns its path.
inline std::string writeNamed(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path =
      shmFolder() + "/motionlab_fuzz_video_" + std::to_string(::getpid()) + "_" + name;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) __builtin_trap();  // the harness itself is broken
  if (size > 0 && std::fwrite(data, 1, size, file) != size) __builtin_trap();
  std::fclose(file);
  return path;
}

// probeVideo and readVideo; a VideoError is the reader doing its job, a shape the reader's
// own header contradicts is a finding.
inline void readBoth(const std::string& path, const VideoReadOptions& options) {
  try {
    (void)probeVideo(path, options);
  } catch (const VideoError&) {
  }
  try {
    const VideoFrames frames = readVideo(path, options);
    if (frames.values.rows() != frames.frames() || frames.values.cols() != frames.pixelValues())
      __builtin_trap();
  } catch (const VideoError&) {
  }
}

}  // namespace motionlab::fuzz
