// Authoring figures on the CMU-35 model size (VGPDS, N = 2613, D = 59, Q = 9, M = 100): the cost
// of decoding one latent point (what dragging costs per mouse event, with forward kinematics),
// batch decoding of a path, the 150 x 150 confidence field, latent IK warm-started (one target
// and four), and latent IK accuracy on the held-out walk 35_29 (targets: its true foot and hand
// positions in the body frame; each frame warm-started from the previous frame's answer).
// Usage: motionlab_bench_authoring [MODEL_FILE]   (without one: a VGPDS trained here for
// MOTIONLAB_BENCH_ITERS iterations, default 20 - enough for timings, not for accuracy)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/authoring/latent_decoder.h"
#include "core/authoring/latent_ik.h"
#include "core/experiments/nearest_neighbour.h"
#include "core/gp/gp_latent_model.h"
#include "core/numerics/parallel.h"
#include "io/cmu35.h"
#include "io/gp_model_file.h"

using namespace motionlab;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double quantile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const size_t index = std::min(
      values.size() - 1, static_cast<size_t>(p * static_cast<double>(values.size() - 1) + 0.5));
  return values[index];
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemoryForReuse();
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  GpLatentModel model = [&] {
    if (argc > 1) return loadGpModelFile(argv[1]);
    GpTrainingOptions options;
    options.latentDim = 9;
    options.inducing = 100;
    const char* iters = std::getenv("MOTIONLAB_BENCH_ITERS");
    options.iterations = iters ? std::max(1, std::atoi(iters)) : 20;
    options.fixedBetaIterations = std::min(50, options.iterations);
    GpLatentModel trained(split.train.values, split.train.ranges, split.train.times, options);
    trained.fit();
    return trained;
  }();
  std::printf("model %s N=%d D=%d Q=%d M=%d, %d iterations trained%s; %d threads\n",
              latentModelName(model.kind()).c_str(), model.rows(), model.outputDim(),
              model.latentDim(), static_cast<int>(model.inducingInputs().rows()),
              model.trainedIterations(), argc > 1 ? (std::string(", from ") + argv[1]).c_str() : "",
              coreThreadCount());

  auto start = Clock::now();
  const LatentDecoder decoder(model);
  std::printf("decoder: training posterior cached in %.1f ms (once per model)\n",
              1e3 * since(start));

  // Points near the data: training latents plus a little noise.
  std::mt19937 generator(7);
  std::normal_distribution<double> normal(0.0, 0.05);
  std::uniform_int_distribution<int> row(0, model.rows() - 1);
  const Eigen::MatrixXd& latents = decoder.trainingLatents();
  const int points = 2000;
  Eigen::MatrixXd probes(points, model.latentDim());
  for (int p = 0; p < points; ++p) {
    probes.row(p) = latents.row(row(generator));
    for (int q = 0; q < model.latentDim(); ++q) probes(p, q) += normal(generator);
  }
  const PoseFunction pose =
      cmu35PoseFunction(benchmark.skeleton, split.train.constantChannelValues);
  std::vector<double> decodeTimes, dragTimes;
  double sink = 0;
  for (int p = 0; p < points; ++p) {
    start = Clock::now();
    double variance = 0;
    const Eigen::RowVectorXd mean = decoder.decodePoint(probes.row(p), &variance);
    decodeTimes.push_back(since(start));
    start = Clock::now();
    const Pose posed = pose(decoder.decodePoint(probes.row(p)));
    dragTimes.push_back(since(start));
    sink += mean(0) + posed.positions.back().x() + variance;
  }
  std::printf(
      "decode one point: median %.1f us, p95 %.1f us; with forward kinematics (a drag "
      "step): median %.1f us, p95 %.1f us\n",
      1e6 * quantile(decodeTimes, 0.5), 1e6 * quantile(decodeTimes, 0.95),
      1e6 * quantile(dragTimes, 0.5), 1e6 * quantile(dragTimes, 0.95));
  std::vector<double> batchTimes;
  for (int r = 0; r < 11; ++r) {
    start = Clock::now();
    sink += decoder.decode(probes.topRows(600)).mean(0, 0);
    batchTimes.push_back(since(start));
  }
  std::printf("decode a 600-frame path (batch): median %.2f ms (%.2f us per frame)\n",
              1e3 * quantile(batchTimes, 0.5), 1e6 * quantile(batchTimes, 0.5) / 600);

  // The confidence field on the two most relevant dimensions, the others at the data's mean.
  std::vector<int> order(static_cast<size_t>(model.latentDim()));
  for (int q = 0; q < model.latentDim(); ++q) order[static_cast<size_t>(q)] = q;
  const Eigen::VectorXd ard = model.ardWeights();
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ard(a) > ard(b); });
  const GridAxis x = latentAxis(decoder, order[0]), y = latentAxis(decoder, order[1]);
  std::vector<double> gridTimes;
  for (int r = 0; r < 11; ++r) {
    start = Clock::now();
    const ConfidenceField field =
        confidenceField(decoder, order[0], order[1], latents.colwise().mean(), x, y);
    gridTimes.push_back(since(start));
    sink += field.variance(0, 0);
  }
  std::printf("confidence field 150 x 150 (dims %d, %d): median %.1f ms, max %.1f ms\n", order[0],
              order[1], 1e3 * quantile(gridTimes, 0.5), 1e3 * quantile(gridTimes, 1.0));

  // Latent IK on the held-out walk 35_29: targets from its real rows, warm-started from the
  // previous frame's answer (the first from the training frame nearest in pose).
  const LatentIkSolver solver(decoder, pose);
  const char* effectors[] = {"lfoot", "rfoot", "lhand", "rhand"};
  std::vector<int> joints;
  for (const char* bone : effectors) joints.push_back(asfEffectorIndex(benchmark.skeleton, bone));
  const double cm = cmu35CentimetresPerUnit(benchmark.skeleton);
  const double p95 = decoder.trainingVarianceQuantile(0.95);
  const Eigen::MatrixXd& test = split.test.values;
  const int first = nearestRows(split.train.values, test.topRows(1)).front();
  struct IkCase {
    bool oneTarget;
    double targetSd;   // skeleton units (5.64 cm each)
    double relevance;  // optimise the dimensions with ARD weight >= this x the largest
    double ceiling;    // variance ceiling, times the training p95 (0: none; 0.9: the window's,
                       // confidentLatentIkOptions)
  };
  for (const IkCase c : {IkCase{true, 0.05, 1e-3, 0.0}, IkCase{false, 0.05, 1e-3, 0.0},
                         IkCase{false, 0.05, 0.05, 0.0}, IkCase{false, 0.01, 1e-3, 0.0},
                         IkCase{false, 0.2, 1e-3, 0.0}, IkCase{false, 0.05, 1e-3, 1.0},
                         IkCase{false, 0.05, 1e-3, 0.9}, IkCase{true, 0.05, 1e-3, 0.9}}) {
    LatentIkOptions options;
    options.targetSd = c.targetSd;
    options.varianceCeiling = c.ceiling * p95;
    options.dimensions = decoder.relevantDimensions(c.relevance);
    Eigen::RowVectorXd current = latents.row(first);
    std::vector<double> times, errors;
    int confident = 0;
    for (Eigen::Index f = 0; f < test.rows(); ++f) {
      const Pose truth = pose(test.row(f));
      std::vector<EffectorTarget> targets;
      for (size_t j = c.oneTarget ? 3 : 0; j < joints.size(); ++j)
        targets.push_back({joints[j], truth.positions[static_cast<size_t>(joints[j])], 1.0});
      start = Clock::now();
      const LatentIkResult result = solver.solve(targets, current, options);
      times.push_back(since(start));
      for (double e : result.errors) errors.push_back(e * cm);
      confident += result.variance <= p95 ? 1 : 0;
      current = result.point;
    }
    std::printf(
        "latent IK, %s, sd %.2f units, %d dims, variance ceiling %.1f x p95, 35_29 (%d frames, "
        "warm-started): time median "
        "%.1f ms, p95 %.1f ms; effector error median %.2f cm, p90 %.2f cm; variance below the "
        "training p95 (%.4g) at %d of %d answers\n",
        c.oneTarget ? "one target (right hand)" : "four targets (feet, hands)", c.targetSd,
        static_cast<int>(options.dimensions.size()), c.ceiling, static_cast<int>(test.rows()),
        1e3 * quantile(times, 0.5), 1e3 * quantile(times, 0.95), quantile(errors, 0.5),
        quantile(errors, 0.9), p95, confident, static_cast<int>(test.rows()));
  }
  std::printf("(checksum %.3g)\n", sink);
  return 0;
}
