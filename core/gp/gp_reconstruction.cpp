// GpLatentModel, part 3 of 3: test-time reconstruction of partially observed frames (survey
// section "reconstruction"): the joint variant (the test block's latent posterior optimised
// with the training posterior of each column group) and the decoupled one (the trained
// posterior of u kept fixed), the optional per-sequence offset of the test trial, and the
// filled-in frames.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>

#include "core/gp/gp_latent_model.h"
#include "core/gp/gp_latent_model_internal.h"
#include "core/gp/psi_statistics.h"
#include "core/gp/vardtc.h"
#include "core/motion/rotation.h"  // kPi
#include "core/numerics/linalg.h"
#include "core/numerics/optimizer.h"

namespace motionlab {

using latent_model_detail::logVarianceGradient;
using latent_model_detail::offsetPriorVariance;
using latent_model_detail::stacked;
using latent_model_detail::standardNormalKl;

// Everything the reconstruction objective needs that does not change while it is optimised.
struct GpLatentModel::ReconstructionSetup {
  struct Group {
    std::vector<int> columns, testRows;
    Eigen::MatrixXd Y;  // training rows then observed test rows, the group's columns (centred)
  };
  Eigen::Index rows = 0, latent = 0;
  bool map = false;
  ReconstructionVariant variant = ReconstructionVariant::Joint;
  bool offset = false;                     // the sequence offset b* is fitted
  Eigen::RowVectorXd offsetPriorVariance;  // v_d (D)
  std::vector<Group> groups;
  PsiStatistics train;                   // fixed training statistics
  VarDtcPosterior trained;               // decoupled: the training posterior of u
  Eigen::MatrixXd K;                     // Kuu with jitter
  std::unique_ptr<TemporalPrior> prior;  // VGPDS: the test sequence as a new block of K_t
  Eigen::VectorXd start;                 // initial free parameters
  Eigen::Index blockSize() const { return rows * latent; }
  Eigen::Index offsetStart() const { return (map ? 1 : 2) * blockSize(); }
  Eigen::Index outputs() const { return offsetPriorVariance.size(); }

