// GpLatentModel, part 1 of 3: the models themselves (GP-LVM, Bayesian GP-LVM, VGPDS), their
// initialisation (MODELS.md section 3), the flat parameter vector, the variational bound with
// its gradient, and fit(). Prediction and sampling are in gp_prediction.cpp, test-time
// reconstruction in gp_reconstruction.cpp; what they share is in gp_latent_model_internal.h.
#include "core/gp/gp_latent_model.h"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "core/gp/gp_latent_model_internal.h"
#include "core/gp/psi_statistics.h"
#include "core/gp/vardtc.h"
#include "core/gp/vardtc_gram.h"
#include "core/motion/rotation.h"  // kPi
#include "core/numerics/linalg.h"
#include "core/numerics/optimizer.h"

namespace motionlab {
namespace {

using latent_model_detail::columnVarianceMean;
using latent_model_detail::logVarianceGradient;
using latent_model_detail::offsetPriorVariance;
using latent_model_detail::standardNormalKl;

constexpr double kKuuJitter = 1e-6;  // relative to the mean diagonal, before any retry

// Calls visit(component, offsetInFlatValues) for every leaf of a (possibly summed) kernel.
template <typename Visit>
void forEachComponent(const Kernel& kernel, Visit visit) {
  if (const auto* sum = dynamic_cast<const SumKernel*>(&kernel)) {
    for (int i = 0; i < sum->numComponents(); ++i) visit(sum->component(i), sum->paramOffset(i));
  } else {
    visit(kernel, 0);
  }
}

bool isStationary(const std::string& name) {
  return name == "rbf" || name == "matern32" || name == "matern52";
}

// Initial values per component (MODELS.md section 3): stationary variance = var(Y) and
// alpha_q = 5 / range(X_q)^2; white and bias as given; linear variances = var(Y).
Eigen::VectorXd initialKernelValues(const Kernel& kernel, const Eigen::MatrixXd& X,
                                    double dataVariance, double whiteVariance, double biasVariance,
                                    double inverseWidth) {
  Eigen::VectorXd values = kernel.values();
  forEachComponent(kernel, [&](const Kernel& component, int offset) {
    const std::string name = component.name();
    const int q = component.inputDim();
    if (isStationary(name)) {
      values(offset) = dataVariance;
      for (int j = 0; j < q; ++j) {
        const double range = X.col(j).maxCoeff() - X.col(j).minCoeff();
        values(offset + 1 + j) =
            inverseWidth > 0 ? inverseWidth : 5.0 / std::max(range * range, 1e-12);
      }
    } else if (name == "white") {
      values(offset) = whiteVariance;
    } else if (name == "bias") {
      values(offset) = biasVariance;
    } else if (name == "linear") {
      values.segment(offset, q).setConstant(dataVariance);
    } else if (name == "periodic") {
      values(offset) = dataVariance;
    }
  });
  return values;
}

// Unit variance per dimension (the toolbox's scaling); degenerate columns get small noise.
Eigen::MatrixXd unitVarianceLatents(Eigen::MatrixXd X);

Eigen::MatrixXd pcaLatents(const Eigen::MatrixXd& centred, int q) {
  Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinU);
  const int available = static_cast<int>(std::min<Eigen::Index>(q, svd.singularValues().size()));
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(centred.rows(), q);
  X.leftCols(available) =
      svd.matrixU().leftCols(available) * svd.singularValues().head(available).asDiagonal();
  return unitVarianceLatents(std::move(X));
}

// The same start from Y Y^T = U diag(s^2) U^T (N x N) for wide data: U s are the scores the
// thin SVD gives (up to each column's sign), at N^3 instead of an SVD of the N x D data.
Eigen::MatrixXd pcaLatentsFromGram(const Eigen::MatrixXd& yyT, int q) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(yyT);
  if (eigen.info() != Eigen::Success)
    throw std::invalid_argument("the PCA start failed: no eigen-decomposition of Y Y^T");
  const Eigen::Index n = yyT.rows();
  const int available = static_cast<int>(std::min<Eigen::Index>(q, n));
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, q);
  for (int j = 0; j < available; ++j)  // eigenvalues ascending: the largest last
    X.col(j) = eigen.eigenvectors().col(n - 1 - j) *
               std::sqrt(std::max(eigen.eigenvalues()(n - 1 - j), 0.0));
  return unitVarianceLatents(std::move(X));
}

