// LatentDecoder: the training posterior of a GP latent model cached once, so that decoding a
// latent point (mean pose and predictive variance) is cheap enough for dragging, and the
// confidence field over a 2-D slice of the latent space.
#include "core/authoring/latent_decoder.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/gp/psi_statistics.h"
#include "core/gp/vardtc.h"

namespace motionlab {

LatentDecoder::LatentDecoder(const GpLatentModel& model)
    : kernel_(model.kernel().clone()),
      inducing_(model.inducingInputs()),
      bias_(model.dataMean()),
      beta_(model.noisePrecision()),
      latents_(model.latentMeans()),
      ardWeights_(model.ardWeights()) {
  // The model's own posterior, so that decoding is exactly its predict().
  const VarDtcPosterior posterior = model.trainingPosterior();
  alpha_ = posterior.alpha;
  varianceMatrix_ = posterior.kuuInverse - posterior.sigmaInverse;
  // k(x, x) of a cross-covariance leaves out the white component; Kdiag keeps it.
  const Eigen::MatrixXd probe = Eigen::MatrixXd::Zero(1, latentDim());
  whiteVariance_ = kernel_->Kdiag(probe)(0) - kernel_->K(probe, probe)(0, 0);
  trainingVariances_ = variance(latents_);
}

void LatentDecoder::checkPoints(const Eigen::MatrixXd& points) const {
  if (points.cols() != latentDim())
    throw std::invalid_argument("latent points have " + std::to_string(points.cols()) +
                                " coordinates, the model has " + std::to_string(latentDim()) +
                                " latent dimensions");
  if (!points.allFinite())
    throw std::invalid_argument("a latent point has a NaN or infinite coordinate");
}

Eigen::VectorXd LatentDecoder::variance(const Eigen::MatrixXd& points) const {
  checkPoints(points);
  const Eigen::MatrixXd k = kernel_->K(points, inducing_);  // P x M
  const Eigen::VectorXd prior = kernel_->Kdiag(points).array() - whiteVariance_;
  const Eigen::VectorXd explained = ((k * varianceMatrix_).cwiseProduct(k)).rowwise().sum();
  return (prior - explained).array().max(0.0) + 1.0 / beta_;
}

DecodedPoints LatentDecoder::decode(const Eigen::MatrixXd& points) const {
  checkPoints(points);
  const Eigen::MatrixXd k = kernel_->K(points, inducing_);
  DecodedPoints result;
  result.mean = (k * alpha_).rowwise() + bias_;
  const Eigen::VectorXd prior = kernel_->Kdiag(points).array() - whiteVariance_;
  const Eigen::VectorXd explained = ((k * varianceMatrix_).cwiseProduct(k)).rowwise().sum();
  result.variance = (prior - explained).array().max(0.0) + 1.0 / beta_;
  return result;
}

Eigen::RowVectorXd LatentDecoder::decodePoint(const Eigen::RowVectorXd& point,
                                              double* variance) const {
  DecodedPoints decoded = decode(point);
  if (variance) *variance = decoded.variance(0);
  return decoded.mean.row(0);
}

void LatentDecoder::decodeUncertain(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S,
                                    Eigen::MatrixXd& mean, Eigen::MatrixXd& variance) const {
  checkPoints(mu);
  if (S.rows() != mu.rows() || S.cols() != mu.cols() || !S.allFinite() || S.minCoeff() < 0.0)
    throw std::invalid_argument(
        "latent variances must be finite, non-negative and shaped as the means");
  mean.resize(mu.rows(), outputDim());
  variance.resize(mu.rows(), outputDim());
  for (Eigen::Index r = 0; r < mu.rows(); ++r) {
    const PsiStatistics point = computePsiStatistics(*kernel_, mu.row(r), S.row(r), inducing_);
    const Eigen::RowVectorXd m = point.psi1 * alpha_;
    mean.row(r) = m + bias_;
    // As GpLatentModel::predict: psi0 - tr(C Psi2) + alpha_d^T Psi2 alpha_d - m_d^2 + 1/beta.
    const double shared = point.psi0 - varianceMatrix_.cwiseProduct(point.psi2).sum() + 1.0 / beta_;
    const Eigen::RowVectorXd quadratic =
        (alpha_.array() * (point.psi2 * alpha_).array()).colwise().sum();
    variance.row(r) = (quadratic.array() - m.array().square() + shared).max(1.0 / beta_);
  }
}

std::vector<int> LatentDecoder::relevantDimensions(double fraction) const {
  std::vector<int> dims;
  for (int q = 0; q < latentDim(); ++q)
    if (ardWeights_.size() != latentDim() || ardWeights_(q) >= fraction * ardWeights_.maxCoeff())
      dims.push_back(q);
  return dims;
}

double LatentDecoder::trainingVarianceQuantile(double p) const {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("a quantile must lie in [0, 1]");
  std::vector<double> sorted(trainingVariances_.data(),
                             trainingVariances_.data() + trainingVariances_.size());
  std::sort(sorted.begin(), sorted.end());
  const double position = p * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

ConfidenceField confidenceField(const LatentDecoder& decoder, int dimX, int dimY,
                                const Eigen::RowVectorXd& heldAt, const GridAxis& x,
                                const GridAxis& y) {
  const int q = decoder.latentDim();
  if (dimX < 0 || dimX >= q || dimY < 0 || dimY >= q || dimX == dimY)
    throw std::invalid_argument("confidence field: dimensions " + std::to_string(dimX) + " and " +
                                std::to_string(dimY) + " must be two different ones of 0.." +
                                std::to_string(q - 1));
  if (heldAt.size() != q || !heldAt.allFinite())
    throw std::invalid_argument("confidence field: the held point needs " + std::to_string(q) +
                                " finite coordinates");
  for (const GridAxis* axis : {&x, &y})
    if (axis->count < 2 || axis->count > 4096 || !(axis->low < axis->high) ||
        !std::isfinite(axis->low) || !std::isfinite(axis->high))
      throw std::invalid_argument("confidence field: an axis needs 2..4096 points and low < high");
  ConfidenceField field;
  field.dimX = dimX;
  field.dimY = dimY;
  field.xs = Eigen::VectorXd::LinSpaced(x.count, x.low, x.high);
  field.ys = Eigen::VectorXd::LinSpaced(y.count, y.low, y.high);
  Eigen::MatrixXd points = heldAt.replicate(x.count * y.count, 1);
  for (int r = 0; r < y.count; ++r)
    for (int c = 0; c < x.count; ++c) {
      points(r * x.count + c, dimX) = field.xs(c);
      points(r * x.count + c, dimY) = field.ys(r);
    }
  const Eigen::VectorXd variance = decoder.variance(points);
  field.variance =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          variance.data(), y.count, x.count);
  field.logConfidence =
      -0.5 * static_cast<double>(decoder.outputDim()) * field.variance.array().log().matrix();
  return field;
}

GridAxis latentAxis(const LatentDecoder& decoder, int dim, int count, double margin) {
  if (dim < 0 || dim >= decoder.latentDim())
    throw std::invalid_argument("latent dimension " + std::to_string(dim) + " is not one of 0.." +
                                std::to_string(decoder.latentDim() - 1));
  const double low = decoder.trainingLatents().col(dim).minCoeff();
  const double high = decoder.trainingLatents().col(dim).maxCoeff();
  const double pad = std::max(margin * (high - low), 1e-6);
  return GridAxis{low - pad, high + pad, count};
}

}  // namespace motionlab
