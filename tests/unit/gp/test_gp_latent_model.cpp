// Unit tests of the GP latent variable models (core/gp/gp_latent_model.h).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/gp/gp_latent_model.h"

using namespace motionlab;

namespace {

// Two sequences of latent sine waves (two true dimensions) mapped through a random
// nonlinear function into D outputs, plus noise.
struct Synthetic {
  Eigen::MatrixXd Y;
  std::vector<RowRange> sequences;
  Eigen::VectorXd times;
};

Synthetic synthetic(int perSequence, int d, double noise, unsigned seed, int sequences = 2) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd W1(2, 6), W2(6, d);
  for (int i = 0; i < W1.size(); ++i) W1.data()[i] = normal(generator);
  for (int i = 0; i < W2.size(); ++i) W2.data()[i] = normal(generator);
  Synthetic s;
  const int n = sequences * perSequence;
  s.Y.resize(n, d);
  s.times.resize(n);
  for (int sequence = 0; sequence < sequences; ++sequence) {
    s.sequences.push_back(RowRange{sequence * perSequence, (sequence + 1) * perSequence});
    for (int i = 0; i < perSequence; ++i) {
      const int row = sequence * perSequence + i;
      const double t = 0.05 * i;
      s.times(row) = t;
      Eigen::RowVectorXd x(2);
      x << std::sin(2.0 * t + sequence), std::cos(3.1 * t + 0.5 * sequence);
      const Eigen::RowVectorXd hidden = (x * W1).array().tanh();
      s.Y.row(row) = hidden * W2;
      for (int c = 0; c < d; ++c) s.Y(row, c) += noise * normal(generator);
    }
  }
  return s;
}

void checkGradient(LatentModelKind kind, bool sequenceOffsets = false) {
  const Synthetic s = synthetic(6, 3, 0.1, 1);
  GpTrainingOptions options;
  options.kind = kind;
  options.latentDim = 2;
  options.inducing = 4;
  options.kernel = "rbf+white+bias";
  options.sequenceOffsets = sequenceOffsets;
  const GpLatentModel model(s.Y, s.sequences, s.times, options);
  // The training sequences' offsets are the last S x D parameters.
  const int plain = GpLatentModel(s.Y, s.sequences, s.times,
                                  [&] {
                                    GpTrainingOptions o = options;
                                    o.sequenceOffsets = false;
                                    return o;
                                  }())
                        .numParameters();
  EXPECT_EQ(model.numParameters(), plain + (sequenceOffsets ? 2 * 3 : 0));
  std::mt19937 generator(3);
  std::normal_distribution<double> normal(0.0, 0.1);
  Eigen::VectorXd x = model.parameters();
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
  Eigen::VectorXd gradient;
  model.bound(x, &gradient);
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = 1e-5;
    Eigen::VectorXd plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    const double numeric = (model.bound(plus, nullptr) - model.bound(minus, nullptr)) / (2 * h);
    EXPECT_NEAR(gradient(i), numeric, 2e-5 * std::max(1.0, std::abs(numeric)))
        << latentModelName(kind) << (sequenceOffsets ? " with sequence offsets" : "")
        << " parameter " << i << " of " << x.size();
  }
}

// A GP-LVM trained briefly on the first two of three short synthetic sequences; the third is
// the test sequence, with columns 0 and 2 hidden in its second half.
struct SmallGplvmTask {
  GpLatentModel model;
  Eigen::MatrixXd test;
  Eigen::VectorXd times;
};
SmallGplvmTask smallGplvmTask() {
  const Synthetic s = synthetic(10, 4, 0.1, 6, 3);
  GpTrainingOptions options;
  options.kind = LatentModelKind::Gplvm;
  options.latentDim = 2;
  options.inducing = 6;
  options.iterations = 10;
  options.fixedBetaIterations = 3;
  GpLatentModel model(s.Y.topRows(20), {RowRange{0, 10}, RowRange{10, 20}}, s.times.head(20),
                      options);
  model.fit();
  Eigen::MatrixXd test = s.Y.bottomRows(10);
  for (int r = 5; r < 10; ++r) test(r, 0) = test(r, 2) = std::nan("");
  return SmallGplvmTask{std::move(model), std::move(test), s.times.tail(10)};
}

