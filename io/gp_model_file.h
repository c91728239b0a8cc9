#pragma once
// Saved GP models (GP-LVM, Bayesian GP-LVM, VGPDS): a versioned text file holding the training
// options, the training data and their sequences and time stamps, and everything the model
// learned, so that a loaded model predicts exactly as the saved one did.
#include <string>

#include "core/gp/gp_latent_model.h"

namespace motionlab {

// Version 2 added the training sequences' offsets (GpTrainingOptions::sequenceOffsets), version 3
// the training optimiser (GpTrainingOptions::optimiser), version 4 a closing checksum line over
// the content (io/checksum.h); older files still load, as models without offsets trained with
// L-BFGS (the only optimiser then), and without a checksum to verify.
constexpr int kGpModelFileVersion = 4;

// Atomic: a failed save leaves no partial file. `description` is free text (data set, command).
void saveGpModelFile(const std::string& path, const GpLatentModel& model,
                     const std::string& description = "");
// Throws ParseError naming the file and line for a damaged, truncated, foreign or newer file.
GpLatentModel loadGpModelFile(const std::string& path, std::string* description = nullptr);

}  // namespace motionlab
