// Tests of core/authoring: decoding equals the model's prediction, the confidence field, latent
// paths (control points hit at their times, VGPDS prior and conditioned paths, blends),
// transitions through the confident region and CRBM continuation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/authoring/latent_decoder.h"
#include "core/authoring/latent_path.h"
#include "core/authoring/transitions.h"
#include "core/gp/gp_latent_model.h"
#include "test_support.h"

using namespace motionlab;
using motionlab::test_support::expectInvalid;

namespace {

// Sequences of a latent loop (sin, cos) mapped nonlinearly into D outputs, plus noise.
struct Synthetic {
  Eigen::MatrixXd Y;
  std::vector<RowRange> sequences;
  Eigen::VectorXd times;
};

Synthetic loopData(int perSequence, int d, int sequences, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd W1(2, 5), W2(5, d);
  for (int i = 0; i < W1.size(); ++i) W1.data()[i] = normal(generator);
  for (int i = 0; i < W2.size(); ++i) W2.data()[i] = normal(generator);
  Synthetic s;
  s.Y.resize(sequences * perSequence, d);
  s.times.resize(sequences * perSequence);
  for (int q = 0; q < sequences; ++q) {
    s.sequences.push_back({q * perSequence, (q + 1) * perSequence});
    for (int i = 0; i < perSequence; ++i) {
      const int row = q * perSequence + i;
      const double phase = 2.0 * kPi * i / perSequence + 0.3 * q;
      s.times(row) = 0.05 * i;
      Eigen::RowVectorXd x(2);
      x << std::sin(phase), std::cos(phase);
      s.Y.row(row) = (x * W1).array().tanh().matrix() * W2;
      for (int c = 0; c < d; ++c) s.Y(row, c) += 0.05 * normal(generator);
    }
  }
  return s;
}

GpLatentModel trainedModel(LatentModelKind kind, bool offsets = false, int iterations = 30) {
  const Synthetic s = loopData(30, 5, 2, 4);
  GpTrainingOptions options;
  options.kind = kind;
  options.latentDim = 2;
  options.inducing = 10;
  options.iterations = iterations;
  options.fixedBetaIterations = 5;
  options.sequenceOffsets = offsets;
  GpLatentModel model(s.Y, s.sequences, s.times, options);
  model.fit();
  return model;
}

Eigen::MatrixXd somePoints(int count, int q, unsigned seed) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd points(count, q);
  for (Eigen::Index i = 0; i < points.size(); ++i) points.data()[i] = 1.5 * normal(generator);
  return points;
}

}  // namespace