double rmsError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

}  // namespace

TEST(GpLatentModel, GplvmBoundGradientMatchesFiniteDifferences) {
  checkGradient(LatentModelKind::Gplvm);
}
TEST(GpLatentModel, BayesianGplvmBoundGradientMatchesFiniteDifferences) {
  checkGradient(LatentModelKind::BayesianGplvm);
}
TEST(GpLatentModel, VgpdsBoundGradientMatchesFiniteDifferences) {
  checkGradient(LatentModelKind::Vgpds);
}
TEST(GpLatentModel, BoundGradientWithTrainingSequenceOffsetsMatchesFiniteDifferences) {
  for (LatentModelKind kind :
       {LatentModelKind::Gplvm, LatentModelKind::BayesianGplvm, LatentModelKind::Vgpds})
    checkGradient(kind, true);
}

TEST(GpLatentModel, TrainingRaisesTheBoundAndKeepsItFinite) {
  const Synthetic s = synthetic(30, 6, 0.05, 2);
  GpTrainingOptions options;
  options.kind = LatentModelKind::BayesianGplvm;
  options.latentDim = 3;
  options.inducing = 10;
  options.iterations = 60;
  options.fixedBetaIterations = 20;
  GpLatentModel model(s.Y, s.sequences, s.times, options);
  const double before = model.bound();
  const FitReport report = model.fit();
  EXPECT_GT(report.finalBound, before + 10.0);
  EXPECT_TRUE(std::isfinite(report.finalBound));
  EXPECT_FALSE(report.boundTrace.empty());
  EXPECT_EQ(report.finalBound, model.bound());
}

// A small VGPDS for the time kernel's start: its last sequence spans 1 s.
GpTrainingOptions smallVgpdsOptions() {
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 2;
  options.inducing = 5;
  return options;
}

TEST(GpLatentModel, VgpdsTimeKernelStartsAsTheOriginalDemo) {
  // RBF: inverse width 30 / range(t)^2 of the last sequence; Matern: the toolbox's length
  // scale 1 (the demo's inverse-width line does not reach it). Variance 1, bias and white 0.135.
  const Synthetic s = synthetic(21, 3, 0.1, 4);  // last sequence spans 1 s
  GpTrainingOptions options = smallVgpdsOptions();
  for (const std::string base : {"rbf", "matern32", "matern52"}) {
    options.timeKernel = base + "+bias+white";
    const GpLatentModel model(s.Y, s.sequences, s.times, options);
    const Eigen::VectorXd values = model.state().timeKernelValues;
    ASSERT_EQ(values.size(), 4) << base;
    EXPECT_DOUBLE_EQ(values(0), 1.0) << base;
    EXPECT_NEAR(values(1), base == "rbf" ? 30.0 : 1.0, 1e-12) << base;
    EXPECT_DOUBLE_EQ(values(2), 0.135) << base;
    EXPECT_DOUBLE_EQ(values(3), 0.135) << base;
  }
}

// The starting period of a periodic time kernel (a walk's stride; the kernel's own start of 1
// time unit made the CMU-35 model switch its periodic part off).
TEST(GpLatentModel, VgpdsPeriodicTimeKernelStartsAtTheGivenPeriod) {
  const Synthetic s = synthetic(21, 3, 0.1, 4);
  GpTrainingOptions options = smallVgpdsOptions();
  options.timeKernel = "rbf+periodic+bias+white";
  // values: rbf (variance, inverse width), periodic (variance, period, length scale), bias, white
  EXPECT_DOUBLE_EQ(GpLatentModel(s.Y, s.sequences, s.times, options).state().timeKernelValues(3),
                   1.0);
  options.timePeriod = 1.59;
  const Eigen::VectorXd values =
      GpLatentModel(s.Y, s.sequences, s.times, options).state().timeKernelValues;
  ASSERT_EQ(values.size(), 7);
  EXPECT_DOUBLE_EQ(values(3), 1.59);
  EXPECT_NEAR(values(1), 30.0, 1e-12);  // the RBF part as before
  options.timePeriod = -1.0;
  EXPECT_THROW(GpLatentModel(s.Y, s.sequences, s.times, options), std::invalid_argument);
}

