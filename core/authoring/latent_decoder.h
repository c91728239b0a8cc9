#pragma once
// Decoding latent points into poses for interactive authoring: the posterior mean of the
// outputs and their predictive variance at a latent point, for every GP latent model
// (GP-LVM, Bayesian GP-LVM, VGPDS), and the confidence field that the latent view draws
// behind the points (lvmVisualise's background).
//
// GpLatentModel::predict recomputes the training posterior (psi statistics over all N rows)
// on every call; the decoder computes it once (alpha = beta Sigma^-1 Psi1^T Y and
// C = Kuu^-1 - Sigma^-1) so that one point costs O(M (Q + D + M)). At a point input
// (S = 0) the VarDTC predictive variance is the same for every output:
//   var(x) = k(x, x) - k_u(x)^T C k_u(x) + 1/beta,
// k(x, x) without the white component (the white kernel only acts on Kuu, psi_statistics.h).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/gp/gp_latent_model.h"

namespace motionlab {

struct DecodedPoints {
  Eigen::MatrixXd mean;      // points x D, the model's original units
  Eigen::VectorXd variance;  // points: the predictive variance of every output at the point
};

class LatentDecoder {
 public:
  // Copies what prediction needs from `model` (the model may go away afterwards).
  explicit LatentDecoder(const GpLatentModel& model);

  int latentDim() const { return static_cast<int>(inducing_.cols()); }
  int outputDim() const { return static_cast<int>(alpha_.cols()); }
  double noiseVariance() const { return 1.0 / beta_; }

  // Batch: one latent point per row (Q columns). Throws std::invalid_argument on a wrong width
  // or a non-finite coordinate.
  DecodedPoints decode(const Eigen::MatrixXd& points) const;
  // One point (a 1 x Q row); `variance` receives its predictive variance when given.
  Eigen::RowVectorXd decodePoint(const Eigen::RowVectorXd& point, double* variance = nullptr) const;
  // Only the variances (cheaper: no mean).
  Eigen::VectorXd variance(const Eigen::MatrixXd& points) const;
  // Uncertain inputs q(x) = N(mu, diag S), exactly GpLatentModel::predict (psi statistics per
  // point, the cached posterior): mean and per-output variance.
  void decodeUncertain(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S, Eigen::MatrixXd& mean,
                       Eigen::MatrixXd& variance) const;

  // The training latent means (N x Q) and the predictive variance at each of them: what
  // "confident" means for this model (e.g. below their 95th percentile).
  const Eigen::MatrixXd& trainingLatents() const { return latents_; }
  const Eigen::VectorXd& trainingVariances() const { return trainingVariances_; }
  // The p-quantile (0..1) of trainingVariances(), linear between order statistics.
  double trainingVarianceQuantile(double p) const;
  // The model's ARD weights (GpLatentModel::ardWeights; empty when its kernel has none) and
  // the dimensions whose weight is at least `fraction` of the largest (all without weights).
  const Eigen::VectorXd& ardWeights() const { return ardWeights_; }
  std::vector<int> relevantDimensions(double fraction = 1e-3) const;

 private:
  void checkPoints(const Eigen::MatrixXd& points) const;
  std::shared_ptr<const Kernel> kernel_;
  Eigen::MatrixXd inducing_;        // Z, M x Q
  Eigen::MatrixXd alpha_;           // M x D
  Eigen::MatrixXd varianceMatrix_;  // C = Kuu^-1 - Sigma^-1, M x M
  Eigen::RowVectorXd bias_;         // the data mean
  double whiteVariance_ = 0.0;      // of the mapping kernel (excluded from k(x, x))
  double beta_ = 1.0;
  Eigen::MatrixXd latents_;
  Eigen::VectorXd trainingVariances_;
  Eigen::VectorXd ardWeights_;
};

// The confidence field on a grid over latent dimensions dimX and dimY, the others held at
// `heldAt` (1 x Q). Row r of the matrices is ys(r), column c is xs(c).
struct ConfidenceField {
  int dimX = 0, dimY = 1;
  Eigen::VectorXd xs, ys;
  Eigen::MatrixXd variance;       // ys x xs, predictive variance
  Eigen::MatrixXd logConfidence;  // -D/2 log variance, as lvmVisualise draws it
};
struct GridAxis {
  double low = -1.0, high = 1.0;
  int count = 150;
};
// Throws std::invalid_argument on equal or out-of-range dimensions, a count below 2 or above
// 4096, or low >= high.
ConfidenceField confidenceField(const LatentDecoder& decoder, int dimX, int dimY,
                                const Eigen::RowVectorXd& heldAt, const GridAxis& x,
                                const GridAxis& y);
// The axis spanning the training latent means of `dim`, widened by `margin` of their range
// on each side.
GridAxis latentAxis(const LatentDecoder& decoder, int dim, int count = 150, double margin = 0.1);

}  // namespace motionlab