Eigen::MatrixXd unitVarianceLatents(Eigen::MatrixXd X) {
  const Eigen::Index q = X.cols();
  std::mt19937 generator(17);
  std::normal_distribution<double> normal(0.0, 1e-3);
  for (Eigen::Index j = 0; j < q; ++j) {
    const double sd = std::sqrt((X.col(j).array() - X.col(j).mean()).square().sum() /
                                std::max<Eigen::Index>(1, X.rows() - 1));
    if (sd > 1e-12) {
      X.col(j) /= sd;
    } else {
      for (Eigen::Index i = 0; i < X.rows(); ++i) X(i, j) = normal(generator);
    }
  }
  return X;
}

// Each row of the centred data less its sequence's row of `offsets` (S x D).
Eigen::MatrixXd subtractOffsets(const Eigen::MatrixXd& Y, const std::vector<RowRange>& sequences,
                                const Eigen::MatrixXd& offsets) {
  Eigen::MatrixXd out = Y;
  for (size_t s = 0; s < sequences.size(); ++s)
    out.middleRows(sequences[s].start, sequences[s].size()).rowwise() -=
        offsets.row(static_cast<Eigen::Index>(s));
  return out;
}

}  // namespace

std::string latentModelName(LatentModelKind kind) {
  switch (kind) {
    case LatentModelKind::Gplvm:
      return "gplvm";
    case LatentModelKind::BayesianGplvm:
      return "bgplvm";
    case LatentModelKind::Vgpds:
      return "vgpds";
  }
  return "unknown";
}

LatentModelKind parseLatentModelKind(const std::string& name) {
  if (name == "gplvm") return LatentModelKind::Gplvm;
  if (name == "bgplvm") return LatentModelKind::BayesianGplvm;
  if (name == "vgpds") return LatentModelKind::Vgpds;
  throw std::invalid_argument("unknown GP model '" + name + "' (expected gplvm, bgplvm or vgpds)");
}

const std::vector<std::string>& vgpdsTimeKernelChoices() {
  static const std::vector<std::string> choices = {"rbf", "matern32", "matern52", "periodic",
                                                   "rbf+periodic"};
  return choices;
}

std::string vgpdsTimeKernel(const std::string& choice) { return choice + "+bias+white"; }

