// CRBM micro-benchmarks (not run by ctest). Built by: ninja motionlab_bench_crbm
//
//   motionlab_bench_crbm cd1 [--frames N] [--epochs E]
//       CD-1 training throughput of a CRBM (order 3, 150 hidden, D = 59, batches of 100) on
//       synthetic smooth sequences, one thread: prints "cd1 frames/s X".
//   motionlab_bench_crbm ais [--transitions K] [--chains C] [--threads T] [--epochs E]
//                            [--precision single|double] [--model FILE]
//       AIS on every usable frame of the CMU-35 test trial 35_29 for a CRBM trained on the
//       31 training trials as `reproduce cmu35` trains it (order 3, 150 hidden, CD-1, E = 400
//       epochs by default, autoregressive weights at 0.1 x the learning rate); K = 14500
//       (default) is the full MODELS.md schedule. With --model, the CRBM is loaded from FILE
//       if it exists, else trained and saved there (so that runs compare on one model).
//       Prints the seconds and the mean log-likelihood.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rbm/ais.h"
#include "core/motion/cmu35_representation.h"
#include "core/rbm/crbm.h"
#include "io/cmu35.h"
#include "io/crbm_file.h"

using namespace motionlab;

namespace {

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int intArgument(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 2; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  return fallback;
}

std::string stringArgument(int argc, char** argv, const std::string& name,
                           const std::string& fallback) {
  for (int i = 2; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return fallback;
}

// A few smooth random sequences (sums of sinusoids plus noise) in model space.
std::vector<Eigen::MatrixXd> syntheticSequences(int frames, int dimension) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::MatrixXd> sequences;
  const int perSequence = 500;
  for (int done = 0; done < frames; done += perSequence) {
    const int n = std::min(perSequence, frames - done);
    Eigen::MatrixXd s(n, dimension);
    for (int d = 0; d < dimension; ++d) {
      const double f = 0.02 + 0.01 * (d % 7), phase = normal(rng);
      for (int t = 0; t < n; ++t) s(t, d) = std::sin(f * t + phase) + 0.1 * normal(rng);
    }
    sequences.push_back(s);
  }
  return sequences;
}

int benchCd1(int argc, char** argv) {
  const int frames = intArgument(argc, argv, "--frames", 20000);
  const int epochs = intArgument(argc, argv, "--epochs", 10);
  constexpr int kOrder = 3, kHidden = 150, kDim = 59, kBatch = 100;
  const std::vector<Eigen::MatrixXd> data = syntheticSequences(frames, kDim);
  CdTrainingOptions options;
  options.epochs = 1;
  options.batchSize = kBatch;
  options.monitorFrames = 1;  // the per-epoch free-energy monitor is not part of the update
  Crbm crbm = initCrbmModelSpace(VisibleUnits::Gaussian, kDim, kOrder, kHidden, options);
  trainCrbmModelSpace(crbm, data, options);  // warm-up (allocation, caches)
  options.epochs = epochs;
  const auto start = std::chrono::steady_clock::now();
  trainCrbmModelSpace(crbm, data, options);
  const double elapsed = seconds(start);
  const CrbmFrames usable = usableFrames(data, kOrder);
  const long long updated =
      static_cast<long long>(usable.visible.rows() / kBatch) * kBatch * epochs;
  std::printf("cd1 order %d hidden %d D %d batch %d: %lld frames in %.3f s\n", kOrder, kHidden,
              kDim, kBatch, updated, elapsed);
  std::printf("cd1 frames/s %.0f\n", static_cast<double>(updated) / elapsed);
  return 0;
}

int benchAis(int argc, char** argv) {
  const int transitions = intArgument(argc, argv, "--transitions", 14500);
  const int epochs = intArgument(argc, argv, "--epochs", 400);
  AisOptions options;
  options.chains = intArgument(argc, argv, "--chains", 100);
  options.threads = intArgument(argc, argv, "--threads", 0);
  options.betas = transitions == 14500 ? defaultAisSchedule() : aisSchedule(transitions);
  options.precision = aisPrecisionFromString(stringArgument(argc, argv, "--precision", "single"));
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  auto sequences = [](const Cmu35Gplvm59& r) {
    std::vector<Sequence> out;
    for (std::size_t s = 0; s < r.ranges.size(); ++s)
      out.push_back(Sequence{
          r.sequenceNames[s], r.values.middleRows(r.ranges[s].start, r.ranges[s].size()), {}});
    return out;
  };
  const std::vector<Sequence> training = sequences(rows.train), test = sequences(rows.test);
  CdTrainingOptions train;
  train.epochs = epochs;
  train.autoregressiveLearningRateScale = 0.1;
  const std::string modelPath = stringArgument(argc, argv, "--model", "");
  Crbm crbm;
  if (!modelPath.empty() && std::ifstream(modelPath).good()) {
    crbm = loadCrbmFile(modelPath);
  } else {
    crbm = initCrbm(training, 3, 150, train);
    trainCrbm(crbm, training, train);
    if (!modelPath.empty()) saveCrbmFile(modelPath, crbm);
  }
  const auto start = std::chrono::steady_clock::now();
  const CrbmLogLikelihood result = crbmLogLikelihood(crbm, test, options);
  const double elapsed = seconds(start);
  double width = 0.0;
  for (const AisEstimate& e : result.partition.frames) width += e.logZHigh - e.logZLow;
  width /= static_cast<double>(result.partition.frames.size());
  std::printf("ais %zu frames x %d chains x %d transitions: %.2f s (%.3f ms/transition)\n",
              result.partition.frames.size(), options.chains, transitions, elapsed,
              1e3 * elapsed / transitions);
  std::printf("ais full-schedule seconds (extrapolated to 14500 transitions) %.1f\n",
              elapsed * 14500.0 / transitions);
  std::printf("ais mean log-likelihood %.4f per frame, mean log Z band width %.4f\n",
              result.meanLogLikelihood, width);
  std::printf("ais precision %s, %d threads\n", toString(options.precision).c_str(),
              options.threads);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "cd1") return benchCd1(argc, argv);
    if (mode == "ais") return benchAis(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "motionlab_bench_crbm: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr,
               "usage: motionlab_bench_crbm cd1 [--frames N] [--epochs E]\n"
               "       motionlab_bench_crbm ais [--transitions K] [--chains C] "
               "[--threads T] [--epochs E] [--precision single|double] [--model FILE]\n");
  return 2;
}
