#pragma once
// Gaussian-process latent variable models sharing one sparse variational machinery:
//  - Gplvm:          MAP latent points with a N(0, I) prior, sparse (DTC-variational) bound,
//                    i.e. the Bayesian bound with the latent variances pinned at 0;
//  - BayesianGplvm:  q(X) = prod N(mu_n, diag S_n), KL to N(0, I) (Titsias & Lawrence 2010);
//  - Vgpds:          a GP prior over time per latent dimension with the reparameterised q(X)
//                    (Damianou, Titsias & Lawrence 2011; see temporal_prior.h).
// The data term is the VarDTC bound (vardtc.h) on the psi statistics (psi_statistics.h).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/gp/kernel.h"
#include "core/gp/temporal_prior.h"
#include "core/gp/vardtc.h"
#include "core/motion/cmu35_representation.h"  // RowRange
#include "core/numerics/optimizer.h"
#include "core/numerics/progress.h"

namespace motionlab {

struct DataGram;  // vardtc_gram.h

enum class LatentModelKind { Gplvm, BayesianGplvm, Vgpds };
std::string latentModelName(LatentModelKind kind);  // "gplvm", "bgplvm", "vgpds"
LatentModelKind parseLatentModelKind(const std::string& name);
// The time kernels the CLI and the GUI offer for VGPDS, each used with + bias + white (any sum
// of kernels with a time gradient works in GpTrainingOptions::timeKernel): rbf, matern32,
// matern52, periodic, rbf+periodic.
const std::vector<std::string>& vgpdsTimeKernelChoices();
std::string vgpdsTimeKernel(const std::string& choice);  // choice + "+bias+white"

struct GpTrainingOptions {
  LatentModelKind kind = LatentModelKind::Vgpds;
  int latentDim = 9;
  int inducing = 100;
  std::string kernel = "rbf+white";           // mapping kernel (psi statistics must exist)
  std::string timeKernel = "rbf+bias+white";  // VGPDS only
  bool learnTimeKernel = true;  // VGPDS: learn the time kernel (its signal variance stays fixed)
  int iterations = 300;
  int fixedBetaIterations = 50;  // first phase with beta and the signal variance fixed
  OptimiserMethod optimiser = OptimiserMethod::Lbfgs;  // training only (test time: L-BFGS)
  unsigned seed = 1;
  double signalToNoise = 100.0;  // initial var(Y) * beta
  double initialVariance = 0.5;  // Bayesian GP-LVM: initial S
  double medianS = 0.18;         // VGPDS: lambda calibrated so that median(S) is this
  double whiteVariance = 0.135;  // initial white-noise variance of the mapping kernel
  double timeBiasVariance = 0.135;
  double timeWhiteVariance = 0.135;
  // 0: as the original demo: RBF 30 / range(t of the last sequence)^2, Matern length scale 1 s
  double timeInverseWidth = 0;
  // VGPDS: the starting period of a periodic time kernel, in time units (0: the kernel's 1).
  // A walk's stride (about 1.6 units of the CMU-35 time axis) lies far from 1, and a period
  // started there stays where it started (docs/BENCHMARKS.md, gait).
  double timePeriod = 0;
  // Random effects: every training sequence s gets its own constant output offset b_s (one
  // value per column, added to all its frames): y = f(x) + b_s + noise, b_s ~ N(0, diag v),
  // v the spread of the sequences' means (sequenceOffsetPriorVariance), MAP-fitted with the
  // rest. The mapping then models what the sequences share, not each one's posture. Starts at
  // each sequence's mean shrunk by the prior (the latent PCA start uses the data less them).
  // Needs at least two sequences. Not part of the published models.
  bool sequenceOffsets = false;
  // Seeded initialisation (0: none, the start is the PCA one whatever the seed): the latent
  // start (PCA, unit variance per dimension) gets N(0, initialJitter^2) noise drawn from
  // `seed`, and the inducing inputs independent noise of the same size, so runs with different
  // seeds start apart even when the inducing points are all the training rows.
  double initialJitter = 0.0;
};

struct FitReport {
  std::vector<double> boundTrace;  // bound after each evaluation
  int iterations = 0;
  int evaluations = 0;
  double seconds = 0.0;
  double finalBound = 0.0;
  bool cancelled = false;
  std::string stopReason;
  std::vector<std::string> warnings;  // e.g. the signal-to-noise guard
};

// Everything a trained model learned, for saving and restoring (training data excluded).
struct GpLatentModelState {
  Eigen::MatrixXd variationalA;      // mu (bgplvm), mubar (vgpds) or X (gplvm)
  Eigen::MatrixXd variationalB;      // log S (bgplvm), log lambda (vgpds); empty for gplvm
  Eigen::MatrixXd inducing;          // Z
  Eigen::VectorXd kernelValues;      // positive hyperparameter values
  Eigen::VectorXd timeKernelValues;  // VGPDS only
  Eigen::MatrixXd sequenceOffsets;   // S x D with options.sequenceOffsets, else empty
  double beta = 1.0;
  int trainedIterations = 0;
};

// How reconstruct() treats the test block (survey §"reconstruction"):
//  - Joint:     q(X, X*) on the joint bound of training and test data, training held fixed;
//               the inducing posterior of every column group includes the test rows observing it;
//  - Decoupled: q(X) q(X*): the test block maximises the expected log-likelihood of its
//               observed entries under the trained (fixed) posterior, minus its KL (the kind of
//               GPy's infer_newX); cheaper, as nothing of size N is recomputed per iteration.
enum class ReconstructionVariant { Joint, Decoupled };
std::string reconstructionVariantName(ReconstructionVariant variant);  // "joint", "decoupled"
ReconstructionVariant parseReconstructionVariant(const std::string& name);

struct ReconstructionOptions {
  // Implicit on purpose: a variant alone is a complete set of options.
  ReconstructionOptions(ReconstructionVariant variant = ReconstructionVariant::Joint,
                        bool sequenceOffset = false)
      : variant(variant), sequenceOffset(sequenceOffset) {}
  ReconstructionVariant variant;
  // Also fit the test sequence's own constant output offset b* (one value per column, added
  // to every frame): y = f(x) + b* + noise, b*_d ~ N(0, v_d), MAP-estimated with the test
  // block's latent points. It carries what the trial does differently from the training
  // average all along (posture, say) from the frames that observe a column to those that do
  // not; the model's isotropic noise treats it as noise otherwise. v_d is learned from the
  // training sequences (sequenceOffsetPriorVariance).
  bool sequenceOffset;
};

struct Reconstruction {
  Eigen::MatrixXd filled;      // the test data with every missing entry predicted (original units)
  Eigen::MatrixXd latentMean;  // test rows x Q
  Eigen::MatrixXd latentVariance;
  Eigen::RowVectorXd sequenceOffset;  // the fitted b* per column (zeros unless fitted)
  FitReport report;
};

// The inducing covariance the models use: K(Z, Z) plus a jitter of 1e-6 of its mean diagonal.
Eigen::MatrixXd jitteredInducingCovariance(const Kernel& kernel, const Eigen::MatrixXd& Z);
// dF/dKuu carried back to K(Z, Z): the jitter follows the mean diagonal, so it takes a share
// of dF/dKuu onto every diagonal entry.
Eigen::MatrixXd inducingCovarianceGradient(const Eigen::MatrixXd& dKuu);

class GpLatentModel {
 public:
  // Y: N x D training data (rows are frames; centred internally). sequences/times describe
  // the rows (needed by VGPDS; the static models ignore them). Throws std::invalid_argument on
  // impossible options (Q < 1, M < 1 or M > N, unknown kernel, NaN in Y, size mismatches,
  // sequences that do not tile the rows in order).
  GpLatentModel(const Eigen::MatrixXd& Y, std::vector<RowRange> sequences,
                const Eigen::VectorXd& times, const GpTrainingOptions& options);
  GpLatentModel(const GpLatentModel& other);
  GpLatentModel& operator=(const GpLatentModel& other);
  GpLatentModel(GpLatentModel&&) noexcept = default;
  GpLatentModel& operator=(GpLatentModel&&) noexcept = default;
  ~GpLatentModel();

