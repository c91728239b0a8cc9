#pragma once
// Nearest-neighbour baselines of the CMU-35 missing-data benchmark
// (resources/data/cmu35/PREPROCESSING.md §5): every incomplete test frame takes its missing
// values from the training frame nearest to it in squared Euclidean distance on the present
// columns.
#include <Eigen/Core>
#include <vector>

#include "core/experiments/taylor_errors.h"

namespace motionlab {

// For every row of `queries`, the index of the row of `reference` nearest in squared
// Euclidean distance (ties go to the lowest index). Uses |a|^2 + |b|^2 - 2 a.b with matrix
// products, then re-checks the near-ties exactly. Throws std::invalid_argument if
// `reference` is empty, the column counts differ or a value is non-finite.
std::vector<int> nearestRows(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& queries);

// Where distances are measured (both on the present columns only):
enum class NeighbourSpace {
  Normalised,       // (Y - origBias) .* origScale, the demos' "NN"
  CentredOriginal,  // Y - origBias, i.e. normalised / origScale, the demos' "NN scaled"
};

constexpr int kCmu35FirstMissingRow = 62;  // frames 63..124 of the 124-frame test sequence

struct NearestNeighbourReconstruction {
  std::vector<int> neighbours;  // training row chosen for each incomplete test frame
  Eigen::MatrixXd predicted;    // incomplete frames x missing columns, original units (radians)
  Eigen::MatrixXd truth;        // the same block of the test data
  TaylorAngleErrors errors;     // taylorAngleErrors(truth, predicted, ...)
};

// Runs one baseline. `train` and `test` are rows of the 59-dim cmu35gplvm representation in
// original units; origBias / origScale come from `train` (columnNormalisation). Rows
// firstMissingRow.. of `test` are incomplete in `missingColumns` (0-based, angle columns, see
// taylorAngleErrors); `taylorScale` is Taylor's 59-entry scale vector. Throws
// std::invalid_argument on inconsistent sizes, an empty missing block, a missing column out
// of range, or no present column left.
NearestNeighbourReconstruction nearestNeighbourReconstruction(
    const Eigen::MatrixXd& train, const Eigen::MatrixXd& test,
    const std::vector<int>& missingColumns, const Eigen::VectorXd& taylorScale,
    NeighbourSpace space, int firstMissingRow = kCmu35FirstMissingRow);

}  // namespace motionlab