  struct State {
    Eigen::MatrixXd mu, S;
    TemporalPrior::Posterior posterior;
    double kl = 0;
    Eigen::RowVectorXd b;  // the sequence offset (zeros unless fitted)
  };
  State state(const Eigen::VectorXd& x) const {
    const Eigen::MatrixXd a = Eigen::Map<const Eigen::MatrixXd>(x.data(), rows, latent);
    State s;
    s.b = offset ? Eigen::RowVectorXd(x.segment(offsetStart(), outputs()).transpose())
                 : Eigen::RowVectorXd::Zero(outputs());
    if (prior) {
      const Eigen::MatrixXd lambda =
          Eigen::Map<const Eigen::MatrixXd>(x.data() + blockSize(), rows, latent).array().exp();
      s.posterior = prior->posterior(a, lambda);
      s.mu = s.posterior.mu;
      s.S = s.posterior.S;
      s.kl = s.posterior.kl;
    } else if (map) {
      s.mu = a;
      s.S = Eigen::MatrixXd::Zero(rows, latent);
      s.kl = 0.5 * a.squaredNorm();
    } else {
      s.mu = a;
      s.S = Eigen::Map<const Eigen::MatrixXd>(x.data() + blockSize(), rows, latent).array().exp();
      s.kl = standardNormalKl(s.mu, s.S);
    }
    return s;
  }
};

namespace {

double medianOf(const Eigen::VectorXd& values) {
  std::vector<double> sorted(values.data(), values.data() + values.size());
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  return sorted[sorted.size() / 2];
}

Eigen::MatrixXd selectRows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = m.row(rows[r]);
  return out;
}

Eigen::MatrixXd selectColumns(const Eigen::MatrixXd& m, const std::vector<int>& columns) {
  Eigen::MatrixXd out(m.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t k = 0; k < columns.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = m.col(columns[k]);
  return out;
}

// The decoupled objective of one column group: the expected log-likelihood of its observed test
// entries under the trained posterior of u, E[log N(y | f(x), 1/beta)] summed over rows and
// columns, with E[(y - f)^2] = y^2 - 2 y psi1 alpha + alpha' Psi2 alpha + psi0 - tr(B Psi2),
// B = Kuu^-1 - Sigma^-1 (the part of f's variance not explained by u's posterior).
// y: the group's observed test entries (rows x columns, centred).
struct DecoupledTerm {
  double value = 0, dPsi0 = 0;
  Eigen::MatrixXd dPsi1, dPsi2;
  Eigen::MatrixXd residual;  // y - psi1 alpha: d value / dy = -beta residual
};
DecoupledTerm decoupledTerm(const VarDtcPosterior& trained, const PsiStatistics& testPsi,
                            const std::vector<int>& groupColumns,
                            const Eigen::Ref<const Eigen::MatrixXd>& y, double beta) {
  const Eigen::Index rows = y.rows();
  const double columns = static_cast<double>(groupColumns.size());
  const Eigen::MatrixXd alpha = selectColumns(trained.alpha, groupColumns);
  const Eigen::MatrixXd B = trained.kuuInverse - trained.sigmaInverse;
  const Eigen::MatrixXd alphaOuter = alpha * alpha.transpose();
  DecoupledTerm term;
  const double squared = y.squaredNorm() - 2.0 * (testPsi.psi1 * alpha).cwiseProduct(y).sum() +
                         alphaOuter.cwiseProduct(testPsi.psi2).sum() +
                         columns * (testPsi.psi0 - B.cwiseProduct(testPsi.psi2).sum());
  term.value = -0.5 * static_cast<double>(rows) * columns * std::log(2.0 * kPi / beta) -
               0.5 * beta * squared;
  term.dPsi0 = -0.5 * beta * columns;
  term.residual = y - testPsi.psi1 * alpha;
  term.dPsi1 = beta * y * alpha.transpose();
  term.dPsi2 = -0.5 * beta * (alphaOuter - columns * B);
  return term;
}

}  // namespace

std::string reconstructionVariantName(ReconstructionVariant variant) {
  return variant == ReconstructionVariant::Joint ? "joint" : "decoupled";
}

ReconstructionVariant parseReconstructionVariant(const std::string& name) {
  if (name == "joint") return ReconstructionVariant::Joint;
  if (name == "decoupled") return ReconstructionVariant::Decoupled;
  throw std::invalid_argument("unknown reconstruction variant '" + name +
                              "' (expected joint or decoupled)");
}

std::shared_ptr<const GpLatentModel::ReconstructionSetup> GpLatentModel::prepareReconstruction(
    const Eigen::MatrixXd& test, const Eigen::VectorXd& testTimes,
    ReconstructionOptions options) const {
  const ReconstructionVariant variant = options.variant;
  const Eigen::Index t = test.rows(), d = Y_.cols(), q = latentDim();
  if (test.cols() != d)
    throw std::invalid_argument("test data have " + std::to_string(test.cols()) +
                                " columns, the model " + std::to_string(d));
  if (t < 1) throw std::invalid_argument("no test rows");
  if (prior_ && testTimes.size() != t)
    throw std::invalid_argument("one time stamp per test row is needed");
  for (Eigen::Index r = 0; r < t; ++r)
    for (Eigen::Index c = 0; c < d; ++c)
      if (std::isinf(test(r, c))) throw std::invalid_argument("test data hold an infinite value");

  auto setup = std::make_shared<ReconstructionSetup>();
  setup->rows = t;
  setup->latent = q;
  setup->map = options_.kind == LatentModelKind::Gplvm;
  setup->variant = variant;
  setup->offset = options.sequenceOffset;
  // Unit prior variances stand in when the offset is not fitted (then b = 0 throughout).
  setup->offsetPriorVariance =
      options.sequenceOffset ? sequenceOffsetPriorVariance() : Eigen::RowVectorXd::Ones(d);
  // The mapping was fitted to the training data less their sequences' offsets.
  Eigen::MatrixXd lessOffsets;
  const Eigen::MatrixXd& trainingY = dataLessOffsets(offsets_, lessOffsets);
  // Columns grouped by which test rows observe them: each group is one VarDTC term.
  const Eigen::MatrixXd centred = test.rowwise() - bias_;
  std::map<std::vector<bool>, std::vector<int>> patterns;
  for (Eigen::Index c = 0; c < d; ++c) {
    std::vector<bool> observed(static_cast<size_t>(t));
    for (Eigen::Index r = 0; r < t; ++r) observed[static_cast<size_t>(r)] = !std::isnan(test(r, c));
    patterns[observed].push_back(static_cast<int>(c));
  }
  for (const auto& [observed, columns] : patterns) {
    ReconstructionSetup::Group g;
    g.columns = columns;
    for (Eigen::Index r = 0; r < t; ++r)
      if (observed[static_cast<size_t>(r)]) g.testRows.push_back(static_cast<int>(r));
    g.Y.resize(Y_.rows() + static_cast<Eigen::Index>(g.testRows.size()),
               static_cast<Eigen::Index>(columns.size()));
    for (size_t k = 0; k < columns.size(); ++k) {
      g.Y.col(static_cast<Eigen::Index>(k)).head(Y_.rows()) = trainingY.col(columns[k]);
      for (size_t r = 0; r < g.testRows.size(); ++r)
        g.Y(Y_.rows() + static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) =
            centred(g.testRows[r], columns[k]);
    }
    setup->groups.push_back(std::move(g));
  }

  const Unpacked u = unpack(parameters());
  setup->train = computePsiStatistics(*kernel_, u.mu, u.S, Z_);
  setup->K = kuu();
  if (variant == ReconstructionVariant::Decoupled)
    setup->trained =
        varDtcPosterior(setup->train.psi1, setup->train.psi2, setup->K, trainingY, beta_);

  // Every test row starts at the latent mean of the training row nearest on its present columns
  // (VGPDS: smoothed in time, below).
  Eigen::MatrixXd initMu(t, q);
  for (Eigen::Index r = 0; r < t; ++r) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index bestRow = 0;
    for (Eigen::Index n = 0; n < Y_.rows(); ++n) {
      double distance = 0;
      for (Eigen::Index c = 0; c < d; ++c)
        if (!std::isnan(centred(r, c)))
          distance += (Y_(n, c) - centred(r, c)) * (Y_(n, c) - centred(r, c));
      if (distance < best) {
        best = distance;
        bestRow = n;
      }
    }
    initMu.row(r) = u.mu.row(bestRow);
  }
  const Eigen::Index block = setup->blockSize();
  setup->start.resize(setup->offsetStart() + (setup->offset ? d : 0));
  if (setup->offset) setup->start.tail(d).setZero();
  if (prior_) {
    setup->prior = std::make_unique<TemporalPrior>(
        prior_->kernel(), testTimes, std::vector<RowRange>{RowRange{0, static_cast<int>(t)}});
    // The nearest-neighbour latents jump between training frames; start from them smoothed
    // by the temporal prior, as observations with the trained posterior's median variance.
    Eigen::VectorXd noise(q);
    for (Eigen::Index j = 0; j < q; ++j) noise(j) = medianOf(u.S.col(j));
    const Eigen::MatrixXd mubar = setup->prior->smoothedMubarFor(initMu, noise);
    setup->start.head(block) = Eigen::Map<const Eigen::VectorXd>(mubar.data(), block);
    // Test precisions start where training ended: the median trained lambda per dimension.
    for (Eigen::Index j = 0; j < q; ++j)
      setup->start.segment(block + j * t, t).setConstant(medianOf(variationalB_.col(j)));
  } else {
    setup->start.head(block) = Eigen::Map<const Eigen::VectorXd>(initMu.data(), block);
    // Test variances start at the median trained variance per dimension.
    if (!setup->map)
      for (Eigen::Index j = 0; j < q; ++j)
        setup->start.segment(block + j * t, t).setConstant(medianOf(variationalB_.col(j)));
  }
  return setup;
}

