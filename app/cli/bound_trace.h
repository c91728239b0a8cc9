#pragma once
// The `--trace BOUND.csv` file of the GP `train` verbs (CMU-35 and video): the bound after every
// evaluation, as CSV with the columns evaluation (1-based) and bound, written atomically.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "io/csv.h"

namespace motionlab::cli {

inline void writeBoundTraceCsv(const std::string& path, const std::vector<double>& boundTrace) {
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(boundTrace.size()), 2);
  for (size_t i = 0; i < boundTrace.size(); ++i)
    rows.row(static_cast<Eigen::Index>(i)) << static_cast<double>(i + 1), boundTrace[i];
  writeCsvFile(path, {"evaluation", "bound"}, rows);
}

}  // namespace motionlab::cli