GpLatentModel::GpLatentModel(const Eigen::MatrixXd& Y, std::vector<RowRange> sequences,
                             const Eigen::VectorXd& times, const GpTrainingOptions& options)
    : options_(options), sequences_(std::move(sequences)), times_(times) {
  const Eigen::Index n = Y.rows();
  if (options.latentDim < 1) throw std::invalid_argument("latent dimension Q must be at least 1");
  if (options.inducing < 1)
    throw std::invalid_argument("the number of inducing points M must be at least 1");
  if (options.inducing > n)
    throw std::invalid_argument("M = " + std::to_string(options.inducing) +
                                " inducing points exceed the " + std::to_string(n) +
                                " training rows");
  if (n < 2 || Y.cols() < 1)
    throw std::invalid_argument("GP model needs at least 2 rows and 1 column of data");
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < Y.cols(); ++c)
      if (!std::isfinite(Y(r, c)))
        throw std::invalid_argument("training data row " + std::to_string(r + 1) + " column " +
                                    std::to_string(c + 1) + " is not a finite number");
  if (options.iterations < 0 || options.fixedBetaIterations < 0)
    throw std::invalid_argument("iteration counts must not be negative");
  if (!(options.signalToNoise > 0))
    throw std::invalid_argument("the signal-to-noise ratio must be positive");
  if (sequences_.empty()) sequences_.push_back(RowRange{0, static_cast<int>(n)});
  // Every model reads its sequences (the offsets, the temporal prior): they tile the rows.
  int next = 0;
  for (const RowRange& sequence : sequences_) {
    if (sequence.start != next || sequence.end <= sequence.start || sequence.end > n)
      throw std::invalid_argument("sequence rows " + std::to_string(sequence.start) + ".." +
                                  std::to_string(sequence.end) +
                                  " do not continue the sequences before them within the " +
                                  std::to_string(n) + " training rows");
    next = sequence.end;
  }
  if (next != n)
    throw std::invalid_argument("the sequences cover " + std::to_string(next) + " of the " +
                                std::to_string(n) + " training rows");
  if (times_.size() == 0)
    times_ = Eigen::VectorXd::LinSpaced(n, 0.0, 0.05 * static_cast<double>(n - 1));
  if (times_.size() != n) throw std::invalid_argument("one time stamp per training row is needed");

  bias_ = Y.colwise().mean();
  Y_ = Y.rowwise() - bias_;
  // Wide data (raw-pixel video): the bound then costs nothing per column, and the model keeps
  // one N x D copy (the centred one) instead of two.
  if (!options.sequenceOffsets && Y_.cols() > Y_.rows())
    gram_ = std::make_shared<const DataGram>(dataGram(Y_));
  else
    original_ = Y;
  const int q = options.latentDim;
  const double dataVariance = std::max(columnVarianceMean(Y_), 1e-12);
  beta_ = options.signalToNoise / dataVariance;
  if (options.sequenceOffsets) {
    offsetVariance_ = offsetPriorVariance(Y_, sequences_, beta_);
    // Each b_s starts at its posterior mean given the sequence's rows alone, at the initial
    // noise level. The optimiser sees b_s / sd_s, sd_s that posterior's standard deviation:
    // the bound's curvature in b_s is about beta * rows, thousands of times the latent
    // parameters', and L-BFGS with one scale for all of them then crawls.
    offsets_.resize(static_cast<Eigen::Index>(sequences_.size()), Y_.cols());
    offsetScale_.resize(offsets_.rows(), offsets_.cols());
    for (size_t s = 0; s < sequences_.size(); ++s) {
      const RowRange& sequence = sequences_[s];
      const auto row = static_cast<Eigen::Index>(s);
      const Eigen::ArrayXXd v = offsetVariance_.array();
      const double dataPrecision = beta_ * sequence.size();
      const Eigen::ArrayXXd shrink = v / (v + 1.0 / dataPrecision);
      offsets_.row(row) =
          (Y_.middleRows(sequence.start, sequence.size()).colwise().mean().array() * shrink)
              .matrix();
      offsetScale_.row(row) = (dataPrecision + 1.0 / v).rsqrt().matrix();
    }
  }
  Eigen::MatrixXd X =
      gram_
          ? pcaLatentsFromGram(gram_->yyT, q)
          : pcaLatents(options.sequenceOffsets ? subtractOffsets(Y_, sequences_, offsets_) : Y_, q);
  if (!(options.initialJitter >= 0) || !std::isfinite(options.initialJitter))
    throw std::invalid_argument("the initial jitter must be a non-negative number");
  // Its own generator, so that the inducing subset below is what it is without jitter.
  std::mt19937 jitterGenerator(options.seed);
  auto addJitter = [&](Eigen::MatrixXd& m) {
    if (options.initialJitter <= 0) return;
    std::normal_distribution<double> noise(0.0, options.initialJitter);
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r) m(r, c) += noise(jitterGenerator);
  };
  addJitter(X);

  kernel_ = makeKernel(options.kernel, q);
  std::string reason;
  if (!psiStatisticsSupported(*kernel_, &reason))
    throw std::invalid_argument("kernel '" + options.kernel +
                                "' cannot be used as a mapping kernel: " + reason);
  kernel_->setValues(
      initialKernelValues(*kernel_, X, dataVariance, options.whiteVariance, dataVariance, 0.0));

  // Inducing inputs: a random subset of the initial latent means.
  std::mt19937 generator(options.seed);
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), generator);
  Z_.resize(options.inducing, q);
  for (int m = 0; m < options.inducing; ++m) Z_.row(m) = X.row(order[static_cast<size_t>(m)]);
  addJitter(Z_);

  switch (options.kind) {
    case LatentModelKind::Gplvm:
      variationalA_ = X;
      break;
    case LatentModelKind::BayesianGplvm:
      if (!(options.initialVariance > 0))
        throw std::invalid_argument("the initial latent variance must be positive");
      variationalA_ = X;
      variationalB_ = Eigen::MatrixXd::Constant(n, q, std::log(options.initialVariance));
      break;
    case LatentModelKind::Vgpds: {
      auto timeKernel = makeKernel(options.timeKernel, 1);
      // The original demo's RBF inverse width: 30 / range(t)^2 over the last sequence.
      double width = options.timeInverseWidth;
      if (width <= 0) {
        const RowRange& last = sequences_.back();
        const double range = times_.segment(last.start, last.size()).maxCoeff() -
                             times_.segment(last.start, last.size()).minCoeff();
        width = 30.0 / std::max(range * range, 1e-12);
      }
      Eigen::VectorXd timeValues =
          initialKernelValues(*timeKernel, Eigen::MatrixXd::Zero(1, 1), 1.0,
                              options.timeWhiteVariance, options.timeBiasVariance, width);
      // The demo's inverse-width line only reaches an RBF time kernel: a Matern one keeps the
      // toolbox's default length scale of 1 s (inverse width 1).
      if (options.timeInverseWidth <= 0)
        forEachComponent(*timeKernel, [&](const Kernel& component, int offset) {
          if (component.name() == "matern32" || component.name() == "matern52")
            timeValues(offset + 1) = 1.0;
        });
      if (options.timePeriod < 0 || !std::isfinite(options.timePeriod))
        throw std::invalid_argument("the starting period must be positive, got " +
                                    std::to_string(options.timePeriod));
      if (options.timePeriod > 0)
        forEachComponent(*timeKernel, [&](const Kernel& component, int offset) {
          if (component.name() == "periodic") timeValues(offset + 1) = options.timePeriod;
        });
      timeKernel->setValues(timeValues);
      prior_ = std::make_unique<TemporalPrior>(*timeKernel, times_, sequences_);
      variationalA_ = prior_->mubarFor(X);
      if (!(options.medianS > 0))
        throw std::invalid_argument("the calibrated median variance must be positive");
      variationalB_ =
          Eigen::MatrixXd::Constant(n, q, std::log(prior_->calibrateLambda(options.medianS)));
      break;
    }
  }
}

