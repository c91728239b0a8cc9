#pragma once
// Error measures of the CMU-35 missing-data benchmark (resources/data/cmu35/PREPROCESSING.md
// §5, as in fgplvmTaylorAngleErrors / vargplvmTaylorAngleErrors).
#include <Eigen/Core>
#include <vector>

namespace motionlab {

struct TaylorAngleErrors {
  // Taylor scaled-space error: sum over frames and missing columns of
  // (E_deg * taylorScale[column + 9])^2, divided by the number of missing columns.
  double taylorScaled = 0.0;
  // RMS angle error in degrees: sqrt(mean of E_deg^2) over frames and missing columns.
  double rmsAngleDegrees = 0.0;
};

// `truth` and `predicted`: frames x |missingColumns| blocks of the 59-dim cmu35gplvm
// representation in its original units (radians); E = (truth - predicted) * 180 / pi.
// `missingColumns` are the 0-based columns (of the 59) the blocks hold, in block order; each
// must be one of the 50 angle columns (0..49), whose Taylor scale sits at column + 9 of the
// 59-entry `taylorScale` (Taylor's layout has 9 root dims first).
// Throws std::invalid_argument on mismatched sizes, an empty block, a repeated or non-angle
// column, or a non-finite value.
TaylorAngleErrors taylorAngleErrors(const Eigen::MatrixXd& truth, const Eigen::MatrixXd& predicted,
                                    const std::vector<int>& missingColumns,
                                    const Eigen::VectorXd& taylorScale);

}  // namespace motionlab