  // Runs `iterations` optimiser iterations (default: options().iterations). Repeated calls
  // continue where the last stopped; the fixed-beta warm-up covers the first
  // options().fixedBetaIterations iterations in total.
  FitReport fit(ProgressObserver* observer = nullptr, int iterations = -1);
  int trainedIterations() const { return trainedIterations_; }
  GpLatentModelState state() const;
  // Throws std::invalid_argument when the shapes do not fit this model.
  void setState(const GpLatentModelState& state);
  const std::vector<RowRange>& sequences() const { return sequences_; }
  const Eigen::VectorXd& times() const { return times_; }
  // The training data in original units (the model stores them centred; wide data, see
  // usesDataGram(), only centred: this then adds the means back, exact to rounding).
  Eigen::MatrixXd trainingData() const;
  // The centred training data the bound sees (without sequence offsets removed), no copy.
  const Eigen::MatrixXd& centredTrainingData() const { return Y_; }

  // The bound F and its gradient w.r.t. the flat parameter vector (unconstrained; training
  // sequence offsets enter divided by their initial posterior sd, for the optimiser's sake).
  double bound(const Eigen::VectorXd& parameters, Eigen::VectorXd* gradient) const;
  double bound() const { return bound(parameters(), nullptr); }
  Eigen::VectorXd parameters() const;
  void setParameters(const Eigen::VectorXd& parameters);
  int numParameters() const;

