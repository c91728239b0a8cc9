// Unit tests of the CMU-35 benchmark's error measures and nearest-neighbour baselines.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/experiments/nearest_neighbour.h"
#include "core/experiments/taylor_errors.h"
#include "core/motion/cmu35_representation.h"
#include "io/cmu35.h"

using namespace motionlab;

namespace {

Eigen::VectorXd taylorScaleWith(std::initializer_list<std::pair<int, double>> entries) {
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(59);
  for (const auto& [index, value] : entries) scale(index) = value;
  return scale;
}

// |value - printed| <= half a unit of the printed value's last decimal.
void expectPrinted(double value, double printed, int decimals, const char* what) {
  const double halfUnit = 0.5 * std::pow(10.0, -decimals);
  EXPECT_LE(std::abs(value - printed), halfUnit)
      << what << ": " << value << " vs printed " << printed;
}

}  // namespace

TEST(Metrics, TaylorScaledAndRmsAngleErrorsOnAHandComputedExample) {
  // Missing columns 0 and 3 -> Taylor scale entries 9 and 12.
  const Eigen::VectorXd scale = taylorScaleWith({{9, 2.0}, {12, 0.5}, {3, 100.0}, {0, 100.0}});
  Eigen::MatrixXd errorDegrees(2, 2);
  errorDegrees << 1.0, 2.0,  //
      3.0, -4.0;
  const Eigen::MatrixXd predicted = Eigen::MatrixXd::Constant(2, 2, 0.25);
  const Eigen::MatrixXd truth = predicted + errorDegrees * (kPi / 180.0);
  const TaylorAngleErrors errors = taylorAngleErrors(truth, predicted, {0, 3}, scale);
  // ((1*2)^2 + (2*0.5)^2 + (3*2)^2 + (4*0.5)^2) / 2 columns = (4 + 1 + 36 + 4) / 2.
  EXPECT_NEAR(errors.taylorScaled, 22.5, 1e-12);
  // sqrt((1 + 4 + 9 + 16) / 4).
  EXPECT_NEAR(errors.rmsAngleDegrees, std::sqrt(7.5), 1e-12);
  // Per column: column 0 has errors 1, 3 (scale 2): term (4 + 36) / 2 = 20, mean 2, offset
  // 2 frames * (2 * 2)^2 / 2 = 16; column 3 has 2, -4 (scale 0.5): term (1 + 4) / 2 = 2.5,
  // mean -1, offset 2 * 0.5^2 / 2 = 0.25.
  ASSERT_EQ(errors.columns.size(), 2u);
  EXPECT_EQ(errors.columns[0].column, 0);
  EXPECT_NEAR(errors.columns[0].taylorScaled, 20.0, 1e-12);
  EXPECT_NEAR(errors.columns[0].offsetScaled, 16.0, 1e-12);
  EXPECT_NEAR(errors.columns[0].meanErrorDegrees, 2.0, 1e-12);
  EXPECT_NEAR(errors.columns[0].rmsDegrees, std::sqrt(5.0), 1e-12);
  EXPECT_EQ(errors.columns[1].column, 3);
  EXPECT_NEAR(errors.columns[1].taylorScaled, 2.5, 1e-12);
  EXPECT_NEAR(errors.columns[1].offsetScaled, 0.25, 1e-12);
  EXPECT_NEAR(errors.columns[1].meanErrorDegrees, -1.0, 1e-12);
  EXPECT_NEAR(errors.columns[1].rmsDegrees, std::sqrt(10.0), 1e-12);
  // A constant error is all offset.
  const TaylorAngleErrors constant =
      taylorAngleErrors(predicted.array() + 0.01, predicted, {0, 3}, scale);
  for (const ColumnError& c : constant.columns)
    EXPECT_NEAR(c.offsetScaled, c.taylorScaled, 1e-9 * c.taylorScaled);

  // Swapping the column order together with the block's columns changes nothing.
  const TaylorAngleErrors swapped =
      taylorAngleErrors(truth.rowwise().reverse(), predicted.rowwise().reverse(), {3, 0}, scale);
  EXPECT_NEAR(swapped.taylorScaled, 22.5, 1e-12);
  // No error, no score.
  const TaylorAngleErrors none = taylorAngleErrors(truth, truth, {0, 3}, scale);
  EXPECT_EQ(none.taylorScaled, 0.0);
  EXPECT_EQ(none.rmsAngleDegrees, 0.0);
}

