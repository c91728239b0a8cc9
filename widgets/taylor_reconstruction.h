#pragma once
// The CMU-35 missing-data task (survey Table 1: frames 63..124 of 35_29 with the right leg or
// the upper body missing, scored with Taylor's SC and RA) as the window runs it: with a model
// the window holds (a GP model or a CRBM, as `motionlab-cli reconstruct --model` does) or as
// a row of the table (core's cmu35Methods(), as `motionlab-cli reproduce cmu35 --methods`
// does), and the result decoded to raw channels for the skeleton. Only composes core and io
// calls; runs on any thread (the panel runs it on the pool).
#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/experiments/cmu35_experiment.h"
#include "core/motion/skeleton.h"

namespace motionlab {

class GpLatentModel;
class ProgressObserver;
struct Crbm;

// The benchmark's problem (the 59-dim training and test rows, Taylor's scales) with what the
// skeleton needs: 35.asf and the raw frame of 35_29 before its first row.
struct TaylorTask {
  Cmu35Problem problem;
  AsfSkeleton skeleton;
  Cmu35RootState firstRoot;
};
// Reads the bundled benchmark (io/cmu35.h). Throws std::runtime_error naming what is wrong.
std::shared_ptr<const TaylorTask> loadTaylorTask();

enum class TaylorSource { GpModel, Crbm, TableMethod };

struct TaylorRequest {
  TaylorSource source = TaylorSource::TableMethod;
  std::shared_ptr<const GpLatentModel> gp;  // GpModel: 59 outputs
  std::shared_ptr<const Crbm> crbm;         // Crbm: 59 Gaussian inputs
  std::string method = "nn";                // TableMethod: a key of cmu35Methods()
  bool quick = false;                       // TableMethod: the --quick schedule
  std::string block = "leg";                // "leg" or "body"
  int testIterations = 150;                 // GpModel: test-time optimiser iterations
};

struct TaylorOutcome {
  bool cancelled = false;
  Cmu35BlockResult score;            // SC, RA, the predicted block and its columns
  Eigen::MatrixXd filled;            // 124 x 59: the test rows with the block's frames filled
  Eigen::MatrixXd truthRaw;          // 124 x 62 raw channels (degrees) of the test rows
  Eigen::MatrixXd reconstructedRaw;  // 124 x 62 of `filled`
  std::string notes;                 // what ran ("150 test iterations", a method's notes)
};

// Runs the request on the task. Throws std::invalid_argument for a model that does not fit
// the task (not 59 outputs / inputs, no model, an unknown method or block); a cancel request
// seen by the observer ends it early with cancelled set and nothing scored.
TaylorOutcome runTaylorReconstruction(const TaylorTask& task, const TaylorRequest& request,
                                      ProgressObserver* observer = nullptr);

// The test rows with `predicted` (frames 63..124, the block's columns) written in.
Eigen::MatrixXd fillTestBlock(const Cmu35Problem& problem, const std::vector<int>& columns,
                              const Eigen::MatrixXd& predicted);

}  // namespace motionlab
