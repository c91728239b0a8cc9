#pragma once
// CRBM and conditional-DBN model files: the core's versioned text format, written atomically,
// with every failure reported as a ParseError naming the file.
#include <string>

#include "core/rbm/conditional_dbn.h"
#include "core/rbm/crbm.h"

namespace motionlab {

void saveCrbmFile(const std::string& path, const Crbm& crbm);
Crbm loadCrbmFile(const std::string& path);  // ParseError: missing, damaged or newer-version file
void saveConditionalDbnFile(const std::string& path, const ConditionalDbn& dbn);
ConditionalDbn loadConditionalDbnFile(const std::string& path);

}  // namespace motionlab