TEST(LatentDecoder, EqualsTheModelsPredictionForEveryKind) {
  for (const auto& [kind, offsets] :
       std::vector<std::pair<LatentModelKind, bool>>{{LatentModelKind::Gplvm, false},
                                                     {LatentModelKind::BayesianGplvm, false},
                                                     {LatentModelKind::Vgpds, false},
                                                     {LatentModelKind::Vgpds, true}}) {
    const GpLatentModel model = trainedModel(kind, offsets, 10);
    const LatentDecoder decoder(model);
    const Eigen::MatrixXd points = somePoints(7, 2, 2);
    Eigen::MatrixXd mean, variance;
    model.predict(points, Eigen::MatrixXd::Zero(points.rows(), 2), mean, &variance);
    const DecodedPoints decoded = decoder.decode(points);
    const std::string which = latentModelName(kind) + (offsets ? " with offsets" : "");
    EXPECT_LT((decoded.mean - mean).cwiseAbs().maxCoeff(), 1e-9 * (1 + mean.cwiseAbs().maxCoeff()))
        << which;
    for (Eigen::Index c = 0; c < variance.cols(); ++c)
      EXPECT_LT((decoded.variance - variance.col(c)).cwiseAbs().maxCoeff(), 1e-9) << which;
    EXPECT_LT((decoder.variance(points) - decoded.variance).cwiseAbs().maxCoeff(), 1e-15);
    double one = 0;
    EXPECT_LT((decoder.decodePoint(points.row(3), &one) - mean.row(3)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(one, variance(3, 0), 1e-9);
    // Uncertain inputs: exactly predict() too.
    const Eigen::MatrixXd S = Eigen::MatrixXd::Constant(points.rows(), 2, 0.2);
    Eigen::MatrixXd uMean, uVariance, dMean, dVariance;
    model.predict(points, S, uMean, &uVariance);
    decoder.decodeUncertain(points, S, dMean, dVariance);
    EXPECT_LT((dMean - uMean).cwiseAbs().maxCoeff(), 1e-9) << which;
    EXPECT_LT((dVariance - uVariance).cwiseAbs().maxCoeff(), 1e-9) << which;
  }
}

TEST(LatentDecoder, VarianceIsLowAtTheDataAndHighFarAway) {
  const GpLatentModel model = trainedModel(LatentModelKind::BayesianGplvm);
  const LatentDecoder decoder(model);
  const double p95 = decoder.trainingVarianceQuantile(0.95);
  EXPECT_GE(p95, decoder.trainingVarianceQuantile(0.5));
  const Eigen::RowVectorXd far = decoder.trainingLatents().colwise().maxCoeff() * 20.0;
  double variance = 0;
  decoder.decodePoint(far, &variance);
  EXPECT_GT(variance, 2.0 * p95);
  EXPECT_GE(decoder.trainingVariances().minCoeff(), decoder.noiseVariance());
  expectInvalid([&] { decoder.decode(Eigen::MatrixXd::Zero(2, 3)); }, "3 coordinates");
  expectInvalid([&] { decoder.decode(Eigen::MatrixXd::Constant(1, 2, std::nan(""))); }, "NaN");
}

TEST(ConfidenceField, IsTheVarianceOnTheGrid) {
  const GpLatentModel model = trainedModel(LatentModelKind::BayesianGplvm);
  const LatentDecoder decoder(model);
  const GridAxis x = latentAxis(decoder, 0, 7), y = latentAxis(decoder, 1, 5);
  EXPECT_LT(x.low, decoder.trainingLatents().col(0).minCoeff());
  const ConfidenceField field = confidenceField(decoder, 0, 1, Eigen::RowVectorXd::Zero(2), x, y);
  ASSERT_EQ(field.variance.rows(), 5);
  ASSERT_EQ(field.variance.cols(), 7);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 7; ++c) {
      Eigen::RowVectorXd point(2);
      point << field.xs(c), field.ys(r);
      EXPECT_NEAR(field.variance(r, c), decoder.variance(point)(0), 1e-12);
      EXPECT_NEAR(field.logConfidence(r, c), -0.5 * 5 * std::log(field.variance(r, c)), 1e-12);
    }
  // Swapping the axes transposes the field.
  const ConfidenceField swapped = confidenceField(decoder, 1, 0, Eigen::RowVectorXd::Zero(2), y, x);
  EXPECT_LT((swapped.variance - field.variance.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  expectInvalid([&] { confidenceField(decoder, 0, 0, Eigen::RowVectorXd::Zero(2), x, y); },
                "two different");
  expectInvalid(
      [&] {
        confidenceField(decoder, 0, 1, Eigen::RowVectorXd::Zero(2), {1, 0, 5}, y);
      },
      "low < high");
}

TEST(LatentPath, HitsItsControlPointsAtTheirTimes) {
  std::vector<LatentControlPoint> controls;
  const double times[] = {0.0, 0.4, 1.0, 1.3, 2.0};
  std::mt19937 generator(5);
  std::normal_distribution<double> normal;
  for (double t : times) {
    Eigen::RowVectorXd p(3);
    p << normal(generator), normal(generator), normal(generator);
    controls.push_back({t, p});
  }
  for (PathInterpolation kind : {PathInterpolation::CatmullRom, PathInterpolation::Linear}) {
    const LatentPath path(controls, kind);
    for (const LatentControlPoint& c : controls)
      EXPECT_LT((path.at(c.time) - c.point).cwiseAbs().maxCoeff(), 1e-12)
          << pathInterpolationName(kind) << " at " << c.time;
    // Sampled at 10 fps, the frames at the control times are the control points.
    const Eigen::VectorXd frameTimes = path.frameTimes(10.0);
    ASSERT_EQ(frameTimes.size(), 21);
    const Eigen::MatrixXd sampled = path.sample(frameTimes);
    for (const LatentControlPoint& c : controls) {
      const int frame = static_cast<int>(std::lround(c.time * 10));
      EXPECT_LT((sampled.row(frame) - c.point).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  // Catmull-Rom is C1 at an interior control point; linear is not (in general).
  const LatentPath spline(controls, PathInterpolation::CatmullRom);
  const double h = 1e-6, t = 1.0;
  const Eigen::RowVectorXd left = (spline.at(t) - spline.at(t - h)) / h;
  const Eigen::RowVectorXd right = (spline.at(t + h) - spline.at(t)) / h;
  EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 1e-4);
  // Its tangent there is the Catmull-Rom one.
  const Eigen::RowVectorXd expected = (controls[3].point - controls[1].point) / (1.3 - 0.4);
  EXPECT_LT((left - expected).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((spline.at(-5) - controls.front().point).norm(), 1e-15);
  EXPECT_LT((spline.at(9) - controls.back().point).norm(), 1e-15);
}

TEST(LatentPath, RefusesBadControlPoints) {
  Eigen::RowVectorXd a(2), b(3);
  a << 0, 1;
  b << 0, 1, 2;
  expectInvalid([&] { LatentPath({}); }, "at least one");
  expectInvalid([&] { LatentPath({{0.0, a}, {0.0, a}}); }, "control point 1: time");
  expectInvalid([&] { LatentPath({{0.0, a}, {1.0, b}}); }, "control point 1 has 3 coordinates");
  expectInvalid([&] { LatentPath({{std::nan(""), a}}); }, "not finite");
  const LatentPath path({{0.0, a}, {1e9, a}});
  expectInvalid([&] { path.frameTimes(30.0); }, "more than");
  expectInvalid([&] { path.frameTimes(0.0); }, "frame rate");
  EXPECT_THROW(parsePathInterpolation("bezier"), std::invalid_argument);
}

TEST(LatentPath, ConditionedVgpdsPathPassesThroughItsPins) {
  const GpLatentModel model = trainedModel(LatentModelKind::Vgpds);
  const Eigen::MatrixXd& latents = model.latentMeans();
  Eigen::VectorXd pinTimes(3);
  pinTimes << 0.1, 0.6, 1.2;
  Eigen::MatrixXd pins(3, 2);
  pins << latents.row(2), latents.row(12), latents.row(40);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(31, 0.0, 1.5);
  const ConditionedPath path = conditionedPath(model, pinTimes, pins, times);
  for (int p = 0; p < 3; ++p) {
    const int frame = static_cast<int>(std::lround(pinTimes(p) / 0.05));
    EXPECT_LT((path.mean.row(frame) - pins.row(p)).cwiseAbs().maxCoeff(), 1e-5) << "pin " << p;
    EXPECT_LT(path.variance(frame), 1e-5);
  }
  EXPECT_GT(path.variance(30), 10 * path.variance(12));  // farther from any pin than frame 12
  expectInvalid([&] { conditionedPath(model, Eigen::VectorXd::Zero(2), pins.topRows(2), times); },
                "share the time");
  const GpLatentModel bayesian = trainedModel(LatentModelKind::BayesianGplvm, false, 2);
  expectInvalid([&] { conditionedPath(bayesian, pinTimes, pins, times); }, "needs a vgpds");
}

TEST(LatentPath, PriorPathsAreReproducibleDrawsWithTheDatasSpread) {
  const GpLatentModel model = trainedModel(LatentModelKind::Vgpds);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(400, 0.0, 20.0);
  const Eigen::MatrixXd a = samplePriorPath(model, times, 3);
  const Eigen::MatrixXd b = samplePriorPath(model, times, 3);
  const Eigen::MatrixXd c = samplePriorPath(model, times, 4);
  ASSERT_EQ(a.rows(), 400);
  ASSERT_EQ(a.cols(), 2);
  EXPECT_EQ(a, b);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 1e-3);
  // Smooth: consecutive frames are much closer than the path's spread.
  const double step = (a.bottomRows(399) - a.topRows(399)).rowwise().norm().mean();
  const double spread = std::sqrt((a.rowwise() - a.colwise().mean()).array().square().mean());
  EXPECT_LT(step, 0.5 * spread);
}

TEST(LatentPath, BlendsGoFromOnePathToTheOther) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Zero(10, 2);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(25, 2);
  const Eigen::MatrixXd blend = blendPaths(a, b, 21, 0.25, 0.75);
  ASSERT_EQ(blend.rows(), 21);
  EXPECT_EQ(blend.row(0), a.row(0));
  EXPECT_EQ(blend.row(5), a.row(0));  // u = 0.25: the blend has not started
  EXPECT_NEAR(blend(10, 0), 0.5, 1e-12);
  EXPECT_EQ(blend.row(20), b.row(0));
  for (int f = 1; f < 21; ++f) EXPECT_GE(blend(f, 0), blend(f - 1, 0));
  expectInvalid([&] { blendPaths(a, b, 5, 0.5, 0.5); }, "from < to");
  Eigen::MatrixXd ramp(3, 1);
  ramp << 0, 1, 2;
  EXPECT_NEAR(resamplePath(ramp, 5)(1, 0), 0.5, 1e-12);
}

TEST(Transition, StaysInTheConfidentRegion) {
  const GpLatentModel model = trainedModel(LatentModelKind::BayesianGplvm, false, 40);
  const LatentDecoder decoder(model);
  // Opposite sides of the loop of sequence 0: the straight line crosses the loop's empty middle.
  const int from = 0, to = 15;
  const LatentTransition transition = latentTransition(decoder, model.sequences(), from, to);
  ASSERT_GE(transition.route.size(), 2u);
  EXPECT_EQ(transition.route.front(), from);
  EXPECT_EQ(transition.route.back(), to);
  const Eigen::MatrixXd& X = decoder.trainingLatents();
  EXPECT_LT((transition.path.row(0) - X.row(from)).norm(), 1e-12);
  EXPECT_LT((transition.path.bottomRows(1) - X.row(to)).norm(), 1e-12);
  EXPECT_EQ(transition.variance.size(), transition.path.rows());
  const Eigen::MatrixXd straight = resamplePath(
      (Eigen::MatrixXd(2, 2) << X.row(from), X.row(to)).finished(), transition.path.rows());
  EXPECT_LT(transition.variance.maxCoeff(), decoder.variance(straight).maxCoeff());
  EXPECT_LE(transition.variance.maxCoeff(), 2.0 * decoder.trainingVarianceQuantile(0.95));
  expectInvalid([&] { latentTransition(decoder, model.sequences(), 0, 10000); }, "must lie in");
}

TEST(CrbmContinuation, DependsOnlyOnTheFramesUpToTheChosenOne) {
  std::mt19937 generator(2);
  std::normal_distribution<double> normal;
  Sequence sequence;
  sequence.name = "s";
  sequence.frames.resize(40, 3);
  for (int t = 0; t < 40; ++t)
    sequence.frames.row(t) << std::sin(0.3 * t), std::cos(0.2 * t), 0.1 * normal(generator);
  CdTrainingOptions options;
  const Crbm crbm = initCrbm({sequence}, 3, 8, options);
  CrbmGenerationOptions generation;
  generation.gibbsSteps = 5;
  const Eigen::MatrixXd continued = continueWithCrbm(crbm, sequence.frames, 20, 6, generation);
  ASSERT_EQ(continued.rows(), 6);
  Eigen::MatrixXd changed = sequence.frames;
  changed.bottomRows(19).setConstant(7.0);  // frames after 20
  EXPECT_EQ(continueWithCrbm(crbm, changed, 20, 6, generation), continued);
  changed.row(19).setConstant(7.0);  // one of its seed frames
  EXPECT_NE(continueWithCrbm(crbm, changed, 20, 6, generation), continued);
  expectInvalid([&] { continueWithCrbm(crbm, sequence.frames, 1, 6, generation); },
                "needs 2 frames");
  expectInvalid([&] { continueWithCrbm(crbm, sequence.frames, 40, 6, generation); }, "not one of");
}
