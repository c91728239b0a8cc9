#pragma once
// Finding the bundled data and opening any supported data source as a Dataset.
#include <string>

#include "core/motion/dataset.h"

namespace motionlab {

// The folder holding the bundled data sets: $MOTIONLAB_DATA_DIR if set, else the installed
// share/motionlab/data, else the source tree's resources/data. Throws ParseError if none exists.
std::string bundledDataDirectory();

// "cmu35" (the bundled benchmark, raw 62 channels), or a file: .bvh, .csv (numeric, header
// line), .asf (skeleton only, no frames), .amc (needs skeletonPath, an .asf).
// Throws ParseError naming the file (and line) on bad input.
Dataset openDataset(const std::string& nameOrPath, const std::string& skeletonPath = "");

}  // namespace motionlab
