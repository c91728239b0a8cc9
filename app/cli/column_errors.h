#pragma once
// The --by-column table of the CMU-35 reconstruction verbs (reconstruct, baseline): each
// missing column's share of the scaled error, split into a constant offset and the rest.
#include <ostream>
#include <vector>

#include "core/experiments/taylor_errors.h"

namespace motionlab::cli {

// Columns sorted by their share of SC, largest first, named as in the 59-dim representation.
void printColumnErrors(std::ostream& out, const std::vector<ColumnError>& columns);

}  // namespace motionlab::cli
