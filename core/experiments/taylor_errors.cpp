// Error measures of the CMU-35 missing-data benchmark (see taylor_errors.h).
#include "core/experiments/taylor_errors.h"

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "core/motion/rotation.h"

namespace motionlab {

namespace {
constexpr int kTaylorRootDims = 9;
constexpr int kAngleColumns = 50;
}  // namespace

TaylorAngleErrors taylorAngleErrors(const Eigen::MatrixXd& truth, const Eigen::MatrixXd& predicted,
                                    const std::vector<int>& missingColumns,
                                    const Eigen::VectorXd& taylorScale) {
  if (truth.rows() != predicted.rows() || truth.cols() != predicted.cols())
    throw std::invalid_argument("taylorAngleErrors: truth is " + std::to_string(truth.rows()) +
                                "x" + std::to_string(truth.cols()) + ", prediction " +
                                std::to_string(predicted.rows()) + "x" +
                                std::to_string(predicted.cols()));
  if (truth.size() == 0) throw std::invalid_argument("taylorAngleErrors: empty block");
  if (static_cast<Eigen::Index>(missingColumns.size()) != truth.cols())
    throw std::invalid_argument("taylorAngleErrors: " + std::to_string(missingColumns.size()) +
                                " missing column indices for a block of " +
                                std::to_string(truth.cols()) + " columns");
  if (taylorScale.size() != kTaylorRootDims + kAngleColumns)
    throw std::invalid_argument("taylorAngleErrors: Taylor's scale has " +
                                std::to_string(taylorScale.size()) + " entries, expected 59");
  std::set<int> seen;
  for (const int column : missingColumns) {
    if (column < 0 || column >= kAngleColumns)
      throw std::invalid_argument(
          "taylorAngleErrors: column " + std::to_string(column) +
          " is not one of the 50 angle columns (0..49), which alone have a Taylor scale");
    if (!seen.insert(column).second)
      throw std::invalid_argument("taylorAngleErrors: column " + std::to_string(column) +
                                  " listed twice");
  }
  if (!truth.allFinite() || !predicted.allFinite())
    throw std::invalid_argument(
        "taylorAngleErrors: non-finite value in the truth or the prediction");

  const Eigen::MatrixXd errorDegrees = (truth - predicted) * (180.0 / kPi);
  Eigen::RowVectorXd scale(truth.cols());
  for (Eigen::Index k = 0; k < truth.cols(); ++k)
    scale(k) = taylorScale(missingColumns[static_cast<size_t>(k)] + kTaylorRootDims);

  TaylorAngleErrors result;
  result.taylorScaled = (errorDegrees.array().rowwise() * scale.array()).square().sum() /
                        static_cast<double>(truth.cols());
  result.rmsAngleDegrees = std::sqrt(errorDegrees.array().square().mean());
  const double frames = static_cast<double>(truth.rows());
  for (Eigen::Index k = 0; k < truth.cols(); ++k) {
    ColumnError c;
    c.column = missingColumns[static_cast<size_t>(k)];
    const double weight = scale(k) * scale(k) / static_cast<double>(truth.cols());
    c.taylorScaled = errorDegrees.col(k).squaredNorm() * weight;
    c.meanErrorDegrees = errorDegrees.col(k).mean();
    c.offsetScaled = frames * c.meanErrorDegrees * c.meanErrorDegrees * weight;
    c.rmsDegrees = std::sqrt(errorDegrees.col(k).squaredNorm() / frames);
    result.columns.push_back(c);
  }
  return result;
}

}  // namespace motionlab