TEST(Metrics, RejectsInconsistentInput) {
  const Eigen::VectorXd scale = Eigen::VectorXd::Ones(59);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(taylorAngleErrors(a, Eigen::MatrixXd::Zero(3, 3), {0, 1}, scale),
               std::invalid_argument);
  EXPECT_THROW(taylorAngleErrors(a, a, {0}, scale), std::invalid_argument);
  EXPECT_THROW(taylorAngleErrors(a, a, {0, 0}, scale), std::invalid_argument);
  EXPECT_THROW(taylorAngleErrors(a, a, {0, 50}, scale),
               std::invalid_argument);  // root column: no Taylor scale
  EXPECT_THROW(taylorAngleErrors(a, a, {-1, 2}, scale), std::invalid_argument);
  EXPECT_THROW(taylorAngleErrors(a, a, {0, 1}, Eigen::VectorXd::Ones(50)), std::invalid_argument);
  EXPECT_THROW(taylorAngleErrors(Eigen::MatrixXd(0, 0), Eigen::MatrixXd(0, 0), {}, scale),
               std::invalid_argument);
  Eigen::MatrixXd nan = a;
  nan(1, 1) = std::nan("");
  EXPECT_THROW(taylorAngleErrors(nan, a, {0, 1}, scale), std::invalid_argument);
}

TEST(NearestNeighbour, NearestRowsMatchesBruteForceAndBreaksTiesLow) {
  std::mt19937 generator(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd reference(300, 7);
  Eigen::MatrixXd queries(50, 7);
  for (Eigen::Index i = 0; i < reference.size(); ++i)
    reference.data()[i] = 100.0 + normal(generator);
  for (Eigen::Index i = 0; i < queries.size(); ++i) queries.data()[i] = 100.0 + normal(generator);
  reference.row(200) = reference.row(17);  // an exact duplicate: index 17 must win
  queries.row(5) = reference.row(17);
  const std::vector<int> nearest = nearestRows(reference, queries);
  ASSERT_EQ(nearest.size(), 50u);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    int best = 0;
    for (Eigen::Index r = 1; r < reference.rows(); ++r)
      if ((reference.row(r) - queries.row(q)).squaredNorm() <
          (reference.row(best) - queries.row(q)).squaredNorm())
        best = static_cast<int>(r);
    EXPECT_EQ(nearest[static_cast<size_t>(q)], best) << q;
  }
  EXPECT_EQ(nearest[5], 17);
  EXPECT_THROW(nearestRows(Eigen::MatrixXd(0, 7), queries), std::invalid_argument);
  EXPECT_THROW(nearestRows(reference, Eigen::MatrixXd::Zero(2, 6)), std::invalid_argument);
}

TEST(NearestNeighbour, ReconstructionOnATinyExampleByHand) {
  // Columns: 0 and 1 are missing in the last two test rows, column 2 is present.
  Eigen::MatrixXd train(3, 3);
  train << 0.1, 0.2, 0.0,  //
      0.3, 0.4, 1.0,       //
      0.5, 0.6, 2.0;
  Eigen::MatrixXd test(3, 3);
  test << 9.0, 9.0, 9.0,  // fully observed row, not scored
      0.0, 0.0, 1.9,      // nearest on column 2: train row 2
      0.0, 0.0, 0.4;      // nearest: train row 0
  const Eigen::VectorXd scale = Eigen::VectorXd::Ones(59);
  for (const NeighbourSpace space : {NeighbourSpace::Normalised, NeighbourSpace::CentredOriginal}) {
    const NearestNeighbourReconstruction result =
        nearestNeighbourReconstruction(train, test, {0, 1}, scale, space, 1);
    EXPECT_EQ(result.neighbours, (std::vector<int>{2, 0}));
    ASSERT_EQ(result.predicted.rows(), 2);
    EXPECT_EQ(result.predicted(0, 0), 0.5);
    EXPECT_EQ(result.predicted(0, 1), 0.6);
    EXPECT_EQ(result.predicted(1, 0), 0.1);
    EXPECT_EQ(result.predicted(1, 1), 0.2);
    const double d = 180.0 / kPi;
    const double sumSquares = (0.25 + 0.36 + 0.01 + 0.04) * d * d;
    EXPECT_NEAR(result.errors.taylorScaled, sumSquares / 2.0, 1e-9);
    EXPECT_NEAR(result.errors.rmsAngleDegrees, std::sqrt(sumSquares / 4.0), 1e-12);
  }
  EXPECT_THROW(
      nearestNeighbourReconstruction(train, test, {}, scale, NeighbourSpace::Normalised, 1),
      std::invalid_argument);
  EXPECT_THROW(
      nearestNeighbourReconstruction(train, test, {0, 1, 2}, scale, NeighbourSpace::Normalised, 1),
      std::invalid_argument);
  EXPECT_THROW(
      nearestNeighbourReconstruction(train, test, {0, 3}, scale, NeighbourSpace::Normalised, 1),
      std::invalid_argument);
  EXPECT_THROW(
      nearestNeighbourReconstruction(train, test, {0}, scale, NeighbourSpace::Normalised, 3),
      std::invalid_argument);
}

