// Unit tests of the CRBM and the conditional DBN (core/rbm/crbm.h, conditional_dbn.h).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "core/numerics/progress.h"
#include "core/rbm/conditional_dbn.h"
#include "core/rbm/crbm.h"
#include "io/crbm_file.h"
#include "io/parse_error.h"
#include "rbm_test_support.h"
#include "test_support.h"

using namespace motionlab;

using motionlab::test_support::expectInvalid;

namespace {

using test_support::arSequences;
using test_support::kArNoise;
using test_support::Recorder;

// The best achievable one-step mean squared error per modelled dimension in z-units.
double noiseFloor(const Crbm& crbm) {
  double sum = 0.0;
  for (int d : crbm.normalisation.kept)
    sum += kArNoise * kArNoise / (crbm.normalisation.scale(d) * crbm.normalisation.scale(d));
  return sum / crbm.normalisation.modelDimension();
}

CdTrainingOptions fastOptions() {
  CdTrainingOptions o;
  o.epochs = 40;
  o.batchSize = 100;
  o.learningRate = 0.01;
  o.seed = 7;
  return o;
}

const Crbm& trainedArModel() {
  static const Crbm model = [] {
    const std::vector<Sequence> train = arSequences(20, 250, 1);
    Crbm crbm = initCrbm(train, 2, 12, fastOptions());
    trainCrbm(crbm, train, fastOptions());
    return crbm;
  }();
  return model;
}

}  // namespace

