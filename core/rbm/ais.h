#pragma once
// Annealed importance sampling estimates of RBM partition functions (Salakhutdinov & Murray
// 2008; docs/MODELS.md §2): the binary RBM from a base-rate model, and the unit-variance
// Gaussian RBM / conditioned CRBM (one estimate per frame history, all frames' chains batched
// into matrix products). Estimates can be built up incrementally: run a few chains or a short
// schedule first, then more, and combine the runs.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/motion/dataset.h"

namespace motionlab {

class ProgressObserver;
struct Rbm;
struct Crbm;

// Arithmetic of the Gaussian-visible AIS transitions (the products with W, the sigmoid and
// the sampling): Single runs them in float, about twice as fast, with a rounding error far
// below the Monte-Carlo error; Double is the reference. Either way the log importance weights
// are accumulated in double and the transitions and the estimator are the same. (The binary
// RBM path always runs in double.)
enum class AisPrecision { Single, Double };
std::string toString(AisPrecision precision);
// Inverse of toString ("single", "double"); throws std::invalid_argument naming the text.
AisPrecision aisPrecisionFromString(const std::string& text);

struct AisOptions {
  int chains = 100;
  // Inverse temperatures from 0 to 1, non-decreasing; empty means defaultAisSchedule().
  std::vector<double> betas;
  std::uint64_t seed = 1;
  // Worker threads (std::thread); 0 = hardware concurrency. Results do not depend on it.
  int threads = 0;
  AisPrecision precision = AisPrecision::Single;

  // Throws std::invalid_argument naming the first bad value.
  void validate() const;
};

// The MODELS.md schedule: 0..0.5 step 1e-3, 0.5..0.9 step 1e-4, 0.9..1 step 1e-5
// (14,501 values, 14,500 transitions).
std::vector<double> defaultAisSchedule();
// The same three-piece shape with about `transitions` transitions (>= 3), for quick estimates.
std::vector<double> aisSchedule(int transitions);

// One log Z estimate: logZ = logZBase + log mean exp(logWeights); the band is
// log(mean w +/- 3 standard errors) (logZLow = -inf when the lower edge is <= 0).
struct AisEstimate {
  double logZ = 0.0;
  double logZLow = 0.0;
  double logZHigh = 0.0;
  double logZBase = 0.0;
  Eigen::VectorXd logWeights;  // one per chain
  bool cancelled = false;      // the run stopped early: the numbers are NaN
};
AisEstimate aisEstimateFromWeights(double logZBase, const Eigen::VectorXd& logWeights);
// Pools the chains of two runs of the same model (use different seeds). Throws
// std::invalid_argument if the base partition functions differ.
AisEstimate combineAisRuns(const AisEstimate& a, const AisEstimate& b);

// Visible biases of the base-rate model: logit of the smoothed data means
// p = (mean + smoothing) / (1 + 2 smoothing). Rows of data are binary vectors in [0, 1].
Eigen::VectorXd baseRateVisibleBias(const Eigen::MatrixXd& data, double smoothing = 0.05);

// Binary RBM: base model W = 0, c = 0, visible biases baseVisibleBias.
AisEstimate aisBinaryRbm(const Rbm& rbm, const Eigen::VectorXd& baseVisibleBias,
                         const AisOptions& options, ProgressObserver* observer = nullptr);

// Gaussian (sigma = 1) RBMs sharing W (D x H), one per row of visibleBias (frames x D) and
// hiddenBias (frames x H): the conditioned CRBM of every frame. Base model W = 0,
// v ~ N(b*, I); the importance weights are evaluated on the hidden marginal
// exp(beta (c*.h + b*.W h) + 0.5 beta^2 ||W h||^2), which needs no transcendental function.
// Each transition is the Gibbs step v ~ N(b* + beta W h, I), h ~ sigmoid(beta (c* + W^T v)),
// run without forming v: c* + W^T v = (c* + W^T b*) + W^T (beta W h + noise), one product with
// W per transition; W h itself comes from tables of W's partial column sums over groups of
// hidden units (built once per run), so it costs H/4 table rows per chain, not a product.
struct AisBatchEstimate {
  std::vector<AisEstimate> frames;
  bool cancelled = false;
};
AisBatchEstimate aisGaussian(const Eigen::MatrixXd& W, const Eigen::MatrixXd& visibleBias,
                             const Eigen::MatrixXd& hiddenBias, const AisOptions& options,
                             ProgressObserver* observer = nullptr);
AisEstimate aisGaussianRbm(const Rbm& rbm, const AisOptions& options,
                           ProgressObserver* observer = nullptr);
// Pools two batch runs frame by frame.
AisBatchEstimate combineAisRuns(const AisBatchEstimate& a, const AisBatchEstimate& b);

// The random variates of aisGaussian, drawn as it draws them (for the statistical tests of its
// vectorised samplers): n standard normal values, and one Bernoulli(sigmoid(logit)) bit per
// logit (as 0 / 1).
Eigen::VectorXd aisNormalVariates(Eigen::Index n, AisPrecision precision, std::uint64_t seed);
Eigen::VectorXd aisBernoulliVariates(const Eigen::VectorXd& logits, AisPrecision precision,
                                     std::uint64_t seed);

// Held-out log-likelihood of a CRBM: log p(v_t | v_<t) = -F_t(v_t) - log Z_t for every usable
// frame of every sequence (in the model's normalised units; add logJacobian to get original
// units), with the band carried over from each log Z_t's band.
struct CrbmLogLikelihood {
  Eigen::VectorXd logLikelihood;  // per usable frame, sequence order
  Eigen::VectorXd low;            // -F - logZHigh
  Eigen::VectorXd high;           // -F - logZLow
  double meanLogLikelihood = 0.0;
  double logJacobian = 0.0;  // -sum log(scale) over the modelled dims
  AisBatchEstimate partition;
  bool cancelled = false;
};
CrbmLogLikelihood crbmLogLikelihood(const Crbm& crbm, const std::vector<Sequence>& sequences,
                                    const AisOptions& options,
                                    ProgressObserver* observer = nullptr);

}  // namespace motionlab
