// Unit tests of the saved GP model file (io/gp_model_file.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "io/checksum.h"
#include "io/gp_model_file.h"
#include "io/parse_error.h"

using namespace motionlab;

namespace {

GpLatentModel trainedModel(LatentModelKind kind, bool sequenceOffsets = false,
                           OptimiserMethod optimiser = OptimiserMethod::Lbfgs) {
  std::mt19937 generator(11);
  std::normal_distribution<double> normal;
  const int n = 24, d = 4;
  Eigen::MatrixXd Y(n, d);
  Eigen::VectorXd times(n);
  for (int i = 0; i < n; ++i) {
    times(i) = 0.05 * (i % 12);
    for (int c = 0; c < d; ++c) Y(i, c) = std::sin(0.3 * i + c) + 0.05 * normal(generator);
  }
  GpTrainingOptions options;
  options.kind = kind;
  options.latentDim = 2;
  options.inducing = 6;
  options.iterations = 15;
  options.fixedBetaIterations = 5;
  options.sequenceOffsets = sequenceOffsets;
  options.optimiser = optimiser;
  GpLatentModel model(Y, {RowRange{0, 12}, RowRange{12, 24}}, times, options);
  model.fit();
  return model;
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("motionlab_gp_" + name)).string();
}

}  // namespace

TEST(GpModelFile, RoundTripGivesIdenticalBoundsAndPredictions) {
  for (LatentModelKind kind :
       {LatentModelKind::Gplvm, LatentModelKind::BayesianGplvm, LatentModelKind::Vgpds}) {
    const GpLatentModel model = trainedModel(kind);
    const std::string path = temp(latentModelName(kind) + ".model");
    saveGpModelFile(path, model, "unit test\nwith a line break");
    std::string description;
    const GpLatentModel loaded = loadGpModelFile(path, &description);
    EXPECT_EQ(description, "unit test with a line break");
    EXPECT_EQ(loaded.kind(), kind);
    EXPECT_EQ(loaded.trainedIterations(), model.trainedIterations());
    EXPECT_EQ(loaded.bound(), model.bound()) << latentModelName(kind);
    Eigen::MatrixXd test = model.trainingData().topRows(12);
    for (int r = 6; r < 12; ++r) test(r, 2) = std::nan("");
    const Eigen::VectorXd times = model.times().head(12);
    const Reconstruction a = model.reconstruct(test, times, 5),
                         b = loaded.reconstruct(test, times, 5);
    EXPECT_EQ(a.filled, b.filled) << latentModelName(kind);
    std::filesystem::remove(path);
  }
}

TEST(GpModelFile, RoundTripKeepsTheTrainingSequenceOffsets) {
  const GpLatentModel model = trainedModel(LatentModelKind::Vgpds, true);
  ASSERT_TRUE(model.options().sequenceOffsets);
  ASSERT_GT(model.trainingSequenceOffsets().cwiseAbs().maxCoeff(), 0.0);
  const std::string path = temp("offsets.model");
  saveGpModelFile(path, model);
  const GpLatentModel loaded = loadGpModelFile(path);
  EXPECT_TRUE(loaded.options().sequenceOffsets);
  EXPECT_EQ(loaded.trainingSequenceOffsets(), model.trainingSequenceOffsets());
  EXPECT_EQ(loaded.bound(), model.bound());
  Eigen::MatrixXd a, b;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(5, 0.0, 0.8);
  model.predictFromTimes(1, times, a);
  loaded.predictFromTimes(1, times, b);
  EXPECT_EQ(a, b);
  std::filesystem::remove(path);
}

TEST(GpModelFile, RoundTripKeepsTheOptimiser) {
  const GpLatentModel model =
      trainedModel(LatentModelKind::Vgpds, false, OptimiserMethod::ScaledConjugateGradient);
  const std::string path = temp("scg.model");
  saveGpModelFile(path, model);
  const GpLatentModel loaded = loadGpModelFile(path);
  EXPECT_EQ(loaded.options().optimiser, OptimiserMethod::ScaledConjugateGradient);
  EXPECT_EQ(loaded.bound(), model.bound());
  std::filesystem::remove(path);
}