TEST(Crbm, NormalisationDropsConstantChannelsAndRoundTrips) {
  const std::vector<Sequence> seqs = arSequences(2, 50, 3);
  const CrbmNormalisation n = CrbmNormalisation::fit(seqs);
  ASSERT_EQ(n.kept, (std::vector<int>{0, 1, 2}));
  const Eigen::MatrixXd z = n.normalise(seqs[0].frames);
  EXPECT_EQ(z.cols(), 3);
  const Eigen::MatrixXd back = n.denormalise(z);
  EXPECT_LT((back - seqs[0].frames).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_DOUBLE_EQ(back(7, 3), 5.0);
}

TEST(Crbm, UsableFramesNeverCrossSequenceBoundaries) {
  Eigen::MatrixXd a(5, 1), b(2, 1), c(3, 1);
  a << 1, 2, 3, 4, 5;
  b << 10, 20;
  c << 100, 200, 300;
  const CrbmFrames f = usableFrames({a, b, c}, 2);
  ASSERT_EQ(f.visible.rows(), 4);  // 3 from a, 0 from b, 1 from c
  EXPECT_EQ(f.visible(0, 0), 3);
  EXPECT_EQ(f.history(0, 0), 2);  // v_{t-1} first
  EXPECT_EQ(f.history(0, 1), 1);
  EXPECT_EQ(f.visible(3, 0), 300);
  EXPECT_EQ(f.history(3, 0), 200);
  EXPECT_EQ(f.sequence[3], 2);
  EXPECT_EQ(f.frame[3], 2);
  expectInvalid([&] { usableFrames({b}, 2); }, "order 2");
}

TEST(Crbm, RecoversSyntheticAutoregressiveDynamics) {
  const Crbm& crbm = trainedArModel();
  const std::vector<Sequence> train = arSequences(20, 250, 1), test = arSequences(4, 200, 99);
  const PredictionErrors e = crbmPredictionErrors(crbm, train, test, 5);
  const double floor = noiseFloor(crbm);
  ASSERT_EQ(e.crbm.size(), 5u);
  EXPECT_EQ(e.positions, 4 * (200 - 2 - 5 + 1));
  // Linear AR of the right order is the optimal predictor here: it sits on the floor.
  EXPECT_LT(e.linearAr[0], 1.1 * floor);
  EXPECT_GT(e.linearAr[0], 0.9 * floor);
  // The CRBM learnt the dynamics: near the floor and far below repeating the last frame.
  EXPECT_LT(e.crbm[0], 1.3 * floor) << "floor " << floor;
  EXPECT_LT(e.crbm[0], 0.4 * e.repeatLast[0]);
  EXPECT_LT(e.crbm[4], 0.5 * e.repeatLast[4]);
  // An untrained model is nowhere near.
  const Crbm untrained = initCrbm(train, 2, 12, fastOptions());
  EXPECT_GT(crbmPredictionErrors(untrained, train, test, 1).crbm[0], 3.0 * floor);
}

// The two trivial baselines of crbmPredictionErrors, step by step, against a direct
// computation: repeat the last observed frame; iterate the least-squares AR model on its own
// predictions.
TEST(Crbm, PredictionBaselinesMatchADirectComputation) {
  const Crbm& crbm = trainedArModel();
  const std::vector<Sequence> train = arSequences(20, 250, 1), test = arSequences(2, 40, 98);
  const int steps = 3, n = crbm.order;
  const PredictionErrors e = crbmPredictionErrors(crbm, train, test, steps);
  std::vector<Eigen::MatrixXd> trainZ, testZ;
  for (const Sequence& s : train) trainZ.push_back(crbm.normalisation.normalise(s.frames));
  for (const Sequence& s : test) testZ.push_back(crbm.normalisation.normalise(s.frames));
  const LinearArModel ar = fitLinearAr(trainZ, n);
  const int D = crbm.visibleCount();
  std::vector<double> repeat(steps, 0.0), linear(steps, 0.0);
  int positions = 0;
  for (const Eigen::MatrixXd& z : testZ)
    for (Eigen::Index t = n; t + steps <= z.rows(); ++t, ++positions) {
      Eigen::RowVectorXd history(n * D);
      for (int k = 0; k < n; ++k) history.segment(k * D, D) = z.row(t - 1 - k);
      for (int s = 0; s < steps; ++s) {
        repeat[static_cast<std::size_t>(s)] += (z.row(t + s) - z.row(t - 1)).squaredNorm();
        const Eigen::RowVectorXd next = ar.predict(history);
        linear[static_cast<std::size_t>(s)] += (z.row(t + s) - next).squaredNorm();
        const Eigen::RowVectorXd older = history.head((n - 1) * D);
        history << next, older;
      }
    }
  ASSERT_EQ(e.positions, positions);
  for (int s = 0; s < steps; ++s) {
    EXPECT_NEAR(e.repeatLast[static_cast<std::size_t>(s)],
                repeat[static_cast<std::size_t>(s)] / (positions * D), 1e-12)
        << s;
    EXPECT_NEAR(e.linearAr[static_cast<std::size_t>(s)],
                linear[static_cast<std::size_t>(s)] / (positions * D), 1e-12)
        << s;
  }
  EXPECT_LT(e.linearAr[0], e.linearAr[2]);  // errors grow with the horizon
}

TEST(Crbm, PersistentAndFastPersistentTrainingAlsoLearnTheDynamics) {
  const std::vector<Sequence> train = arSequences(10, 200, 5), test = arSequences(2, 200, 6);
  for (CdMethod method : {CdMethod::Persistent, CdMethod::FastPersistent}) {
    CdTrainingOptions o = fastOptions();
    o.method = method;
    o.epochs = 30;
    o.learningRate = 0.005;
    Crbm crbm = initCrbm(train, 2, 8, o);
    const TrainingReport report = trainCrbm(crbm, train, o);
    EXPECT_EQ(report.epochs.size(), 30u);
    const PredictionErrors e = crbmPredictionErrors(crbm, train, test, 1);
    EXPECT_LT(e.crbm[0], 0.5 * e.repeatLast[0]) << toString(method);
  }
}

TEST(Crbm, TrainingReportsProgressWithFreeEnergyGapAndCancels) {
  const std::vector<Sequence> train = arSequences(4, 100, 2), held = arSequences(2, 100, 3);
  CdTrainingOptions o = fastOptions();
  o.epochs = 6;
  Crbm crbm = initCrbm(train, 2, 6, o);
  Recorder all;
  const TrainingReport full = trainCrbm(crbm, train, o, &all, &held);
  ASSERT_EQ(all.messages.size(), 6u);
  EXPECT_DOUBLE_EQ(all.fractions.back(), 1.0);
  EXPECT_NE(all.messages[2].find("reconstruction"), std::string::npos) << all.messages[2];
  EXPECT_NE(all.messages[2].find("free-energy gap"), std::string::npos) << all.messages[2];
  EXPECT_TRUE(std::isfinite(full.epochs.back().freeEnergyGap));
  EXPECT_EQ(crbm.trainedEpochs, 6);
  EXPECT_LT(full.epochs.back().reconstructionError, full.epochs.front().reconstructionError);

  Recorder cancel(2);
  const TrainingReport partial = trainCrbm(crbm, train, o, &cancel);
  EXPECT_TRUE(partial.cancelled);
  EXPECT_EQ(partial.epochs.size(), 2u);
  EXPECT_EQ(crbm.trainedEpochs, 8);
}

TEST(Crbm, GenerationIsReproducibleWithASeed) {
  const Crbm& crbm = trainedArModel();
  const std::vector<Sequence> seed = arSequences(1, 10, 4);
  CrbmGenerationOptions o;
  o.seed = 11;
  const Eigen::MatrixXd a = generateCrbm(crbm, seed[0].frames, 50, o);
  const Eigen::MatrixXd b = generateCrbm(crbm, seed[0].frames, 50, o);
  o.seed = 12;
  const Eigen::MatrixXd c = generateCrbm(crbm, seed[0].frames, 50, o);
  ASSERT_EQ(a.rows(), 50);
  ASSERT_EQ(a.cols(), 4);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_TRUE(a.allFinite());
  EXPECT_TRUE((a.col(3).array() == 5.0).all());  // the constant channel
  // The generated motion stays on the data's scale (no blow-up, no collapse).
  const double sd = std::sqrt(
      (a.leftCols(3).rowwise() - a.leftCols(3).colwise().mean()).squaredNorm() / (50.0 * 3));
  const double dataSd = crbm.normalisation.keptScale().mean();
  EXPECT_LT(sd, 5.0 * dataSd);
  EXPECT_GT(sd, 0.05 * dataSd);
  expectInvalid([&] { generateCrbm(crbm, seed[0].frames.topRows(1), 5, o); }, "at least 2 frames");
  o.gibbsSteps = 0;
  expectInvalid([&] { generateCrbm(crbm, seed[0].frames, 5, o); }, "got 0");
}

// The correction hook (e.g. the planted-foot root) sees every new frame in input units, and
// what it changes is the frame written and the history the next frames are conditioned on.
TEST(Crbm, GenerationCorrectsEachFrameBeforeItJoinsTheHistory) {
  const Crbm& crbm = trainedArModel();
  const std::vector<Sequence> seed = arSequences(1, 10, 4);
  CrbmGenerationOptions o;
  o.seed = 11;
  const Eigen::MatrixXd free = generateCrbm(crbm, seed[0].frames, 50, o);
  int calls = 0;
  o.correctFrame = [&calls](FrameRef frame) {
    ASSERT_EQ(frame.size(), 4);
    EXPECT_EQ(frame(3), 5.0);  // input units: the constant channel as in the data
    frame(0) = 0.5;
    ++calls;
  };
  const Eigen::MatrixXd corrected = generateCrbm(crbm, seed[0].frames, 50, o);
  EXPECT_EQ(calls, 50);
  EXPECT_LT((corrected.col(0).array() - 0.5).abs().maxCoeff(), 1e-12);
  // The other channels follow the corrected history, so they differ from the free run.
  EXPECT_GT((corrected.middleCols(1, 2) - free.middleCols(1, 2)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(Crbm, MissingDataReconstructionBeatsTheMeanAndClampsObservedValues) {
  const Crbm& crbm = trainedArModel();
  const Sequence truth = arSequences(1, 150, 77)[0];
  Eigen::MatrixXd frames = truth.frames;
  for (int t = 60; t < 120; ++t) frames(t, 1) = std::nan("");
  const Eigen::MatrixXd filled = reconstructMissingCrbm(crbm, frames);
  ASSERT_TRUE(filled.allFinite());
  double errModel = 0.0, errMean = 0.0;
  for (int t = 60; t < 120; ++t) {
    errModel += std::pow(filled(t, 1) - truth.frames(t, 1), 2);
    errMean += std::pow(crbm.normalisation.mean(1) - truth.frames(t, 1), 2);
  }
  EXPECT_LT(errModel, 0.5 * errMean);
  for (int t = 0; t < 150; ++t)
    for (int d = 0; d < 4; ++d)
      if (d != 1 || t < 60 || t >= 120) {
        EXPECT_EQ(filled(t, d), truth.frames(t, d));
      }
  CrbmReconstructionOptions gibbs;
  gibbs.meanField = false;
  gibbs.seed = 3;
  const Eigen::MatrixXd g1 = reconstructMissingCrbm(crbm, frames, gibbs),
                        g2 = reconstructMissingCrbm(crbm, frames, gibbs);
  EXPECT_EQ((g1 - g2).cwiseAbs().maxCoeff(), 0.0);
  Eigen::MatrixXd bad = frames;
  bad(3, 0) = INFINITY;
  expectInvalid([&] { reconstructMissingCrbm(crbm, bad); }, "infinite");
}

TEST(Crbm, SaveLoadRoundTripIsExactAndDamagedFilesFailClearly) {
  Crbm crbm = trainedArModel();
  crbm.training.method = CdMethod::FastPersistent;
  crbm.training.sampleVisibles = true;
  std::stringstream out;
  saveCrbm(crbm, out);
  const std::string text = out.str();
  std::istringstream in(text);
  const Crbm back = loadCrbm(in);
  EXPECT_EQ(back.order, crbm.order);
  EXPECT_EQ(back.W, crbm.W);
  EXPECT_EQ(back.A, crbm.A);
  EXPECT_EQ(back.B, crbm.B);
  EXPECT_EQ(back.b, crbm.b);
  EXPECT_EQ(back.c, crbm.c);
  EXPECT_EQ(back.normalisation.mean, crbm.normalisation.mean);
  EXPECT_EQ(back.normalisation.scale, crbm.normalisation.scale);
  EXPECT_EQ(back.normalisation.kept, crbm.normalisation.kept);
  EXPECT_EQ(back.training.method, CdMethod::FastPersistent);
  EXPECT_TRUE(back.training.sampleVisibles);
  EXPECT_EQ(back.training.learningRate, crbm.training.learningRate);
  EXPECT_EQ(back.trainedEpochs, crbm.trainedEpochs);
  std::stringstream again;
  saveCrbm(back, again);
  EXPECT_EQ(again.str(), text);

  auto expectLoadError = [](const std::string& damaged, const std::string& fragment) {
    std::istringstream s(damaged);
    try {
      loadCrbm(s);
      ADD_FAILURE() << "no exception for '" << fragment << "'";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expectLoadError(text.substr(0, text.size() / 2), "matrix");
  expectLoadError(text.substr(0, text.size() - 5), "truncated");
  std::string newer = text;
  newer.replace(0, 16, "motionlab-crbm 2");
  expectLoadError(newer, "newer than this program supports");
  expectLoadError("hello 1\n", "not a MotionLab CRBM file");
  std::string nan = text;
  nan.replace(nan.find("matrix W"), 8, "matrix Q");
  expectLoadError(nan, "expected 'W'");
}

TEST(Crbm, BadOptionsAndDataThrowNamingTheValue) {
  std::vector<Sequence> seqs = arSequences(2, 30, 1);
  expectInvalid([&] { initCrbm(seqs, 0, 5, CdTrainingOptions{}); }, "order must be >= 1, got 0");
  expectInvalid([&] { initCrbm(seqs, 2, -3, CdTrainingOptions{}); }, "got -3");
  CdTrainingOptions o;
  o.epochs = 0;
  expectInvalid([&] { initCrbm(seqs, 2, 5, o); }, "epochs must be >= 1, got 0");
  o = {};
  o.weightDecay = -1;
  expectInvalid([&] { initCrbm(seqs, 2, 5, o); }, "weight decay must be >= 0, got -1");
  Crbm crbm = initCrbm(seqs, 2, 5, CdTrainingOptions{});
  std::vector<Sequence> nan = seqs;
  nan[1].frames(4, 2) = std::nan("");
  expectInvalid([&] { trainCrbm(crbm, nan, CdTrainingOptions{}); }, "sequence 'ar1'");
  std::vector<Sequence> narrow = seqs;
  narrow[0].frames.conservativeResize(Eigen::NoChange, 3);
  expectInvalid([&] { trainCrbm(crbm, narrow, CdTrainingOptions{}); }, "has 3 channels");
  std::vector<Sequence> constant(1);
  constant[0].name = "flat";
  constant[0].frames = Eigen::MatrixXd::Ones(10, 2);
  expectInvalid([&] { initCrbm(constant, 2, 5, CdTrainingOptions{}); }, "constant");
  expectInvalid([&] { crbmPredictionErrors(crbm, seqs, seqs, 40); }, "40 frames ahead");
  expectInvalid([&] { crbmPredictionErrors(crbm, seqs, seqs, 0); }, "got 0");
}

TEST(Crbm, ConditionalDbnTrainsGeneratesReproduciblyAndRoundTrips) {
  const std::vector<Sequence> train = arSequences(8, 150, 21);
  CdTrainingOptions o1 = fastOptions(), o2 = fastOptions();
  o1.epochs = 15;
  o2.epochs = 10;
  ConditionalDbn dbn;
  Recorder progress;
  const ConditionalDbnTrainingReport report =
      trainConditionalDbn(dbn, train, 2, 10, 2, 8, o1, o2, &progress);
  EXPECT_FALSE(report.cancelled);
  EXPECT_EQ(report.layer1.epochs.size(), 15u);
  EXPECT_EQ(report.layer2.epochs.size(), 10u);
  EXPECT_EQ(dbn.layer2.visible, VisibleUnits::Binary);
  EXPECT_EQ(dbn.layer2.visibleCount(), 10);
  EXPECT_EQ(progress.messages.size(), 25u);
  EXPECT_NE(progress.messages.back().find("layer 2"), std::string::npos);
  EXPECT_DOUBLE_EQ(progress.fractions.back(), 1.0);
  EXPECT_LT(report.layer2.epochs.back().reconstructionError,
            report.layer2.epochs.front().reconstructionError);

  CrbmGenerationOptions g;
  g.seed = 5;
  const Eigen::MatrixXd a = generateConditionalDbn(dbn, train[0].frames.topRows(4), 30, g);
  const Eigen::MatrixXd b = generateConditionalDbn(dbn, train[0].frames.topRows(4), 30, g);
  ASSERT_EQ(a.rows(), 30);
  EXPECT_TRUE(a.allFinite());
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  expectInvalid([&] { generateConditionalDbn(dbn, train[0].frames.topRows(3), 5, g); },
                "at least 4 frames");
  // Closed loop: layer 2 is conditioned on what layer 1 recognises in the frames it made,
  // exactly the recognition of those frames after the seed's last layer-1 history.
  Eigen::MatrixXd recognised;
  const Eigen::MatrixXd traced =
      generateConditionalDbn(dbn, train[0].frames.topRows(4), 30, g, nullptr, &recognised);
  EXPECT_EQ((traced - a).cwiseAbs().maxCoeff(), 0.0);
  ASSERT_EQ(recognised.rows(), 30);
  ASSERT_EQ(recognised.cols(), 10);
  Eigen::MatrixXd frames(32, a.cols());
  frames.topRows(2) = train[0].frames.middleRows(2, 2);
  frames.bottomRows(30) = a;
  const Eigen::MatrixXd expected =
      crbmHiddenSequence(dbn.layer1, dbn.layer1.normalisation.normalise(frames));
  EXPECT_LT((recognised - expected).cwiseAbs().maxCoeff(), 1e-9);
  // Layer 1's frames pass through the correction hook (layer 2's hidden states do not).
  int calls = 0;
  g.correctFrame = [&calls](FrameRef frame) {
    frame(1) = -0.25;
    ++calls;
  };
  const Eigen::MatrixXd corrected = generateConditionalDbn(dbn, train[0].frames.topRows(4), 30, g);
  EXPECT_EQ(calls, 30);
  EXPECT_LT((corrected.col(1).array() + 0.25).abs().maxCoeff(), 1e-12);
  EXPECT_GT((corrected.col(0) - a.col(0)).cwiseAbs().maxCoeff(), 1e-6);
  g.correctFrame = nullptr;

  std::stringstream out;
  saveConditionalDbn(dbn, out);
  std::istringstream in(out.str());
  const ConditionalDbn back = loadConditionalDbn(in);
  EXPECT_EQ(back.layer1.W, dbn.layer1.W);
  EXPECT_EQ(back.layer2.B, dbn.layer2.B);
  EXPECT_EQ(back.layer2.visible, VisibleUnits::Binary);
  const Eigen::MatrixXd c = generateConditionalDbn(back, train[0].frames.topRows(4), 30, g);
  EXPECT_EQ((a - c).cwiseAbs().maxCoeff(), 0.0);

  Recorder cancel(3);
  ConditionalDbn other;
  EXPECT_TRUE(trainConditionalDbn(other, train, 2, 10, 2, 8, o1, o2, &cancel).cancelled);
}

// Binary visibles (layer 2 of a conditional DBN) are generated as drawn states, not as means
// (which settle on a fixed point and freeze the DBN's walk, docs/BENCHMARKS.md, gait).
TEST(Crbm, BinaryVisibleGenerationDrawsStates) {
  CdTrainingOptions o = fastOptions();
  o.initialWeightStd = 0.5;
  const Crbm crbm = initCrbmModelSpace(VisibleUnits::Binary, 6, 2, 5, o);
  Eigen::MatrixXd seed = Eigen::MatrixXd::Zero(2, 6);
  seed(0, 1) = 1.0;
  CrbmGenerationOptions g;
  g.seed = 3;
  const Eigen::MatrixXd z = generateCrbmModelSpace(crbm, seed, 200, g);
  ASSERT_EQ(z.rows(), 200);
  EXPECT_TRUE((z.array() == 0.0 || z.array() == 1.0).all());
  for (Eigen::Index d = 0; d < z.cols(); ++d) {
    EXPECT_GT(z.col(d).mean(), 0.05) << "unit " << d << " stuck at 0";
    EXPECT_LT(z.col(d).mean(), 0.95) << "unit " << d << " stuck at 1";
  }
  EXPECT_EQ((generateCrbmModelSpace(crbm, seed, 200, g) - z).cwiseAbs().maxCoeff(), 0.0);
  // `means`: the probabilities each frame was drawn from (the same run: the same draws), what
  // the conditional DBN's layer 1 takes for its down pass.
  Eigen::MatrixXd means;
  EXPECT_EQ((generateCrbmModelSpace(crbm, seed, 200, g, nullptr, &means) - z).cwiseAbs().maxCoeff(),
            0.0);
  ASSERT_EQ(means.rows(), 200);
  ASSERT_EQ(means.cols(), 6);
  EXPECT_TRUE((means.array() > 0.0 && means.array() < 1.0).all());
  for (Eigen::Index d = 0; d < z.cols(); ++d)
    EXPECT_NEAR(z.col(d).mean(), means.col(d).mean(), 0.12) << "unit " << d;
  // Cancelled after the first 64 frames: as many means as frames.
  Recorder cancel(1);
  const Eigen::MatrixXd part = generateCrbmModelSpace(crbm, seed, 200, g, &cancel, &means);
  EXPECT_EQ(part.rows(), 64);
  EXPECT_EQ(means.rows(), 64);
}

TEST(Crbm, ModelFilesRoundTripAndDamagedFilesNameThePath) {
  const Crbm& crbm = trainedArModel();
  const std::string path = ::testing::TempDir() + "motionlab_crbm_roundtrip.crbm";
  saveCrbmFile(path, crbm);
  const Crbm back = loadCrbmFile(path);
  EXPECT_EQ(back.W, crbm.W);
  EXPECT_EQ(back.A, crbm.A);
  {
    std::ofstream damaged(path, std::ios::trunc);
    damaged << "motionlab-crbm 7\n";
  }
  try {
    loadCrbmFile(path);
    ADD_FAILURE() << "no exception";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("version 7 is newer"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(loadCrbmFile(path), ParseError);
}
