#pragma once
// Writing motion made by a model in the 59-dim CMU-35 representation (generated, sampled or
// reconstructed rows) back out as raw channels, AMC or BVH on the subject-35 skeleton.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/motion/cmu35_representation.h"
#include "core/motion/dataset.h"
#include "io/cmu35.h"

namespace motionlab {

// A trial of the benchmark: its 59-dim rows (in the train or test split) and its raw frames.
struct Cmu35Trial {
  std::string name;
  const Cmu35Gplvm59* split = nullptr;  // the split holding its rows
  size_t index = 0;                     // its sequence index within that split
  RowRange range;                       // its rows in split->values
  const Sequence* raw = nullptr;        // its 62 raw channels
};
// Throws std::invalid_argument naming the trials that exist when `name` is not one of them.
Cmu35Trial findCmu35Trial(const Cmu35Benchmark& benchmark, const Cmu35Gplvm59Split& split,
                          const std::string& name);

// The root of the trial's first raw frame (what its 59-dim rows are integrated from).
Cmu35RootState cmu35RootBefore(const Cmu35Trial& trial);

// Writes `newRows` (m x 59, original units) as motion continuing `trial`: the root position
// and heading are integrated from the trial's first raw frame through `precedingRows` (the
// real rows shown before the new ones; may be empty) and only the new frames are written.
// The format follows the extension: .csv (the 62 raw channels, degrees, with a header), .amc
// (with 35.asf) or .bvh (30 fps). Atomic; throws std::invalid_argument on other extensions.
void writeCmu35Motion(const std::string& path, const Cmu35Benchmark& benchmark,
                      const Cmu35Trial& trial, const Eigen::MatrixXd& precedingRows,
                      const Eigen::MatrixXd& newRows);

// Writes a predicted block of the reconstruction task (one row per frame, one column per
// entry of `columns`, radians) as CSV with a header naming those columns of `rows`. Atomic.
void writeCmu35BlockPrediction(const std::string& path, const Cmu35Gplvm59& rows,
                               const std::vector<int>& columns, const Eigen::MatrixXd& predicted);

}  // namespace motionlab