// Records the progress fractions a fit reports.
class FractionRecorder : public ProgressObserver {
 public:
  void progress(double fraction, const std::string&) override { fractions.push_back(fraction); }
  std::vector<double> fractions;
};

TEST(GpLatentModel, FitAndReconstructionProgressRunsToTheEndInOrder) {
  // The bar used to read evaluations / 2 as iterations and stopped near 50%.
  const Synthetic s = synthetic(30, 6, 0.05, 2);
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 2;
  options.inducing = 8;
  options.iterations = 40;
  options.fixedBetaIterations = 10;
  GpLatentModel model(s.Y, s.sequences, s.times, options);
  FractionRecorder fit;
  const FitReport report = model.fit(&fit);
  ASSERT_EQ(report.iterations, 40) << report.stopReason;
  Eigen::MatrixXd test = s.Y.topRows(20);
  test.block(10, 0, 10, 2).setConstant(std::numeric_limits<double>::quiet_NaN());
  FractionRecorder reconstruction;
  model.reconstruct(test, s.times.head(20), 30, &reconstruction);
  for (const auto* recorder : {&fit, &reconstruction}) {
    ASSERT_FALSE(recorder->fractions.empty());
    for (size_t i = 1; i < recorder->fractions.size(); ++i)
      EXPECT_GE(recorder->fractions[i], recorder->fractions[i - 1]);
    EXPECT_LE(recorder->fractions.back(), 1.0);
  }
  EXPECT_GT(fit.fractions.back(), 0.9);
  if (reconstruction.fractions.size() >= 30) {
    EXPECT_GT(reconstruction.fractions.back(), 0.9);
  }
}

// With every training offset at 0 the random-effects bound is the plain model's bound at the
// same parameters plus only the offsets' log prior density at 0.
TEST(GpLatentModel, TrainingOffsetsAtZeroAddOnlyTheirPriorToThePlainBound) {
  const Synthetic s = synthetic(6, 3, 0.1, 1, 3);
  for (LatentModelKind kind :
       {LatentModelKind::Gplvm, LatentModelKind::BayesianGplvm, LatentModelKind::Vgpds}) {
    GpTrainingOptions options;
    options.kind = kind;
    options.latentDim = 2;
    options.inducing = 4;
    const GpLatentModel plain(s.Y, s.sequences, s.times, options);
    options.sequenceOffsets = true;
    const GpLatentModel withOffsets(s.Y, s.sequences, s.times, options);
    std::mt19937 generator(5);
    std::normal_distribution<double> normal(0.0, 0.1);
    Eigen::VectorXd x = plain.parameters();
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
    Eigen::VectorXd extended = Eigen::VectorXd::Zero(withOffsets.numParameters());
    extended.head(x.size()) = x;
    const Eigen::RowVectorXd v = withOffsets.sequenceOffsetPriorVariance();
    const double logPriorAtZero = -0.5 * 3.0 * (2.0 * M_PI * v.array()).log().sum();
    const double expected = plain.bound(x, nullptr) + logPriorAtZero;
    EXPECT_NEAR(withOffsets.bound(extended, nullptr), expected, 1e-9 * std::abs(expected))
        << latentModelName(kind);
    // The constructor starts b_s at the sequence's mean shrunk by the prior.
    const Eigen::MatrixXd start = withOffsets.trainingSequenceOffsets();
    const Eigen::RowVectorXd firstMean = s.Y.topRows(6).colwise().mean() - s.Y.colwise().mean();
    for (Eigen::Index c = 0; c < 3; ++c) {
      EXPECT_GT(start(0, c) * firstMean(c), 0.0);
      EXPECT_LT(std::abs(start(0, c)), std::abs(firstMean(c)));
    }
  }
}

