// Times one VGPDS bound + gradient evaluation on the CMU-35 training set (N = 2613, D = 59,
// Q = 9, M = 100), the figure issue 3 targets (<= 0.1 s), and its parts; also with the
// training sequences' offsets (GpTrainingOptions::sequenceOffsets).
// Usage: motionlab_bench_vgpds [repetitions]   (MOTIONLAB_THREADS=T to fix the thread count)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/numerics/parallel.h"
#include "io/cmu35.h"

using namespace motionlab;

int main(int argc, char** argv) {
  keepFreedMemoryForReuse();  // as motionlab-cli and the GUI do
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 11;
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  struct Case {
    LatentModelKind kind;
    bool sequenceOffsets;
  };
  for (const Case c : {Case{LatentModelKind::BayesianGplvm, false},
                       Case{LatentModelKind::Vgpds, false}, Case{LatentModelKind::Vgpds, true}}) {
    GpTrainingOptions options;
    options.kind = c.kind;
    options.sequenceOffsets = c.sequenceOffsets;
    options.latentDim = 9;
    options.inducing = 100;
    const GpLatentModel model(split.train.values, split.train.ranges, split.train.times, options);
    const Eigen::VectorXd x = model.parameters();
    Eigen::VectorXd gradient;
    std::vector<double> withGradient, valueOnly;
    for (int r = 0; r < repetitions; ++r) {
      auto start = std::chrono::steady_clock::now();
      model.bound(x, &gradient);
      withGradient.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      start = std::chrono::steady_clock::now();
      model.bound(x, nullptr);
      valueOnly.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(withGradient.begin(), withGradient.end());
    std::sort(valueOnly.begin(), valueOnly.end());
    std::printf(
        "%-15s N=%d D=%d Q=9 M=100: bound+gradient median %.4f s (min %.4f), bound only %.4f s, "
        "%d params, %d threads\n",
        (latentModelName(c.kind) + (c.sequenceOffsets ? "+offsets" : "")).c_str(), model.rows(),
        model.outputDim(), withGradient[withGradient.size() / 2], withGradient.front(),
        valueOnly[valueOnly.size() / 2], static_cast<int>(x.size()), coreThreadCount());
  }
  return 0;
}