GpLatentModel::GpLatentModel(const GpLatentModel& other)
    : options_(other.options_),
      original_(other.original_),
      Y_(other.Y_),
      bias_(other.bias_),
      sequences_(other.sequences_),
      times_(other.times_),
      kernel_(other.kernel_->clone()),
      prior_(other.prior_ ? std::make_unique<TemporalPrior>(*other.prior_) : nullptr),
      variationalA_(other.variationalA_),
      variationalB_(other.variationalB_),
      Z_(other.Z_),
      offsets_(other.offsets_),
      offsetVariance_(other.offsetVariance_),
      offsetScale_(other.offsetScale_),
      beta_(other.beta_),
      gram_(other.gram_),
      fixedMask_(other.fixedMask_),
      trainedIterations_(other.trainedIterations_) {}

GpLatentModel& GpLatentModel::operator=(const GpLatentModel& other) {
  if (this != &other) *this = GpLatentModel(other);
  return *this;
}

GpLatentModel::~GpLatentModel() = default;

// The flat parameters: the variational blocks, Z, the mapping kernel, log beta, the time
// kernel (VGPDS), the training sequences' offsets (sequenceOffsets; each divided by its
// offsetScale_).
int GpLatentModel::numParameters() const {
  return static_cast<int>(betaIndex()) + 1 + (prior_ ? prior_->kernel().numParams() : 0) +
         offsetParameters();
}