// A VGPDS trained with offsets on sequences shifted by their own constant "posture": its
// predictions at a training sequence's own time stamps (and its samples from that sequence)
// include that sequence's offset, and fit the data far better with it than without it.
TEST(GpLatentModel, PredictionsAndSamplesOfATrainingSequenceCarryItsOffset) {
  Synthetic s = synthetic(30, 4, 0.05, 12, 3);
  Eigen::MatrixXd shift(3, 4);
  shift << 0.9, -0.6, 0.0, 0.4, -0.7, 0.5, 0.8, -0.3, 0.1, 0.2, -0.9, 0.6;
  for (int q = 0; q < 3; ++q) s.Y.middleRows(s.sequences[q].start, 30).rowwise() += shift.row(q);
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 3;
  options.inducing = 10;
  options.iterations = 150;
  options.fixedBetaIterations = 20;
  options.sequenceOffsets = true;
  GpLatentModel model(s.Y, s.sequences, s.times, options);
  model.fit();
  const Eigen::MatrixXd offsets = model.trainingSequenceOffsets();
  for (int q = 0; q < 3; ++q) {
    const Eigen::MatrixXd data = s.Y.middleRows(s.sequences[q].start, 30);
    Eigen::MatrixXd mean;
    model.predictFromTimes(static_cast<size_t>(q), s.times.segment(s.sequences[q].start, 30), mean);
    const Eigen::MatrixXd without = mean.rowwise() - offsets.row(q);
    EXPECT_LT(rmsError(mean, data), 0.5 * rmsError(without, data)) << "sequence " << q;
    // A sample re-drawn over the sequence's own time span sits at its level too.
    const GpLatentModel::SampledSequence drawn =
        model.sampleSequence(static_cast<size_t>(q), s.times.segment(s.sequences[q].start, 30), 4);
    const Eigen::RowVectorXd level = data.colwise().mean();
    const Eigen::RowVectorXd sampled = drawn.frames.colwise().mean();
    EXPECT_LT((sampled - level).norm(), (sampled - offsets.row(q) - level).norm())
        << "sequence " << q;
  }
}

TEST(GpLatentModel, VgpdsFindsTheLatentDimensionalityAndBeatsTheStaticModelOnHeldOutFrames) {
  const Synthetic train = synthetic(60, 8, 0.05, 4);
  GpTrainingOptions options;
  options.latentDim = 5;
  options.inducing = 15;
  options.iterations = 250;
  options.fixedBetaIterations = 30;
  options.kind = LatentModelKind::Vgpds;
  GpLatentModel dynamic(train.Y, train.sequences, train.times, options);
  dynamic.fit();
  options.kind = LatentModelKind::BayesianGplvm;
  GpLatentModel staticModel(train.Y, train.sequences, train.times, options);
  staticModel.fit();

  // ARD: the two true latent dimensions stand out, the rest are switched off.
  const std::vector<int> active = dynamic.activeDimensions(0.05);
  EXPECT_GE(active.size(), 2u);
  EXPECT_LE(active.size(), 3u);

  // A new sequence (a third phase, never seen in training): in its second half only one of
  // the eight outputs is observed, so a frame on its own is ambiguous and the dynamics must
  // carry the first half's information forward.
  const Synthetic three = synthetic(60, 8, 0.05, 4, 3);
  const Eigen::MatrixXd test = three.Y.bottomRows(60).topRows(40);
  const Eigen::VectorXd testTimes = three.times.tail(60).head(40);
  Eigen::MatrixXd observed = test;
  for (int r = 20; r < 40; ++r)
    for (int c = 0; c < 7; ++c) observed(r, c) = std::nan("");
  const Reconstruction vgpds = dynamic.reconstruct(observed, testTimes, 150);
  const Reconstruction bgplvm = staticModel.reconstruct(observed, testTimes, 150);
  const Eigen::MatrixXd truth = test.block(20, 0, 20, 7);
  const double errorDynamic = rmsError(vgpds.filled.block(20, 0, 20, 7), truth);
  const double errorStatic = rmsError(bgplvm.filled.block(20, 0, 20, 7), truth);
  const Eigen::RowVectorXd trainMean = train.Y.leftCols(7).colwise().mean();
  const double errorMean =
      rmsError(Eigen::MatrixXd(truth.rowwise() - trainMean), Eigen::MatrixXd::Zero(20, 7));
  EXPECT_LT(errorDynamic, 0.5 * errorMean) << "static " << errorStatic;
  EXPECT_LT(errorDynamic, errorStatic) << "mean " << errorMean;
  // The decoupled variant keeps the training posterior fixed; the dynamics still carry it.
  const Reconstruction decoupled =
      dynamic.reconstruct(observed, testTimes, 150, nullptr, ReconstructionVariant::Decoupled);
  EXPECT_LT(rmsError(decoupled.filled.block(20, 0, 20, 7), truth), 0.5 * errorMean);
  EXPECT_EQ(decoupled.filled.topRows(20), observed.topRows(20));
  // Observed entries are returned untouched.
  EXPECT_EQ(vgpds.filled.topRows(20), observed.topRows(20));
}

