#pragma once
// Internals shared by the files of GpLatentModel (gp_latent_model.cpp: the models, their bound
// and fit; gp_prediction.cpp: prediction and sampling; gp_reconstruction.cpp: test-time
// reconstruction): the unpacked flat parameters and the small formulas more than one of them
// uses. Not part of the core's interface: include it only from those files.
#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/gp/psi_statistics.h"

namespace motionlab {

struct GpLatentModel::Unpacked {
  Eigen::MatrixXd a, b, Z;  // variational blocks and inducing inputs
  Eigen::MatrixXd offsets;  // the training sequences' offsets (empty without them)
  Eigen::MatrixXd mu, S;    // latent means and variances
  Eigen::VectorXd kernelParams;
  double beta = 1.0;
  std::shared_ptr<TemporalPrior> prior;  // VGPDS: the prior with this vector's time kernel
  TemporalPrior::Posterior posterior;    // VGPDS only
};

namespace latent_model_detail {

// KL(N(mu, diag S) || N(0, I)), summed over rows and dimensions.
inline double standardNormalKl(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S) {
  return 0.5 * (mu.array().square() + S.array() - S.array().log() - 1.0).sum();
}

// d(Fhat - KL)/d(log S) for that KL, given dFhat/dS.
inline Eigen::MatrixXd logVarianceGradient(const Eigen::MatrixXd& dFhatdS,
                                           const Eigen::MatrixXd& S) {
  return ((dFhatdS.array() - 0.5 * (1.0 - 1.0 / S.array())) * S.array()).matrix();
}

// Statistics over the training rows (fixed) and some test rows: sums, and Psi1 stacked.
inline PsiStatistics stacked(const PsiStatistics& train, const PsiStatistics& test) {
  PsiStatistics joint;
  joint.psi0 = train.psi0 + test.psi0;
  joint.psi1.resize(train.psi1.rows() + test.psi1.rows(), train.psi1.cols());
  joint.psi1 << train.psi1, test.psi1;
  joint.psi2 = train.psi2 + test.psi2;
  return joint;
}

inline double columnVarianceMean(const Eigen::MatrixXd& centred) {
  return centred.array().square().colwise().sum().mean() /
         std::max<Eigen::Index>(1, centred.rows() - 1);
}

// The prior variance of a sequence's output offset per column (see the header): how far the
// training sequences' own means lie from the training mean (the data are centred).
inline Eigen::RowVectorXd offsetPriorVariance(const Eigen::MatrixXd& Y,
                                              const std::vector<RowRange>& sequences, double beta) {
  if (sequences.size() < 2)
    throw std::invalid_argument(
        "fitting a sequence offset needs at least two training sequences to learn its prior "
        "(the model has " +
        std::to_string(sequences.size()) + ")");
  Eigen::RowVectorXd variance = Eigen::RowVectorXd::Zero(Y.cols());
  for (const RowRange& sequence : sequences)
    variance +=
        Y.middleRows(sequence.start, sequence.size()).colwise().mean().array().square().matrix();
  variance /= static_cast<double>(sequences.size());
  return variance.cwiseMax(1e-6 / beta);
}

}  // namespace latent_model_detail
}  // namespace motionlab