  const GpTrainingOptions& options() const { return options_; }
  LatentModelKind kind() const { return options_.kind; }
  int latentDim() const { return options_.latentDim; }
  int outputDim() const { return static_cast<int>(Y_.cols()); }
  int rows() const { return static_cast<int>(Y_.rows()); }
  // True when the bound reads the data only through Y Y^T (vardtc_gram.h): chosen when there
  // are more columns than rows (video) and no sequence offsets.
  bool usesDataGram() const { return gram_ != nullptr; }
  Eigen::MatrixXd latentMeans() const;
  Eigen::MatrixXd latentVariances() const;
  const Eigen::MatrixXd& inducingInputs() const { return Z_; }
  const Kernel& kernel() const { return *kernel_; }
  double noisePrecision() const { return beta_; }
  const Eigen::RowVectorXd& dataMean() const { return bias_; }
  // ARD weights: the inverse squared lengthscales of the first ARD component of the kernel.
  Eigen::VectorXd ardWeights() const;
  // Latent dimensions whose ARD weight is at least `fraction` of the largest.
  std::vector<int> activeDimensions(double fraction = 0.05) const;

  // The training sequences' fitted offsets b_s (S x D, original units), zeros unless
  // options().sequenceOffsets.
  Eigen::MatrixXd trainingSequenceOffsets() const;

  // Predictive mean (and per-output variance) of Y at uncertain latent inputs; for a new
  // sequence, so without any training sequence's offset (the offsets' prior mean is 0).
  // The posterior of the inducing outputs given the training data (what predict() decodes
  // with), and Kuu with the model's jitter: for callers that cache them (authoring's decoder,
  // video reconstruction).
  VarDtcPosterior trainingPosterior() const;
  Eigen::MatrixXd kuu() const;
  void predict(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S, Eigen::MatrixXd& mean,
               Eigen::MatrixXd* variance = nullptr) const;
  // VGPDS: latent posterior and Y at new time stamps of training sequence `sequence` (its
  // offset added, when fitted).
  void predictFromTimes(size_t sequence, const Eigen::VectorXd& times, Eigen::MatrixXd& mean,
                        Eigen::MatrixXd* variance = nullptr) const;

  // VGPDS: a new sequence at `times` from training sequence `sequence`'s temporal posterior
  // (continued beyond its last frame, or re-drawn within it): one joint draw of the latent
  // trajectories (full covariance over time), mapped through the predictive mean of Y (plus
  // the sequence's offset, when fitted). Reproducible for a given seed.
  struct SampledSequence {
    Eigen::MatrixXd latent;  // times x Q
    Eigen::MatrixXd frames;  // times x D, original units
  };
  // `draw`: the latent paths' smooth part (default) or with the time kernel's white noise.
  SampledSequence sampleSequence(size_t sequence, const Eigen::VectorXd& times, std::uint64_t seed,
                                 TemporalPrior::Draw draw = TemporalPrior::Draw::Smooth) const;

