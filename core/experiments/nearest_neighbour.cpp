// Nearest-neighbour baselines of the CMU-35 missing-data benchmark (see nearest_neighbour.h).
#include "core/experiments/nearest_neighbour.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/motion/cmu35_representation.h"

namespace motionlab {

namespace {

Eigen::MatrixXd selectColumns(const Eigen::MatrixXd& values, const std::vector<int>& columns) {
  Eigen::MatrixXd result(values.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t k = 0; k < columns.size(); ++k)
    result.col(static_cast<Eigen::Index>(k)) = values.col(columns[k]);
  return result;
}

}  // namespace

std::vector<int> nearestRows(const Eigen::MatrixXd& reference, const Eigen::MatrixXd& queries) {
  if (reference.rows() == 0) throw std::invalid_argument("nearestRows: no reference rows");
  if (reference.cols() != queries.cols())
    throw std::invalid_argument("nearestRows: reference has " + std::to_string(reference.cols()) +
                                " columns, queries " + std::to_string(queries.cols()));
  if (!reference.allFinite() || !queries.allFinite())
    throw std::invalid_argument("nearestRows: non-finite value");

  const Eigen::VectorXd referenceNorms = reference.rowwise().squaredNorm();
  const Eigen::VectorXd queryNorms = queries.rowwise().squaredNorm();
  // distances(r, q) = |r|^2 + |q|^2 - 2 r.q; one column per query.
  Eigen::MatrixXd distances = -2.0 * (reference * queries.transpose());
  distances.colwise() += referenceNorms;
  distances.rowwise() += queryNorms.transpose();

  const double maxReferenceNorm = referenceNorms.maxCoeff();
  std::vector<int> nearest(static_cast<size_t>(queries.rows()));
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    const double approximateMin = distances.col(q).minCoeff();
    // The expansion's rounding error is a few ulps of |r|^2 + |q|^2; every row within that of
    // the minimum is re-measured directly.
    const double tolerance =
        1e-12 * (maxReferenceNorm + queryNorms(q)) + std::numeric_limits<double>::min();
    double best = std::numeric_limits<double>::infinity();
    int bestRow = -1;
    for (Eigen::Index r = 0; r < reference.rows(); ++r) {
      if (distances(r, q) > approximateMin + tolerance) continue;
      const double exact = (reference.row(r) - queries.row(q)).squaredNorm();
      if (exact < best) {
        best = exact;
        bestRow = static_cast<int>(r);
      }
    }
    nearest[static_cast<size_t>(q)] = bestRow;
  }
  return nearest;
}

NearestNeighbourReconstruction nearestNeighbourReconstruction(
    const Eigen::MatrixXd& train, const Eigen::MatrixXd& test,
    const std::vector<int>& missingColumns, const Eigen::VectorXd& taylorScale,
    NeighbourSpace space, int firstMissingRow) {
  if (train.cols() != test.cols())
    throw std::invalid_argument("nearestNeighbourReconstruction: train has " +
                                std::to_string(train.cols()) + " columns, test " +
                                std::to_string(test.cols()));
  if (firstMissingRow < 0 || firstMissingRow >= test.rows())
    throw std::invalid_argument("nearestNeighbourReconstruction: first missing row " +
                                std::to_string(firstMissingRow) + " is outside the " +
                                std::to_string(test.rows()) + " test rows");
  if (missingColumns.empty())
    throw std::invalid_argument("nearestNeighbourReconstruction: no missing columns");
  std::vector<bool> missing(static_cast<size_t>(train.cols()), false);
  for (const int column : missingColumns) {
    if (column < 0 || column >= train.cols())
      throw std::invalid_argument("nearestNeighbourReconstruction: missing column " +
                                  std::to_string(column) + " is out of range");
    if (missing[static_cast<size_t>(column)])
      throw std::invalid_argument("nearestNeighbourReconstruction: column " +
                                  std::to_string(column) + " listed twice");
    missing[static_cast<size_t>(column)] = true;
  }
  std::vector<int> present;
  for (Eigen::Index c = 0; c < train.cols(); ++c)
    if (!missing[static_cast<size_t>(c)]) present.push_back(static_cast<int>(c));
  if (present.empty())
    throw std::invalid_argument("nearestNeighbourReconstruction: every column is missing");

  const ColumnNormalisation normalisation = columnNormalisation(train);
  const Eigen::MatrixXd incomplete = test.bottomRows(test.rows() - firstMissingRow);
  Eigen::MatrixXd trainSpace;
  Eigen::MatrixXd testSpace;
  if (space == NeighbourSpace::Normalised) {
    trainSpace = normalisation.normalise(train);
    testSpace = normalisation.normalise(incomplete);
  } else {
    trainSpace = train.rowwise() - normalisation.bias;
    testSpace = incomplete.rowwise() - normalisation.bias;
  }

  NearestNeighbourReconstruction result;
  result.neighbours =
      nearestRows(selectColumns(trainSpace, present), selectColumns(testSpace, present));
  result.truth = selectColumns(incomplete, missingColumns);
  result.predicted.resize(incomplete.rows(), static_cast<Eigen::Index>(missingColumns.size()));
  for (Eigen::Index q = 0; q < incomplete.rows(); ++q)
    for (size_t k = 0; k < missingColumns.size(); ++k)
      result.predicted(q, static_cast<Eigen::Index>(k)) =
          train(result.neighbours[static_cast<size_t>(q)], missingColumns[k]);
  result.errors = taylorAngleErrors(result.truth, result.predicted, missingColumns, taylorScale);
  return result;
}

}  // namespace motionlab