TEST(NearestNeighbour, SpacesDifferWhenColumnScalesDiffer) {
  // Column 1 has a large spread: in centred original units it dominates the distance, after
  // normalising it does not.
  Eigen::MatrixXd train(4, 3);
  train << 0.0, 0.0, 5.0,  //
      0.1, 3.0, 6.0,       //
      0.0, 10.0, 7.0,      //
      0.1, 10.0, 8.0;
  Eigen::MatrixXd test(1, 3);
  test << 0.1, 1.0, 0.0;  // column 2 missing
  // Centred: row 0 at 0.01 + 1 beats row 1 at 0 + 4. Normalised (scales ~17.3 and ~0.198):
  // row 0 at ~3.04 loses to row 1 at ~0.157.
  const Eigen::VectorXd scale = Eigen::VectorXd::Ones(59);
  const auto normalised =
      nearestNeighbourReconstruction(train, test, {2}, scale, NeighbourSpace::Normalised, 0);
  const auto centred =
      nearestNeighbourReconstruction(train, test, {2}, scale, NeighbourSpace::CentredOriginal, 0);
  EXPECT_EQ(normalised.neighbours, (std::vector<int>{1}));
  EXPECT_EQ(centred.neighbours, (std::vector<int>{0}));
  EXPECT_EQ(normalised.predicted(0, 0), 6.0);
  EXPECT_EQ(centred.predicted(0, 0), 5.0);
}

// THE KEY TEST: the eight nearest-neighbour figures of PREPROCESSING.md §6.
TEST(NearestNeighbour, ReproducesThePublishedCmu35Figures) {
  const Cmu35Benchmark benchmark = loadCmu35(std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35");
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  ASSERT_EQ(split.train.values.rows(), 2613);
  ASSERT_EQ(split.test.values.rows(), 124);
  const auto run = [&](const std::vector<int>& block, NeighbourSpace space) {
    const NearestNeighbourReconstruction result = nearestNeighbourReconstruction(
        split.train.values, split.test.values, block, benchmark.taylorScale, space);
    EXPECT_EQ(result.predicted.rows(), 62);
    EXPECT_EQ(result.predicted.cols(), static_cast<Eigen::Index>(block.size()));
    EXPECT_EQ(result.neighbours.size(), 62u);
    return result.errors;
  };
  const TaylorAngleErrors legNn = run(legIndices(), NeighbourSpace::Normalised);
  const TaylorAngleErrors bodyNn = run(bodyIndices(), NeighbourSpace::Normalised);
  const TaylorAngleErrors legScaled = run(legIndices(), NeighbourSpace::CentredOriginal);
  const TaylorAngleErrors bodyScaled = run(bodyIndices(), NeighbourSpace::CentredOriginal);
  std::printf("NN normalised: leg SC %.17g RA %.17g body SC %.17g RA %.17g\n", legNn.taylorScaled,
              legNn.rmsAngleDegrees, bodyNn.taylorScaled, bodyNn.rmsAngleDegrees);
  std::printf("NN centred:    leg SC %.17g RA %.17g body SC %.17g RA %.17g\n",
              legScaled.taylorScaled, legScaled.rmsAngleDegrees, bodyScaled.taylorScaled,
              bodyScaled.rmsAngleDegrees);
  expectPrinted(legNn.taylorScaled, 13.498, 3, "NN leg SC");
  expectPrinted(legNn.rmsAngleDegrees, 4.4436, 4, "NN leg RA");
  expectPrinted(bodyNn.taylorScaled, 20.856, 3, "NN body SC");
  expectPrinted(bodyNn.rmsAngleDegrees, 2.6222, 4, "NN body RA");
  expectPrinted(legScaled.taylorScaled, 14.010, 3, "NN scaled leg SC");
  expectPrinted(legScaled.rmsAngleDegrees, 4.1123, 4, "NN scaled leg RA");
  expectPrinted(bodyScaled.taylorScaled, 30.888, 3, "NN scaled body SC");
  expectPrinted(bodyScaled.rmsAngleDegrees, 3.1980, 4, "NN scaled body RA");
}
