#pragma once
// The original toolbox's test-time reconstruction for video (vargplvmOptimisePoint with
// dynamics.reoptimise; MODELS.md section 5): the test frames join the training frames in one
// temporal block, and the test latents, the training latents, the time kernel's parameters
// and the inducing inputs are optimised together; the mapping kernel and the noise stay as
// trained. The bound covers every present pixel of the training and test frames and every
// missing pixel of the training frames (the test frames' missing pixels are unknown):
//   F = F_VarDTC(present columns; training + test rows) + F_VarDTC(missing columns; training
//       rows) - KL(q(X_train, X_test) || p(X | t_train, t_test)),
// both VarDTC terms from Gram matrices of their columns (vardtc_gram.h), formed once, so an
// evaluation does not grow with D. The missing pixels are the posterior mean of the missing
// columns given the training rows at the re-optimised latents and inducing inputs. VGPDS with
// one training sequence only.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/gp/fixed_mask_reconstruction.h"
#include "core/gp/gp_latent_model.h"
#include "core/gp/vardtc_gram.h"

namespace motionlab {

class ReoptimisingReconstructor {
 public:
  // test: T x D in the model's units, NaN exactly at the missing columns (the same on every
  // row); testTimes: one per test row. std::invalid_argument otherwise, or for a model that
  // is not VGPDS of one sequence. The model must outlive the reconstructor.
  ReoptimisingReconstructor(const GpLatentModel& model, const Eigen::MatrixXd& test,
                            const Eigen::VectorXd& testTimes);

  // The bound and its gradient w.r.t. x = [mubar (R x Q, column-major), log lambda (R x Q),
  // Z (M x Q), time kernel parameters], R = N training + T test rows (training first).
  double bound(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const;
  // Training rows at their trained posterior, each test row at the latent mean (and lambda) of
  // the training row nearest on the present columns; Z and the time kernel as trained.
  const Eigen::VectorXd& start() const { return start_; }
  // FixedMaskResult::latentMean / latentVariance are the test rows'.
  FixedMaskResult run(int iterations, ProgressObserver* observer = nullptr) const;

 private:
  struct Unpacked;
  Unpacked unpack(const Eigen::VectorXd& x) const;
  FixedMaskResult fill(const Eigen::VectorXd& x) const;

  const GpLatentModel& model_;
  Eigen::Index train_ = 0, test_ = 0, latent_ = 0, inducing_ = 0;
  std::vector<int> present_, missing_;
  Eigen::VectorXd times_;  // training then test
  double beta_ = 1.0;
  std::shared_ptr<const DataGram> presentGram_;  // (N + T) x (N + T), present columns
  std::shared_ptr<const DataGram> missingGram_;  // N x N, missing columns of the training rows
  Eigen::VectorXd start_;
};

}  // namespace motionlab
