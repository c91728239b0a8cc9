// GpLatentModel, part 2 of 3: prediction from latent points (the posterior mean and variance of
// the frames, VarDTC), prediction from time stamps through VGPDS's temporal prior, and sampling
// a new sequence from that prior.
#include <Eigen/Dense>
#include <random>
#include <stdexcept>
#include <string>

#include "core/gp/gp_latent_model.h"
#include "core/gp/gp_latent_model_internal.h"
#include "core/gp/psi_statistics.h"
#include "core/gp/vardtc.h"

namespace motionlab {

VarDtcPosterior GpLatentModel::trainingPosterior() const {
  const Unpacked u = unpack(parameters());
  const PsiStatistics train = computePsiStatistics(*kernel_, u.mu, u.S, Z_);
  Eigen::MatrixXd lessOffsets;
  return varDtcPosterior(train.psi1, train.psi2, kuu(), dataLessOffsets(offsets_, lessOffsets),
                         beta_);
}

void GpLatentModel::predict(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S,
                            Eigen::MatrixXd& mean, Eigen::MatrixXd* variance) const {
  const VarDtcPosterior posterior = trainingPosterior();
  const Eigen::Index rows = mu.rows();
  mean.resize(rows, Y_.cols());
  if (variance) variance->resize(rows, Y_.cols());
  for (Eigen::Index r = 0; r < rows; ++r) {
    const PsiStatistics point = computePsiStatistics(*kernel_, mu.row(r), S.row(r), Z_);
    mean.row(r) = point.psi1 * posterior.alpha + bias_;
    if (variance) {
      // Var[y_d] = psi0 - tr((Kuu^-1 - Sigma^-1) Psi2) + alpha_d^T Psi2 alpha_d - (Psi1 alpha_d)^2
      // + 1/beta.
      const double shared =
          point.psi0 -
          ((posterior.kuuInverse - posterior.sigmaInverse).cwiseProduct(point.psi2)).sum() +
          1.0 / beta_;
      const Eigen::RowVectorXd m = point.psi1 * posterior.alpha;
      const Eigen::RowVectorXd quadratic =
          (posterior.alpha.array() * (point.psi2 * posterior.alpha).array()).colwise().sum();
      variance->row(r) = (quadratic.array() - m.array().square() + shared).max(1.0 / beta_);
    }
  }
}

void GpLatentModel::predictFromTimes(size_t sequence, const Eigen::VectorXd& times,
                                     Eigen::MatrixXd& mean, Eigen::MatrixXd* variance) const {
  if (!prior_) throw std::invalid_argument("prediction from time stamps needs a VGPDS model");
  if (sequence >= sequences_.size())
    throw std::invalid_argument("no training sequence " + std::to_string(sequence));
  Eigen::MatrixXd latentMean, latentVariance;
  prior_->predict(sequence, times, variationalA_, variationalB_.array().exp().matrix(), latentMean,
                  latentVariance);
  predict(latentMean, latentVariance, mean, variance);
  if (offsets_.size()) mean.rowwise() += offsets_.row(static_cast<Eigen::Index>(sequence));
}

GpLatentModel::SampledSequence GpLatentModel::sampleSequence(size_t sequence,
                                                             const Eigen::VectorXd& times,
                                                             std::uint64_t seed,
                                                             TemporalPrior::Draw draw) const {
  if (!prior_) throw std::invalid_argument("sampling a sequence needs a VGPDS model");
  if (sequence >= sequences_.size())
    throw std::invalid_argument("no training sequence " + std::to_string(sequence));
  if (times.size() < 1 || !times.allFinite())
    throw std::invalid_argument("sampling needs at least one finite time stamp");
  std::mt19937_64 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd normals(times.size(), latentDim());
  for (Eigen::Index i = 0; i < normals.size(); ++i) normals.data()[i] = normal(generator);
  SampledSequence result;
  result.latent = prior_->sample(sequence, times, variationalA_,
                                 variationalB_.array().exp().matrix(), normals, draw);
  predict(result.latent, Eigen::MatrixXd::Zero(times.size(), latentDim()), result.frames);
  if (offsets_.size()) result.frames.rowwise() += offsets_.row(static_cast<Eigen::Index>(sequence));
  return result;
}

}  // namespace motionlab