TEST(GpLatentModel, SampledSequencesAreReproducibleAndFollowTheTrainedSequence) {
  const Synthetic s = synthetic(40, 6, 0.05, 3);
  GpTrainingOptions options;
  options.latentDim = 3;
  options.inducing = 10;
  options.iterations = 40;
  options.fixedBetaIterations = 10;
  GpLatentModel model(s.Y, s.sequences, s.times, options);
  model.fit();
  const RowRange first = model.sequences()[0];
  // Re-drawn at the training times, the sequence stays close to the data it was trained on.
  const Eigen::VectorXd times = model.times().segment(first.start, first.size());
  const GpLatentModel::SampledSequence a = model.sampleSequence(0, times, 5),
                                       b = model.sampleSequence(0, times, 5),
                                       c = model.sampleSequence(0, times, 6);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_GT((a.frames - c.frames).norm(), 0.0);
  ASSERT_EQ(a.frames.rows(), first.size());
  ASSERT_EQ(a.frames.cols(), s.Y.cols());
  const Eigen::MatrixXd data = s.Y.middleRows(first.start, first.size());
  const Eigen::RowVectorXd mean = s.Y.colwise().mean();
  EXPECT_LT(rmsError(a.frames, data),
            0.5 * rmsError(Eigen::MatrixXd(data.rowwise() - mean),
                           Eigen::MatrixXd::Zero(data.rows(), data.cols())));
  EXPECT_THROW(model.sampleSequence(7, times, 1), std::invalid_argument);
  options.kind = LatentModelKind::BayesianGplvm;
  const GpLatentModel staticModel(s.Y, s.sequences, s.times, options);
  EXPECT_THROW(staticModel.sampleSequence(0, times, 1), std::invalid_argument);
}

TEST(GpLatentModel, RejectsImpossibleOptionsAndBadData) {
  const Synthetic s = synthetic(6, 3, 0.1, 5);
  GpTrainingOptions options;
  options.latentDim = 0;
  EXPECT_THROW(GpLatentModel(s.Y, s.sequences, s.times, options), std::invalid_argument);
  options.latentDim = 2;
  options.inducing = 13;
  EXPECT_THROW(GpLatentModel(s.Y, s.sequences, s.times, options), std::invalid_argument);
  options.inducing = 4;
  options.kernel = "wiggly";
  EXPECT_THROW(GpLatentModel(s.Y, s.sequences, s.times, options), std::invalid_argument);
  options.kernel = "rbf+white";
  Eigen::MatrixXd bad = s.Y;
  bad(3, 1) = std::nan("");
  EXPECT_THROW(GpLatentModel(bad, s.sequences, s.times, options), std::invalid_argument);
  EXPECT_THROW(parseLatentModelKind("gpxyz"), std::invalid_argument);
  // Training offsets need two sequences (their prior comes from the spread of the sequences'
  // means) and sequences that fit the rows.
  options.sequenceOffsets = true;
  EXPECT_THROW(GpLatentModel(s.Y, {RowRange{0, 12}}, s.times, options), std::invalid_argument);
  EXPECT_THROW(GpLatentModel(s.Y, {RowRange{0, 6}, RowRange{6, 14}}, s.times, options),
               std::invalid_argument);
  EXPECT_NO_THROW(GpLatentModel(s.Y, s.sequences, s.times, options));
  // Every model reads its sequences: they must tile the rows (a gap, or rows left over, is
  // refused with or without offsets).
  options.sequenceOffsets = false;
  options.kind = LatentModelKind::BayesianGplvm;
  EXPECT_THROW(GpLatentModel(s.Y, {RowRange{0, 5}, RowRange{6, 12}}, s.times, options),
               std::invalid_argument);
  EXPECT_THROW(GpLatentModel(s.Y, {RowRange{0, 6}, RowRange{6, 10}}, s.times, options),
               std::invalid_argument);
}