namespace {
// A group's data (training rows, then its observed test rows) with the sequence offset taken
// off the test rows: g.Y itself when there is no offset, else a copy in `storage`.
template <typename Setup, typename Group>
const Eigen::MatrixXd& groupData(const Setup& setup, const Group& g, const Eigen::RowVectorXd& b,
                                 Eigen::MatrixXd& storage) {
  if (!setup.offset || g.testRows.empty()) return g.Y;
  storage = g.Y;
  const Eigen::Index observed = static_cast<Eigen::Index>(g.testRows.size());
  for (size_t k = 0; k < g.columns.size(); ++k)
    storage.col(static_cast<Eigen::Index>(k)).tail(observed).array() -= b(g.columns[k]);
  return storage;
}
}  // namespace

double GpLatentModel::reconstructionBound(const ReconstructionSetup& setup,
                                          const Eigen::VectorXd& x,
                                          Eigen::VectorXd* gradient) const {
  const Eigen::Index t = setup.rows, q = setup.latent, block = setup.blockSize();
  const ReconstructionSetup::State s = setup.state(x);
  double value = -s.kl;
  Eigen::RowVectorXd dB = Eigen::RowVectorXd::Zero(setup.outputs());
  if (setup.offset) {  // log N(b | 0, diag v)
    const Eigen::ArrayXXd v = setup.offsetPriorVariance.array();
    value -= 0.5 * (s.b.array().square() / v + (2.0 * kPi * v).log()).sum();
    dB = -(s.b.array() / v).matrix();
  }
  Eigen::MatrixXd dMu = Eigen::MatrixXd::Zero(t, q), dS = Eigen::MatrixXd::Zero(t, q);
  for (const ReconstructionSetup::Group& g : setup.groups) {
    const bool decoupled = setup.variant == ReconstructionVariant::Decoupled;
    if (decoupled && g.testRows.empty()) continue;  // no term: nothing observed
    const Eigen::MatrixXd muG = selectRows(s.mu, g.testRows), sG = selectRows(s.S, g.testRows);
    const PsiStatistics testPsi = computePsiStatistics(*kernel_, muG, sG, Z_);
    Eigen::MatrixXd shifted;
    const Eigen::MatrixXd& Y = groupData(setup, g, s.b, shifted);
    const Eigen::Index observedRows = testPsi.psi1.rows();
    // dF/db_c = -(sum over the observed test rows of dF/dy_rc) = beta (sum of the residuals).
    auto addOffsetGradient = [&](const Eigen::MatrixXd& residual) {
      if (!setup.offset) return;
      const Eigen::RowVectorXd sums = beta_ * residual.colwise().sum();
      for (size_t k = 0; k < g.columns.size(); ++k)
        dB(g.columns[k]) += sums(static_cast<Eigen::Index>(k));
    };
    if (decoupled) {
      const DecoupledTerm term =
          decoupledTerm(setup.trained, testPsi, g.columns, Y.bottomRows(observedRows), beta_);
      value += term.value;
      if (!gradient) continue;
      addOffsetGradient(term.residual);
      const PsiGradients pg =
          computePsiGradients(*kernel_, muG, sG, Z_, term.dPsi0, term.dPsi1, term.dPsi2);
      for (size_t r = 0; r < g.testRows.size(); ++r) {
        dMu.row(g.testRows[r]) += pg.dMu.row(static_cast<Eigen::Index>(r));
        dS.row(g.testRows[r]) += pg.dS.row(static_cast<Eigen::Index>(r));
      }
      continue;
    }
    const PsiStatistics joint = stacked(setup.train, testPsi);
    const VarDtcGradients vg = varDtcBound(joint.psi0, joint.psi1, joint.psi2, setup.K, Y, beta_);
    value += vg.bound;
    if (!gradient || g.testRows.empty()) continue;
    addOffsetGradient(Y.bottomRows(observedRows) - testPsi.psi1 * vg.alpha);
    const PsiGradients pg = computePsiGradients(*kernel_, muG, sG, Z_, vg.dPsi0,
                                                vg.dPsi1.bottomRows(testPsi.psi1.rows()), vg.dPsi2);
    for (size_t r = 0; r < g.testRows.size(); ++r) {
      dMu.row(g.testRows[r]) += pg.dMu.row(static_cast<Eigen::Index>(r));
      dS.row(g.testRows[r]) += pg.dS.row(static_cast<Eigen::Index>(r));
    }
  }
  if (!gradient) return value;
  gradient->resize(x.size());
  if (setup.offset) gradient->tail(setup.outputs()) = dB.transpose();
  const Eigen::MatrixXd a = Eigen::Map<const Eigen::MatrixXd>(x.data(), t, q);
  if (setup.prior) {
    const Eigen::MatrixXd lambda =
        Eigen::Map<const Eigen::MatrixXd>(x.data() + block, t, q).array().exp();
    Eigen::MatrixXd dA, dLambda;
    setup.prior->gradients(s.posterior, a, lambda, dMu, dS, dA, dLambda);
    gradient->head(block) = Eigen::Map<const Eigen::VectorXd>(dA.data(), block);
    const Eigen::MatrixXd dLogLambda = dLambda.cwiseProduct(lambda);
    gradient->segment(block, block) = Eigen::Map<const Eigen::VectorXd>(dLogLambda.data(), block);
  } else if (setup.map) {
    const Eigen::MatrixXd dA = dMu - a;
    gradient->head(block) = Eigen::Map<const Eigen::VectorXd>(dA.data(), block);
  } else {
    const Eigen::MatrixXd dA = dMu - s.mu;
    const Eigen::MatrixXd dLogS = logVarianceGradient(dS, s.S);
    gradient->head(block) = Eigen::Map<const Eigen::VectorXd>(dA.data(), block);
    gradient->segment(block, block) = Eigen::Map<const Eigen::VectorXd>(dLogS.data(), block);
  }
  return value;
}