  // Fills the NaN entries of a new sequence `test` (rows x D, original units) by optimising
  // the test block's variational parameters on the joint bound with training held fixed
  // (for VGPDS the test rows form a new block of K_t with time stamps `testTimes`). Start:
  // each test row at the latent mean of the training row nearest on its present columns;
  // for VGPDS those points smoothed in time by the test block's prior (noise: the median
  // trained variance per dimension), so the start does not jump from frame to frame.
  // options: the variant (joint or decoupled objective) and whether the sequence's own output
  // offset is fitted too (then added to every predicted entry).
  Reconstruction reconstruct(const Eigen::MatrixXd& test, const Eigen::VectorXd& testTimes,
                             int iterations, ProgressObserver* observer = nullptr,
                             ReconstructionOptions options = {}) const;
  // The objective that reconstruct() maximises, as a function of the test block's free
  // parameters (exposed for gradient checks), and its starting point. The parameters: the
  // block's latent parameters (mu or mubar, then log S or log lambda; GP-LVM: X only), then,
  // with options.sequenceOffset, the D offsets b* (starting at 0).
  double reconstructionBound(const Eigen::MatrixXd& test, const Eigen::VectorXd& testTimes,
                             const Eigen::VectorXd& x, Eigen::VectorXd* gradient,
                             ReconstructionOptions options = {}) const;
  Eigen::VectorXd reconstructionStart(const Eigen::MatrixXd& test, const Eigen::VectorXd& testTimes,
                                      ReconstructionOptions options = {}) const;
  // The prior variance v_d of a sequence's offset per column, from the training sequences:
  // the mean over them of (sequence mean - training mean)^2, at least 1e-6 / beta (so a column
  // that never varies keeps b = 0). A statement about the data, not about the fitted mapping:
  // the trained posterior already fits each training sequence's own posture, so its in-sample
  // residuals would understate how sequences differ. Needs at least two training sequences
  // (std::invalid_argument otherwise).
  Eigen::RowVectorXd sequenceOffsetPriorVariance() const;

 private:
  struct Unpacked;
  struct ReconstructionSetup;
  std::shared_ptr<const ReconstructionSetup> prepareReconstruction(
      const Eigen::MatrixXd& test, const Eigen::VectorXd& testTimes,
      ReconstructionOptions options = {}) const;
  double reconstructionBound(const ReconstructionSetup& setup, const Eigen::VectorXd& x,
                             Eigen::VectorXd* gradient) const;
  Unpacked unpack(const Eigen::VectorXd& parameters) const;
  Eigen::Index betaIndex() const;  // of log beta in the flat parameters
  int offsetParameters() const;    // S * D with sequence offsets, else 0
  // The centred training data less each row's sequence offset: Y_ itself without offsets.
  const Eigen::MatrixXd& dataLessOffsets(const Eigen::MatrixXd& offsets,
                                         Eigen::MatrixXd& storage) const;

  GpTrainingOptions options_;
  Eigen::MatrixXd original_;  // the training data as given (saved); empty with the Gram
  Eigen::MatrixXd Y_;         // centred
  Eigen::RowVectorXd bias_;
  std::vector<RowRange> sequences_;
  Eigen::VectorXd times_;
  std::unique_ptr<Kernel> kernel_;
  std::unique_ptr<TemporalPrior> prior_;
  Eigen::MatrixXd variationalA_;  // mu (BGPLVM), mubar (VGPDS) or X (GPLVM)
  Eigen::MatrixXd variationalB_;  // log S (BGPLVM), log lambda (VGPDS); unused for GPLVM
  Eigen::MatrixXd Z_;
  Eigen::MatrixXd offsets_;            // S x D training sequence offsets (sequenceOffsets)
  Eigen::RowVectorXd offsetVariance_;  // their prior variance v (sequenceOffsets)
  Eigen::MatrixXd offsetScale_;        // S x D: the flat parameters hold offsets_ / this
  double beta_ = 1.0;
  std::shared_ptr<const DataGram> gram_;  // Y_ Y_^T when usesDataGram()
  std::vector<bool> fixedMask_;           // parameters held fixed in the current phase
  int trainedIterations_ = 0;             // optimiser iterations run so far (all calls to fit)
};

}  // namespace motionlab