TEST(GpLatentModel, ReconstructionBoundGradientMatchesFiniteDifferences) {
  for (const bool offset : {false, true}) {
    for (const ReconstructionVariant base :
         {ReconstructionVariant::Joint, ReconstructionVariant::Decoupled})
      for (LatentModelKind kind :
           {LatentModelKind::Gplvm, LatentModelKind::BayesianGplvm, LatentModelKind::Vgpds}) {
        const Synthetic s = synthetic(8, 4, 0.1, 6, 3);
        GpTrainingOptions options;
        options.kind = kind;
        options.latentDim = 2;
        options.inducing = 5;
        options.iterations = 5;
        options.fixedBetaIterations = 2;
        GpLatentModel model(s.Y.topRows(16), {RowRange{0, 8}, RowRange{8, 16}}, s.times.head(16),
                            options);
        model.fit();
        Eigen::MatrixXd test = s.Y.bottomRows(8);
        for (int r = 4; r < 8; ++r) test(r, 1) = test(r, 3) = std::nan("");
        const Eigen::VectorXd times = s.times.tail(8);
        const ReconstructionOptions variant(base, offset);
        std::mt19937 generator(8);
        std::normal_distribution<double> normal(0.0, 0.1);
        Eigen::VectorXd x = model.reconstructionStart(test, times, variant);
        // Latent parameters, then (with the offset) one b per column, starting at 0.
        ASSERT_EQ(x.size(), (kind == LatentModelKind::Gplvm ? 1 : 2) * 8 * 2 + (offset ? 4 : 0));
        if (offset) {
          EXPECT_EQ(x.tail(4), Eigen::VectorXd::Zero(4));
        }
        for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += normal(generator);
        Eigen::VectorXd gradient;
        model.reconstructionBound(test, times, x, &gradient, variant);
        for (Eigen::Index i = 0; i < x.size(); ++i) {
          const double h = 1e-5;
          Eigen::VectorXd plus = x, minus = x;
          plus(i) += h;
          minus(i) -= h;
          const double numeric = (model.reconstructionBound(test, times, plus, nullptr, variant) -
                                  model.reconstructionBound(test, times, minus, nullptr, variant)) /
                                 (2 * h);
          EXPECT_NEAR(gradient(i), numeric, 2e-5 * std::max(1.0, std::abs(numeric)))
              << latentModelName(kind) << " " << reconstructionVariantName(base)
              << (offset ? " with offset" : "") << " test parameter " << i;
        }
      }
  }
}

// With point latents (GP-LVM) the decoupled objective is, entry by entry, the expected Gaussian
// log-likelihood under the trained predictive: -0.5 log(2 pi / beta) - beta/2 ((y - m)^2 + v_f),
// v_f the predictive variance of f (the predictive variance of y less the noise), minus the
// prior term 0.5 ||x||^2.
TEST(GpLatentModel, DecoupledObjectiveIsTheExpectedLogLikelihoodUnderTheTrainedPredictive) {
  const SmallGplvmTask task = smallGplvmTask();
  const GpLatentModel& model = task.model;
  const Eigen::MatrixXd& test = task.test;
  const Eigen::VectorXd& times = task.times;
  Eigen::VectorXd x = model.reconstructionStart(test, times);
  x.array() += 0.05;
  const double objective =
      model.reconstructionBound(test, times, x, nullptr, ReconstructionVariant::Decoupled);
  const Eigen::MatrixXd latent = Eigen::Map<const Eigen::MatrixXd>(x.data(), 10, 2);
  Eigen::MatrixXd mean, variance;
  model.predict(latent, Eigen::MatrixXd::Zero(10, 2), mean, &variance);
  const double beta = model.noisePrecision();
  double expected = -0.5 * latent.squaredNorm();
  for (int r = 0; r < 10; ++r)
    for (int c = 0; c < 4; ++c) {
      if (std::isnan(test(r, c))) continue;
      const double residual = test(r, c) - mean(r, c), fVariance = variance(r, c) - 1.0 / beta;
      expected += -0.5 * std::log(2.0 * 3.14159265358979323846 / beta) -
                  0.5 * beta * (residual * residual + fVariance);
    }
  EXPECT_NEAR(objective, expected, 1e-8 * std::abs(expected));
  EXPECT_THROW(parseReconstructionVariant("coupled"), std::invalid_argument);
}

