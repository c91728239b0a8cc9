// The --by-column table of the CMU-35 reconstruction verbs (see column_errors.h).
#include "column_errors.h"

#include <algorithm>
#include <iomanip>

#include "core/motion/cmu35_representation.h"

namespace motionlab::cli {

void printColumnErrors(std::ostream& out, const std::vector<ColumnError>& columns) {
  std::vector<ColumnError> sorted = columns;
  std::stable_sort(sorted.begin(), sorted.end(), [](const ColumnError& a, const ColumnError& b) {
    return a.taylorScaled > b.taylorScaled;
  });
  const std::vector<std::string>& names = cmu35Gplvm59ColumnNames();
  double total = 0.0, offset = 0.0;
  for (const ColumnError& c : columns) {
    total += c.taylorScaled;
    offset += c.offsetScaled;
  }
  out << "by column (share of SC; offset = the part a constant error gives; degrees):\n"
      << std::left << std::setw(8) << "column" << std::setw(20) << "name" << std::right
      << std::setw(9) << "SC" << std::setw(9) << "offset" << std::setw(11) << "mean err"
      << std::setw(9) << "RMS"
      << "\n";
  out << std::fixed;
  for (const ColumnError& c : sorted)
    out << std::left << std::setw(8) << (c.column + 1) << std::setw(20)
        << names.at(static_cast<size_t>(c.column)) << std::right << std::setprecision(4)
        << std::setw(9) << c.taylorScaled << std::setw(9) << c.offsetScaled << std::setprecision(3)
        << std::setw(11) << c.meanErrorDegrees << std::setw(9) << c.rmsDegrees << "\n";
  out << std::setprecision(4) << "total SC " << total << ", of which constant offsets " << offset
      << "\n";
}

}  // namespace motionlab::cli
