#pragma once
// Error measures of the CMU-35 missing-data benchmark (resources/data/cmu35/PREPROCESSING.md
// §5, as in fgplvmTaylorAngleErrors / vargplvmTaylorAngleErrors).
#include <Eigen/Core>
#include <vector>

namespace motionlab {

// One missing column's share of the errors, for finding where a reconstruction goes wrong.
struct ColumnError {
  int column = 0;                 // 0-based, of the 59
  double taylorScaled = 0.0;      // its term of the total: the columns' terms sum to it
  double offsetScaled = 0.0;      // the part of that term a constant error would give (the
                                  // column's mean error over the frames); the rest varies
  double meanErrorDegrees = 0.0;  // mean of E_deg over the frames
  double rmsDegrees = 0.0;        // sqrt(mean of E_deg^2) over the frames
};

struct TaylorAngleErrors {
  // Taylor scaled-space error: sum over frames and missing columns of
  // (E_deg * taylorScale[column + 9])^2, divided by the number of missing columns.
  double taylorScaled = 0.0;
  // RMS angle error in degrees: sqrt(mean of E_deg^2) over frames and missing columns.
  double rmsAngleDegrees = 0.0;
  std::vector<ColumnError> columns;  // in block order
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
