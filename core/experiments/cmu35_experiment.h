#pragma once
// The survey's Table 1 experiment on CMU subject 35: reconstruct frames 63..124 of trial
// 35_29 with the right leg (7 columns) or the upper body (30 columns) missing, scored with
// Taylor's scaled-space error (SC) and the RMS angle error (RA, degrees). Every method of the
// table is one function with the same signature, so the CLI, the GUI and the tests run them
// alike.
#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/experiments/taylor_errors.h"
#include "core/motion/cmu35_representation.h"
#include "core/numerics/optimizer.h"
#include "core/numerics/progress.h"

namespace motionlab {

struct Cmu35Problem {
  Cmu35Gplvm59 train;           // 2613 x 59 in 31 sequences
  Cmu35Gplvm59 test;            // 124 x 59 (35_29)
  Eigen::VectorXd taylorScale;  // 59, Taylor's layout
};

struct Cmu35BlockResult {
  double sc = 0.0;                   // Taylor scaled-space error
  double ra = 0.0;                   // RMS angle error, degrees
  Eigen::MatrixXd predicted;         // 62 x |missing| (frames 63..124), radians
  std::vector<ColumnError> columns;  // each missing column's share of the errors
};

struct Cmu35MethodResult {
  std::string method;
  Cmu35BlockResult leg, body;
  std::vector<int> activeDims;  // latent dimensions ARD kept (GP models)
  int latentDim = 0;            // before ARD
  double seconds = 0.0;
  std::string notes;
};

struct Cmu35RunOptions {
  bool quick = false;  // a short run for tests (fewer iterations / epochs)
  unsigned seed = 1;
  // GP rows: also fit the test trial's own output offset per column
  // (ReconstructionOptions::sequenceOffset); not part of the published protocol.
  bool sequenceOffset = false;
  // GP rows: train with each training trial's own offset (GpTrainingOptions::sequenceOffsets);
  // not part of the published models.
  bool trainingOffsets = false;
  // GP rows: the training optimiser (test-time optimisation is always L-BFGS).
  OptimiserMethod optimiser = OptimiserMethod::Lbfgs;
};

using Cmu35Method = std::function<Cmu35MethodResult(const Cmu35Problem&, const Cmu35RunOptions&,
                                                    ProgressObserver*)>;

// The rows of frames 63..124 (0-based 62..123) and the missing columns of a block.
constexpr int kCmu35FirstMissingFrame = 62;
std::vector<int> cmu35MissingColumns(const std::string& block);  // "leg" or "body"
// The test matrix with the block's entries from frame 63 on set to NaN.
Eigen::MatrixXd cmu35MaskedTest(const Cmu35Problem& problem, const std::vector<int>& columns);
// Scores a full 124 x 59 reconstruction of the test sequence on the block.
Cmu35BlockResult cmu35Score(const Cmu35Problem& problem, const std::vector<int>& columns,
                            const Eigen::MatrixXd& filledTest);

// Every method by name: nn, nn-scaled, gplvm3, gplvm4, gplvm5, bgplvm, vgpds-rbf,
// vgpds-matern, crbm.
const std::map<std::string, Cmu35Method>& cmu35Methods();

// The published figures (survey Table 1) for a method, if it has a row there.
struct Cmu35Published {
  std::string legSc, legRa, bodySc, bodyRa;
  std::string keptDims;
};
const std::map<std::string, Cmu35Published>& cmu35PublishedFigures();

// The CRBM row (implemented with the CRBM core: core/experiments/cmu35_crbm.cpp).
Cmu35MethodResult runCmu35Crbm(const Cmu35Problem& problem, const Cmu35RunOptions& options,
                               ProgressObserver* observer);

}  // namespace motionlab