Eigen::Index GpLatentModel::betaIndex() const {
  const int blocks = options_.kind == LatentModelKind::Gplvm ? 1 : 2;
  return blocks * variationalA_.size() + Z_.size() + kernel_->numParams();
}

int GpLatentModel::offsetParameters() const { return static_cast<int>(offsets_.size()); }

const Eigen::MatrixXd& GpLatentModel::dataLessOffsets(const Eigen::MatrixXd& offsets,
                                                      Eigen::MatrixXd& storage) const {
  if (offsets.size() == 0) return Y_;
  storage = subtractOffsets(Y_, sequences_, offsets);
  return storage;
}

Eigen::MatrixXd GpLatentModel::trainingSequenceOffsets() const {
  return offsets_.size()
             ? offsets_
             : Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(sequences_.size()), Y_.cols());
}

Eigen::VectorXd GpLatentModel::parameters() const {
  Eigen::VectorXd x(numParameters());
  Eigen::Index offset = 0;
  auto put = [&](const Eigen::MatrixXd& m) {
    x.segment(offset, m.size()) = Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
    offset += m.size();
  };
  put(variationalA_);
  if (options_.kind != LatentModelKind::Gplvm) put(variationalB_);
  put(Z_);
  x.segment(offset, kernel_->numParams()) = kernel_->params();
  offset += kernel_->numParams();
  x(offset++) = std::log(beta_);
  if (prior_) {
    x.segment(offset, prior_->kernel().numParams()) = prior_->kernel().params();
    offset += prior_->kernel().numParams();
  }
  put(offsets_.cwiseQuotient(offsetScale_));
  return x;
}

GpLatentModel::Unpacked GpLatentModel::unpack(const Eigen::VectorXd& x) const {
  if (x.size() != numParameters())
    throw std::invalid_argument("parameter vector has " + std::to_string(x.size()) +
                                " entries, the model " + std::to_string(numParameters()));
  Unpacked u;
  Eigen::Index offset = 0;
  auto take = [&](Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd m = Eigen::Map<const Eigen::MatrixXd>(x.data() + offset, rows, cols);
    offset += rows * cols;
    return m;
  };
  const Eigen::Index n = variationalA_.rows(), q = variationalA_.cols();
  u.a = take(n, q);
  if (options_.kind != LatentModelKind::Gplvm) u.b = take(n, q);
  u.Z = take(Z_.rows(), Z_.cols());
  u.kernelParams = x.segment(offset, kernel_->numParams());
  offset += kernel_->numParams();
  u.beta = std::exp(x(offset++));
  if (prior_) {
    u.prior = std::make_shared<TemporalPrior>(*prior_);
    const Eigen::VectorXd timeParams = x.segment(offset, prior_->kernel().numParams());
    offset += prior_->kernel().numParams();
    if (timeParams != prior_->kernel().params()) u.prior->setKernelParams(timeParams);
  }
  u.offsets = take(offsets_.rows(), offsets_.cols()).cwiseProduct(offsetScale_);
  switch (options_.kind) {
    case LatentModelKind::Gplvm:
      u.mu = u.a;
      u.S = Eigen::MatrixXd::Zero(n, q);
      break;
    case LatentModelKind::BayesianGplvm:
      u.mu = u.a;
      u.S = u.b.array().exp();
      break;
    case LatentModelKind::Vgpds:
      u.posterior = u.prior->posterior(u.a, u.b.array().exp().matrix());
      u.mu = u.posterior.mu;
      u.S = u.posterior.S;
      break;
  }
  return u;
}

void GpLatentModel::setParameters(const Eigen::VectorXd& x) {
  const Unpacked u = unpack(x);
  variationalA_ = u.a;
  variationalB_ = u.b;
  Z_ = u.Z;
  kernel_->setParams(u.kernelParams);
  beta_ = u.beta;
  offsets_ = u.offsets;
  if (prior_) prior_ = std::make_unique<TemporalPrior>(*u.prior);
}