namespace {

// The file as an older version wrote it: the current one less the given lines.
std::string olderVersion(const std::string& path, int version,
                         const std::vector<std::string>& dropped, int* removed) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "motionlab-gp-model " + std::to_string(kGpModelFileVersion));
  std::string text = "motionlab-gp-model " + std::to_string(version) + "\n";
  *removed = 0;
  while (std::getline(in, line)) {
    if (std::find(dropped.begin(), dropped.end(), line) != dropped.end()) {
      ++*removed;
      continue;
    }
    text += line + "\n";
  }
  return text;
}

}  // namespace

// Version 1 (before the offsets) had neither the option line nor the offsets matrix, and
// neither version 1 nor 2 the optimiser line: both load as L-BFGS models without offsets.
TEST(GpModelFile, OlderVersionsLoadAsLbfgsModelsWithoutOffsets) {
  const GpLatentModel model =
      trainedModel(LatentModelKind::BayesianGplvm, false, OptimiserMethod::ScaledConjugateGradient);
  const std::string path = temp("v3.model");
  saveGpModelFile(path, model);
  int removed = 0;
  const std::string v1 = olderVersion(
      path, 1, {"sequence-offsets 0", "matrix sequence-offsets 0 0", "optimiser scg"}, &removed);
  ASSERT_EQ(removed, 3);
  const std::string v2 = olderVersion(path, 2, {"optimiser scg"}, &removed);
  ASSERT_EQ(removed, 1);
  for (const std::string& text : {v1, v2}) {
    const std::string oldPath = temp("old.model");
    std::ofstream(oldPath) << text;
    const GpLatentModel loaded = loadGpModelFile(oldPath);
    EXPECT_FALSE(loaded.options().sequenceOffsets);
    EXPECT_EQ(loaded.options().optimiser, OptimiserMethod::Lbfgs);
    EXPECT_EQ(loaded.bound(), model.bound());
    std::filesystem::remove(oldPath);
  }
  std::filesystem::remove(path);
}

TEST(GpModelFile, DamagedForeignAndNewerFilesGiveClearErrors) {
  const GpLatentModel model = trainedModel(LatentModelKind::Vgpds);
  const std::string path = temp("good.model");
  saveGpModelFile(path, model);
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // The edits below are written with a fresh checksum, so that the check under test is the
  // one that answers (an edit without one is "damaged", tested in test_damaged_files.cpp).
  auto expectError = [&](std::string content, const std::string& fragment) {
    const size_t checksum = content.rfind("checksum crc32 ");
    if (checksum != std::string::npos && content.rfind("motionlab-gp-model 4\n", 0) == 0) {
      content.erase(checksum);
      content += checksumLine(content) + "\n";
    }
    const std::string bad = temp("bad.model");
    std::ofstream(bad) << content;
    try {
      loadGpModelFile(bad);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const ParseError& error) {
      EXPECT_NE(std::string(error.what()).find("motionlab_gp_bad.model"), std::string::npos)
          << error.what();
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    }
    std::filesystem::remove(bad);
  };
  expectError(text.substr(0, text.size() / 2), "");  // truncated
  expectError("motionlab-gp-model " + std::to_string(kGpModelFileVersion + 1) + "\n" +
                  text.substr(text.find('\n') + 1),
              "newer");
  expectError("hello\n", "not a MotionLab GP model file");
  std::string nan = text;
  const size_t beta = nan.find("\nbeta ") + 6;
  nan.replace(beta, nan.find('\n', beta) - beta, "nan");
  expectError(nan, "not a finite number");
  // Offsets switched on, but the file holds none for the two sequences.
  std::string offsets = text;
  offsets.replace(offsets.find("sequence-offsets 0"), 18, "sequence-offsets 1");
  expectError(offsets, "sequence offsets do not fit");
  std::string optimiser = text;
  optimiser.replace(optimiser.find("optimiser lbfgs"), 15, "optimiser newton");
  expectError(optimiser, "unknown optimiser 'newton'");
  EXPECT_THROW(loadGpModelFile(temp("does-not-exist.model")), ParseError);
  std::filesystem::remove(path);
}