TEST(GpLatentModel, SequenceOffsetPriorIsTheSpreadOfTheTrainingSequencesMeans) {
  Synthetic s = synthetic(8, 4, 0.1, 7, 3);
  s.Y.col(2).setConstant(0.7);  // never varies: its offset is held at 0 by a tiny prior
  GpTrainingOptions options;
  options.kind = LatentModelKind::BayesianGplvm;
  options.latentDim = 2;
  options.inducing = 5;
  const GpLatentModel model(s.Y, s.sequences, s.times, options);
  const Eigen::RowVectorXd v = model.sequenceOffsetPriorVariance();
  const Eigen::RowVectorXd mean = s.Y.colwise().mean();
  for (int c = 0; c < 4; ++c) {
    double expected = 0;
    for (const RowRange& r : s.sequences) {
      const double m = s.Y.col(c).segment(r.start, r.size()).mean() - mean(c);
      expected += m * m / 3.0;
    }
    if (c == 2) expected = 1e-6 / model.noisePrecision();
    EXPECT_NEAR(v(c), expected, 1e-12 + 1e-9 * expected) << "column " << c;
  }
  // One training sequence says nothing about how sequences differ.
  const GpLatentModel single(s.Y, {RowRange{0, 24}}, s.times, options);
  EXPECT_THROW(single.sequenceOffsetPriorVariance(), std::invalid_argument);
  EXPECT_THROW(single.reconstruct(s.Y.topRows(4), s.times.head(4), 1, nullptr,
                                  {ReconstructionVariant::Joint, true}),
               std::invalid_argument);
}

// For fixed latent points the decoupled objective is quadratic in the offset: its maximum is
// the prior-shrunk mean residual b_c = beta sum_r (y_rc - m_rc) / (beta n_c + 1 / v_c) over the
// n_c rows that observe column c, m the trained predictive mean.
TEST(GpLatentModel, FittedOffsetIsTheShrunkMeanResidualOfTheObservedRows) {
  SmallGplvmTask task = smallGplvmTask();
  const GpLatentModel& model = task.model;
  task.test.col(3).array() += 0.8;  // the new trial's own shift of one column
  const Eigen::MatrixXd& test = task.test;
  const Eigen::VectorXd& times = task.times;
  const ReconstructionOptions withOffset(ReconstructionVariant::Decoupled, true);
  Eigen::VectorXd x = model.reconstructionStart(test, times, withOffset);
  const Eigen::MatrixXd latent = Eigen::Map<const Eigen::MatrixXd>(x.data(), 10, 2);
  Eigen::MatrixXd mean;
  model.predict(latent, Eigen::MatrixXd::Zero(10, 2), mean);
  const double beta = model.noisePrecision();
  const Eigen::RowVectorXd v = model.sequenceOffsetPriorVariance();
  for (int c = 0; c < 4; ++c) {
    double residual = 0;
    int rows = 0;
    for (int r = 0; r < 10; ++r)
      if (!std::isnan(test(r, c))) {
        residual += test(r, c) - mean(r, c);
        ++rows;
      }
    x(20 + c) = beta * residual / (beta * rows + 1.0 / v(c));
  }
  EXPECT_GT(x(23), 0.4);  // the shifted column's offset
  Eigen::VectorXd gradient;
  model.reconstructionBound(test, times, x, &gradient, withOffset);
  Eigen::VectorXd atZero = x;
  atZero.tail(4).setZero();
  Eigen::VectorXd gradientAtZero;
  model.reconstructionBound(test, times, atZero, &gradientAtZero, withOffset);
  EXPECT_LT(gradient.tail(4).norm(), 1e-8 * gradientAtZero.tail(4).norm());
}