Eigen::MatrixXd jitteredInducingCovariance(const Kernel& kernel, const Eigen::MatrixXd& Z) {
  Eigen::MatrixXd K = kernel.K(Z);
  K.diagonal().array() += kKuuJitter * std::max(K.diagonal().mean(), 1e-300);
  return K;
}

Eigen::MatrixXd inducingCovarianceGradient(const Eigen::MatrixXd& dKuu) {
  Eigen::MatrixXd dK = dKuu;
  dK.diagonal().array() += kKuuJitter * dKuu.trace() / static_cast<double>(dKuu.rows());
  return dK;
}

Eigen::MatrixXd GpLatentModel::kuu() const { return jitteredInducingCovariance(*kernel_, Z_); }

double GpLatentModel::bound(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) const {
  const Unpacked u = unpack(x);
  std::unique_ptr<Kernel> kernel = kernel_->clone();
  kernel->setParams(u.kernelParams);
  const PsiStatistics psi = computePsiStatistics(*kernel, u.mu, u.S, u.Z);
  const Eigen::MatrixXd K = jitteredInducingCovariance(*kernel, u.Z);
  Eigen::MatrixXd lessOffsets;
  const Eigen::MatrixXd& Y = dataLessOffsets(u.offsets, lessOffsets);
  const VarDtcGradients g =
      gram_ && u.offsets.size() == 0
          ? varDtcBoundFromGram(psi.psi0, psi.psi1, psi.psi2, K, *gram_, u.beta)
          : varDtcBound(psi.psi0, psi.psi1, psi.psi2, K, Y, u.beta);

  double kl = 0.0;
  switch (options_.kind) {
    case LatentModelKind::Gplvm:
      kl = 0.5 * u.mu.squaredNorm();
      break;  // -log N(X | 0, I) + const
    case LatentModelKind::BayesianGplvm:
      kl = standardNormalKl(u.mu, u.S);
      break;
    case LatentModelKind::Vgpds:
      kl = u.posterior.kl;
      break;
  }
  double value = g.bound - kl;
  if (u.offsets.size()) {  // log prod_s N(b_s | 0, diag v)
    const Eigen::ArrayXXd v = offsetVariance_.replicate(u.offsets.rows(), 1).array();
    value -= 0.5 * (u.offsets.array().square() / v + (2.0 * kPi * v).log()).sum();
  }
  if (!gradient) return value;

  const PsiGradients pg = computePsiGradients(*kernel, u.mu, u.S, u.Z, g.dPsi0, g.dPsi1, g.dPsi2);
  gradient->resize(x.size());
  Eigen::Index offset = 0;
  auto put = [&](const Eigen::MatrixXd& m) {
    gradient->segment(offset, m.size()) = Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
    offset += m.size();
  };
  switch (options_.kind) {
    case LatentModelKind::Gplvm:
      put(pg.dMu - u.mu);
      break;
    case LatentModelKind::BayesianGplvm: {
      put(pg.dMu - u.mu);
      put(logVarianceGradient(pg.dS, u.S));
      break;
    }
    case LatentModelKind::Vgpds: {
      const Eigen::MatrixXd lambda = u.b.array().exp();
      Eigen::MatrixXd dMubar, dLambda;
      u.prior->gradients(u.posterior, u.a, lambda, pg.dMu, pg.dS, dMubar, dLambda);
      put(dMubar);
      put(dLambda.cwiseProduct(lambda));  // w.r.t. log lambda
      break;
    }
  }
  const Eigen::MatrixXd dK = inducingCovarianceGradient(g.dKuu);
  put(pg.dZ + kernel->gradX(dK, u.Z));
  gradient->segment(offset, kernel->numParams()) = pg.dTheta + kernel->gradParams(dK, u.Z);
  offset += kernel->numParams();
  (*gradient)(offset++) = g.dBeta * u.beta;
  if (u.prior) {
    const Eigen::MatrixXd lambda = u.b.array().exp();
    gradient->segment(offset, u.prior->kernel().numParams()) =
        u.prior->kernelGradient(u.posterior, u.a, lambda, pg.dMu, pg.dS);
    offset += u.prior->kernel().numParams();
  }
  if (u.offsets.size()) {
    // dF/db_s = -(sum over the sequence's rows of dF/dy) = beta (sum of its residuals), and
    // the prior's -b_s / v.
    const Eigen::MatrixXd residual = Y - psi.psi1 * g.alpha;
    Eigen::MatrixXd dOffsets(u.offsets.rows(), u.offsets.cols());
    for (size_t s = 0; s < sequences_.size(); ++s) {
      const RowRange& sequence = sequences_[s];
      const auto row = static_cast<Eigen::Index>(s);
      dOffsets.row(row) =
          u.beta * residual.middleRows(sequence.start, sequence.size()).colwise().sum() -
          (u.offsets.row(row).array() / offsetVariance_.array()).matrix();
    }
    put(dOffsets.cwiseProduct(offsetScale_));
  }
  for (size_t i = 0; i < fixedMask_.size(); ++i)
    if (fixedMask_[i]) (*gradient)(static_cast<Eigen::Index>(i)) = 0.0;
  return value;
}