double GpLatentModel::reconstructionBound(const Eigen::MatrixXd& test,
                                          const Eigen::VectorXd& testTimes,
                                          const Eigen::VectorXd& x, Eigen::VectorXd* gradient,
                                          ReconstructionOptions options) const {
  return reconstructionBound(*prepareReconstruction(test, testTimes, options), x, gradient);
}

Eigen::VectorXd GpLatentModel::reconstructionStart(const Eigen::MatrixXd& test,
                                                   const Eigen::VectorXd& testTimes,
                                                   ReconstructionOptions options) const {
  return prepareReconstruction(test, testTimes, options)->start;
}

Eigen::RowVectorXd GpLatentModel::sequenceOffsetPriorVariance() const {
  // A model with training offsets keeps the prior they were fitted under (floored at the
  // initial beta).
  return offsetVariance_.size() ? offsetVariance_ : offsetPriorVariance(Y_, sequences_, beta_);
}

Reconstruction GpLatentModel::reconstruct(const Eigen::MatrixXd& test,
                                          const Eigen::VectorXd& testTimes, int iterations,
                                          ProgressObserver* observer,
                                          ReconstructionOptions options) const {
  const auto startTime = std::chrono::steady_clock::now();
  const auto setup = prepareReconstruction(test, testTimes, options);
  Eigen::VectorXd x = setup->start;
  Reconstruction result;
  OptimiserOptions optimiserOptions;
  optimiserOptions.maxIterations = iterations;
  const OptimiserResult run = minimise(
      [&](const Eigen::VectorXd& point, Eigen::VectorXd& gradient) {
        const double value = reconstructionBound(*setup, point, &gradient);
        gradient = -gradient;
        return -value;
      },
      x, optimiserOptions,
      [&](int evaluation, double value) {
        result.report.boundTrace.push_back(-value);
        if (observer)
          observer->progress(optimiserProgress(evaluation, iterations),
                             "bound " + std::to_string(-value));
      },
      observer);
  result.report.iterations = run.iterations;
  result.report.evaluations = run.evaluations;
  result.report.cancelled = run.cancelled;
  result.report.stopReason = run.stopReason;
  result.report.finalBound = -run.value;

  const ReconstructionSetup::State s = setup->state(x);
  result.latentMean = s.mu;
  result.latentVariance = s.S;
  result.sequenceOffset = s.b;
  result.filled = test;
  // Each group's columns are predicted at the rows it does not observe, from the posterior of
  // that group (training rows plus the test rows that observe those columns).
  const Eigen::Index t = setup->rows;
  const PsiStatistics all = computePsiStatistics(*kernel_, s.mu, s.S, Z_);
  for (const ReconstructionSetup::Group& g : setup->groups) {
    if (static_cast<Eigen::Index>(g.testRows.size()) == t) continue;
    VarDtcPosterior posterior;
    if (setup->variant == ReconstructionVariant::Decoupled) {
      posterior.alpha = selectColumns(setup->trained.alpha, g.columns);
    } else {
      const Eigen::MatrixXd muG = selectRows(s.mu, g.testRows), sG = selectRows(s.S, g.testRows);
      const PsiStatistics joint =
          stacked(setup->train, computePsiStatistics(*kernel_, muG, sG, Z_));
      Eigen::MatrixXd shifted;
      posterior = varDtcPosterior(joint.psi1, joint.psi2, setup->K,
                                  groupData(*setup, g, s.b, shifted), beta_);
    }
    std::set<int> observed(g.testRows.begin(), g.testRows.end());
    for (Eigen::Index r = 0; r < t; ++r) {
      if (observed.count(static_cast<int>(r))) continue;
      const Eigen::RowVectorXd prediction = all.psi1.row(r) * posterior.alpha;
      for (size_t k = 0; k < g.columns.size(); ++k)
        result.filled(r, g.columns[k]) =
            prediction(static_cast<Eigen::Index>(k)) + s.b(g.columns[k]) + bias_(g.columns[k]);
    }
  }
  result.report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - startTime).count();
  return result;
}

}  // namespace motionlab
