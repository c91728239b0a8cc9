#pragma once
// How good a trained CRBM is, beside trivial references (issue 4's quality targets):
// - held-out log-likelihood per frame of two baselines fitted to the same training data in the
//   same normalised units: a Gaussian on single frames (full or diagonal covariance) and a
//   linear autoregressive model of the CRBM's order with Gaussian residuals (least squares);
// - the range of each channel of a generated sequence against the training range, flagging
//   channels that freeze or diverge.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/motion/dataset.h"
#include "core/rbm/crbm.h"

namespace motionlab {

// A multivariate Gaussian fitted by maximum likelihood to rows (mean and covariance divided
// by the row count), with `ridge` added to the covariance's diagonal so that a near-singular
// covariance stays usable. diagonal: the off-diagonal entries are zero.
struct GaussianBaseline {
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  bool diagonal = false;
  // log N(row; mean, covariance) for every row.
  Eigen::VectorXd logDensity(const Eigen::MatrixXd& rows) const;
};
// Throws std::invalid_argument on fewer than 2 rows, non-finite values or ridge < 0.
GaussianBaseline fitGaussianBaseline(const Eigen::MatrixXd& rows, bool diagonal,
                                     double ridge = 1e-6);

// v_t = [v_{t-1}, ..., v_{t-order}, 1] coefficients + e_t, e_t ~ N(0, residualCovariance):
// coefficients by least squares (fitLinearAr), the residual covariance by maximum likelihood
// on the same frames (diagonal: its off-diagonal entries zero), plus `ridge` on its diagonal.
struct LinearArBaseline {
  LinearArModel ar;
  Eigen::MatrixXd residualCovariance;
  // log p(visible row | history row) for every usable frame (history rows as in CrbmFrames).
  Eigen::VectorXd logDensity(const Eigen::MatrixXd& history, const Eigen::MatrixXd& visible) const;
};
// Throws std::invalid_argument when there are fewer usable frames than coefficients per
// output, or on bad data.
LinearArBaseline fitLinearArBaseline(const std::vector<Eigen::MatrixXd>& modelSpaceSequences,
                                     int order, double ridge = 1e-6, bool diagonal = false);

// The baselines for a CRBM: fitted on `training` in the CRBM's normalised units (the Gaussian
// on every training frame, the AR model of the CRBM's order on the usable ones), evaluated on
// the usable frames of `test` -- the frames crbmLogLikelihood scores, in the same units. Add
// logJacobian (the CRBM's: -sum log scale over the modelled dims) for the data's own units.
struct CrbmBaselineLogLikelihoods {
  Eigen::VectorXd gaussianFull;      // per usable test frame
  Eigen::VectorXd gaussianDiagonal;  // per usable test frame
  Eigen::VectorXd linearAr;          // per usable test frame, full residual covariance
  Eigen::VectorXd linearArDiagonal;  // per usable test frame, diagonal residual covariance
  double meanGaussianFull = 0.0;
  double meanGaussianDiagonal = 0.0;
  double meanLinearAr = 0.0;
  double meanLinearArDiagonal = 0.0;
  double logJacobian = 0.0;
};
CrbmBaselineLogLikelihoods crbmBaselineLogLikelihoods(const Crbm& crbm,
                                                      const std::vector<Sequence>& training,
                                                      const std::vector<Sequence>& test);

// ---- generated motion against the training range ----------------------------------------

struct GenerationRangeOptions {
  // A channel diverges when a generated value (or a non-finite one) lies outside the training
  // range stretched by this factor about its centre.
  double divergeFactor = 1.5;
  // A channel freezes when its generated standard deviation over the last half of the
  // sequence is below this fraction of its training standard deviation.
  double freezeFraction = 0.01;
  // Throws std::invalid_argument naming a bad value.
  void validate() const;
};

struct ChannelRange {
  std::string name;
  double trainMin = 0.0, trainMax = 0.0, trainStd = 0.0;
  double generatedMin = 0.0, generatedMax = 0.0;
  double lastHalfStd = 0.0;  // generated, over the last half of the frames
  bool frozen = false;
  bool diverged = false;
};

struct GenerationRangeReport {
  std::vector<ChannelRange> channels;
  int frozen = 0;
  int diverged = 0;
  int frames = 0;
};

// training and generated: rows of the same channels (names: one per column). Channels that
// are constant in the training data are never flagged as frozen. Throws
// std::invalid_argument on mismatched widths, empty inputs or fewer than 2 generated frames.
GenerationRangeReport generationRangeReport(const Eigen::MatrixXd& training,
                                            const Eigen::MatrixXd& generated,
                                            const std::vector<std::string>& names,
                                            const GenerationRangeOptions& options = {});
// A compact fixed-width table: one line per channel (train min/max, generated min/max,
// last-half std, flag) and a summary line.
std::string formatGenerationRangeReport(const GenerationRangeReport& report);

}  // namespace motionlab