FitReport GpLatentModel::fit(ProgressObserver* observer, int iterations) {
  const auto start = std::chrono::steady_clock::now();
  FitReport report;
  const int total = iterations >= 0 ? iterations : options_.iterations;
  // The warm-up counts across calls, so fitting in chunks (as the GUI does) matches one call.
  const int warmUp = std::clamp(options_.fixedBetaIterations - trainedIterations_, 0, total);
  const int timeParams = prior_ ? prior_->kernel().numParams() : 0;
  const Eigen::Index betaIndex = this->betaIndex();
  const Eigen::Index kernelOffset = betaIndex - kernel_->numParams();
  auto runPhase = [&](int phaseIterations, bool fixBeta) {
    if (phaseIterations <= 0 || report.cancelled) return;
    fixedMask_.assign(static_cast<size_t>(numParameters()), false);
    // The time kernel's signal variance stays fixed (it trades off against the mapping's
    // scale), as in the original VGPDS; the rest of it is learned unless switched off.
    if (prior_) {
      forEachComponent(prior_->kernel(), [&](const Kernel& component, int offset) {
        if (isStationary(component.name()))
          fixedMask_[static_cast<size_t>(betaIndex + 1 + offset)] = true;
      });
      if (!options_.learnTimeKernel)
        for (int i = 0; i < timeParams; ++i)
          fixedMask_[static_cast<size_t>(betaIndex + 1 + i)] = true;
    }
    if (fixBeta) {
      fixedMask_[static_cast<size_t>(betaIndex)] = true;
      // ... and the signal variance of the first stationary component.
      forEachComponent(*kernel_, [&](const Kernel& component, int offset) {
        if (isStationary(component.name()))
          fixedMask_[static_cast<size_t>(kernelOffset + offset)] = true;
      });
    }
    Eigen::VectorXd x = parameters();
    OptimiserOptions optimiserOptions;
    optimiserOptions.method = options_.optimiser;
    optimiserOptions.maxIterations = phaseIterations;
    const OptimiserResult result = minimise(
        [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient) {
          const double value = bound(point, &gradient);
          gradient = -gradient;
          return -value;
        },
        x, optimiserOptions,
        [&](int, double value) {
          report.boundTrace.push_back(-value);
          if (observer)
            observer->progress(optimiserProgress(static_cast<int>(report.boundTrace.size()), total,
                                                 options_.optimiser),
                               "bound " + std::to_string(-value));
        },
        observer);
    setParameters(x);
    report.iterations += result.iterations;
    report.evaluations += result.evaluations;
    report.cancelled = result.cancelled;
    report.stopReason = result.stopReason;
  };
  runPhase(warmUp, true);
  runPhase(total - warmUp, false);
  trainedIterations_ += report.iterations;
  fixedMask_.clear();
  report.finalBound = bound();
  const double snr = columnVarianceMean(Y_) * beta_;
  if (snr < 10)
    report.warnings.push_back("signal-to-noise var(Y) * beta = " + std::to_string(snr) +
                              " is below 10: the model may explain the data as noise");
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

GpLatentModelState GpLatentModel::state() const {
  GpLatentModelState state;
  state.variationalA = variationalA_;
  state.variationalB = variationalB_;
  state.inducing = Z_;
  state.kernelValues = kernel_->values();
  state.beta = beta_;
  state.trainedIterations = trainedIterations_;
  if (prior_) state.timeKernelValues = prior_->kernel().values();
  state.sequenceOffsets = offsets_;
  return state;
}

void GpLatentModel::setState(const GpLatentModelState& state) {
  const bool needsB = options_.kind != LatentModelKind::Gplvm;
  if (state.variationalA.rows() != variationalA_.rows() ||
      state.variationalA.cols() != variationalA_.cols() ||
      (needsB && (state.variationalB.rows() != variationalA_.rows() ||
                  state.variationalB.cols() != variationalA_.cols())) ||
      state.inducing.rows() != Z_.rows() || state.inducing.cols() != Z_.cols() ||
      state.kernelValues.size() != kernel_->numParams())
    throw std::invalid_argument("model state does not fit the model (wrong sizes)");
  if (!(state.beta > 0) || !std::isfinite(state.beta))
    throw std::invalid_argument("model state: beta must be positive");
  if (state.sequenceOffsets.rows() != offsets_.rows() ||
      state.sequenceOffsets.cols() != offsets_.cols())
    throw std::invalid_argument("model state: the sequence offsets do not fit the model (" +
                                std::to_string(state.sequenceOffsets.rows()) + " x " +
                                std::to_string(state.sequenceOffsets.cols()) + ", expected " +
                                std::to_string(offsets_.rows()) + " x " +
                                std::to_string(offsets_.cols()) + ")");
  if (!state.variationalA.allFinite() || !state.variationalB.allFinite() ||
      !state.inducing.allFinite() || !state.sequenceOffsets.allFinite())
    throw std::invalid_argument("model state holds NaN or infinite values");
  if (prior_) {
    if (state.timeKernelValues.size() != prior_->kernel().numParams())
      throw std::invalid_argument("model state: wrong number of time-kernel values");
    std::unique_ptr<Kernel> timeKernel = prior_->kernel().clone();
    timeKernel->setValues(state.timeKernelValues);
    prior_->setKernelParams(timeKernel->params());
  }
  kernel_->setValues(state.kernelValues);
  variationalA_ = state.variationalA;
  variationalB_ = needsB ? state.variationalB : Eigen::MatrixXd();
  Z_ = state.inducing;
  offsets_ = state.sequenceOffsets;
  beta_ = state.beta;
  trainedIterations_ = state.trainedIterations;
}

Eigen::MatrixXd GpLatentModel::trainingData() const {
  if (gram_) return Y_.rowwise() + bias_;
  return original_;
}

Eigen::MatrixXd GpLatentModel::latentMeans() const { return unpack(parameters()).mu; }
Eigen::MatrixXd GpLatentModel::latentVariances() const { return unpack(parameters()).S; }

Eigen::VectorXd GpLatentModel::ardWeights() const {
  Eigen::VectorXd weights;
  const Eigen::VectorXd values = kernel_->values();
  forEachComponent(*kernel_, [&](const Kernel& component, int offset) {
    if (weights.size() == 0 && isStationary(component.name()))
      weights = values.segment(offset + 1, component.inputDim());
    else if (weights.size() == 0 && component.name() == "linear")
      weights = values.segment(offset, component.inputDim());
  });
  return weights;
}

std::vector<int> GpLatentModel::activeDimensions(double fraction) const {
  const Eigen::VectorXd w = ardWeights();
  std::vector<int> active;
  if (w.size() == 0) return active;
  for (Eigen::Index q = 0; q < w.size(); ++q)
    if (w(q) >= fraction * w.maxCoeff()) active.push_back(static_cast<int>(q));
  return active;
}

}  // namespace motionlab
