#pragma once
// Value types that cross from the training worker thread to the GUI thread through queued
// signals. Everything here is copied (or shared immutably): the GUI never touches a model
// that a worker is still changing.
#include <Eigen/Core>
#include <QMetaType>
#include <QString>
#include <memory>
#include <string>
#include <vector>

#include "core/motion/cmu35_representation.h"
#include "core/motion/dataset.h"
#include "core/numerics/optimizer.h"

namespace motionlab {

class GpLatentModel;
struct Crbm;

enum class ModelFamily { Vgpds, BayesianGplvm, Gplvm, Crbm };
QString modelFamilyName(ModelFamily family);  // "VGPDS", "Bayesian GP-LVM", ...
bool isGpFamily(ModelFamily family);
// How the form names one of vgpdsTimeKernelChoices(): "RBF", "Matern 3/2", ...
QString timeKernelLabel(const std::string& name);

// What the dashboard's form holds. Defaults follow the papers (GP: Q 9, M 100) and
// `motionlab-cli train` (CRBM: order 6, 400 epochs, 150 hidden units, CD-1, the best
// checkpoint by rollout; the form ticks "walks only" for it).
struct TrainingSettings {
  ModelFamily family = ModelFamily::Vgpds;
  int maxSequences = 0;  // the first N training sequences; 0 = all
  // Only the training sequences labelled "walk": a walk model, as `motionlab-cli train
  // --trials walks`. The form ticks it for the CRBM (the CLI's default) and, for VGPDS, starts
  // the periodic time kernel's period at the walks' stride (core/physics/walk_gait.h).
  bool walksOnly = false;
  unsigned seed = 1;
  // GP family
  int latentDim = 9;
  int inducing = 100;
  int iterations = 300;
  int fixedBetaIterations = 50;
  int snapshotEvery = 5;  // iterations between live updates of the latent view and plots
  // Each training sequence's own constant offset per channel (GpTrainingOptions::
  // sequenceOffsets): the latent space keeps what the sequences share, not their postures.
  bool sequenceOffsets = false;
  // L-BFGS, or the original toolboxes' scaled conjugate gradient (GpTrainingOptions::optimiser).
  OptimiserMethod optimiser = OptimiserMethod::Lbfgs;
  // VGPDS: the temporal prior's kernel (rbf, matern32, matern52, periodic or rbf+periodic);
  // bias and white are added, as `motionlab-cli train --time-kernel` does.
  std::string timeKernel = "rbf";
  // CRBM
  int order = 6;  // `motionlab-cli train`'s: with 3, generated walks lose their swing
  int hidden = 150;
  int cdSteps = 1;
  bool persistent = false;  // plain CD-1, as `motionlab-cli train` (its walks are measured)
  // Epochs per checkpoint scored by a 20 s rollout (core/rbm/crbm_selection.h); the best one
  // is kept when the run ends, as `motionlab-cli train` does (0: the last epoch is kept).
  int crbmSelectEvery = 25;
  int epochs = 400;  // `motionlab-cli train`'s (the best checkpoint by rollout is kept)
  int batchSize = 100;
  double learningRate = 1e-3;
  int aisEveryEpochs = 10;  // 0: no AIS estimate
  int aisChains = 16;
  int aisTransitions = 300;
};

// The data a model is trained on, in the model's representation, with what is needed to map
// model output back to the raw channels of the data set for the skeleton view.
struct TrainingData {
  std::string datasetName;
  Eigen::MatrixXd rows;              // N x D, all training sequences stacked
  std::vector<RowRange> ranges;      // rows of each training sequence
  Eigen::VectorXd times;             // per row
  std::vector<std::string> names;    // per training sequence
  std::vector<std::string> labels;   // per training sequence: "walk", "jog" or ""
  std::vector<int> datasetSequence;  // per training sequence: its index in the Dataset
  std::vector<Sequence> heldOut;     // model representation (CRBM held-out monitor and AIS)
  // CMU-35 59-column representation: row r of a sequence is raw frame r + 1.
  bool cmu35 = false;
  Eigen::VectorXd constantChannelValues;
  int rawFrameOffset = 0;  // raw frame of row 0 of each sequence

  int sequenceCount() const { return static_cast<int>(ranges.size()); }
  // The training sequences as Sequence values (CRBM input).
  std::vector<Sequence> sequences() const;
};

// A GP model while its one fit() runs (taken from the optimiser's observer on the worker
// thread every TrainingSettings::snapshotEvery iterations), or when it has ended.
struct GpSnapshot {
  int iteration = 0;  // iterations done so far
  int totalIterations = 0;
  // The bound after each iteration since the previous snapshot: newBounds[i] belongs to
  // iteration firstBoundIteration + i (the initial snapshot holds the bound at iteration 0).
  std::vector<double> newBounds;
  int firstBoundIteration = 0;
  double iterationsPerSecond = 0.0;
  int optimiserRuns = 0;      // optimiser starts so far: one per phase of the single fit() call
  bool final = false;         // the last snapshot of a run (finished, cancelled or stopped)
  QString stopReason;         // final: why fit() ended ("iterations", "converged", ...)
  Eigen::MatrixXd means;      // N x Q
  Eigen::MatrixXd variances;  // N x Q (zeros for the GP-LVM)
  Eigen::VectorXd ardWeights;
  double noisePrecision = 0.0;
  std::shared_ptr<const GpLatentModel> model;  // an immutable copy, for decoding poses
  std::shared_ptr<const TrainingData> data;
};

// One CRBM epoch.
struct CrbmEpochUpdate {
  int epoch = 0;
  int totalEpochs = 0;
  double reconstructionError = 0.0;
  double trainFreeEnergy = 0.0;
  double heldOutFreeEnergy = 0.0;  // NaN without held-out data
  double epochsPerSecond = 0.0;
  std::shared_ptr<const Crbm> model;  // an immutable copy
  std::shared_ptr<const TrainingData> data;
  // Only in the update of the checkpoint kept at the end: its rollout score.
  double rolloutError = 0.0;
};

// A held-out log-likelihood estimate (AIS), mean per frame with its +/- 3 sigma band.
struct AisUpdate {
  int epoch = 0;
  double meanLogLikelihood = 0.0;
  double low = 0.0;
  double high = 0.0;
  double seconds = 0.0;
};

}  // namespace motionlab

Q_DECLARE_METATYPE(motionlab::GpSnapshot)
Q_DECLARE_METATYPE(motionlab::CrbmEpochUpdate)
Q_DECLARE_METATYPE(motionlab::AisUpdate)
