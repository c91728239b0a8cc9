#pragma once
// The CMU subject-35 walk/jog benchmark as shipped in resources/data/cmu35 (see its
// SOURCE.md and PREPROCESSING.md).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/motion/dataset.h"
#include "core/motion/skeleton.h"

namespace motionlab {

struct Cmu35Benchmark {
  AsfSkeleton skeleton;                   // 35.asf
  std::vector<std::string> channelNames;  // the 62 raw channels ("root.TX", ..., "rthumb.rz")
  std::vector<Sequence> train;  // 31 sequences, raw 62 channels at 30 fps, in the benchmark's order
  std::vector<Sequence> test;   // 35_18 (jog) then 35_29 (walk)
  Eigen::VectorXd taylorScale;  // 59 entries, Taylor's layout
  Eigen::VectorXd taylorBias;   // 59 entries
};

// Reads the CSV exports and 35.asf from `dataDirectory` (default: bundledDataDirectory() +
// "/cmu35"). Sequence labels: {"walk"} or {"jog"} plus {"train"} or {"test"}.
Cmu35Benchmark loadCmu35(const std::string& dataDirectory = "");

// The raw benchmark as one Dataset (33 sequences, train then test, 62 channels, 30 fps,
// with the ASF skeleton).
Dataset cmu35Dataset(const Cmu35Benchmark& benchmark);

}  // namespace motionlab
