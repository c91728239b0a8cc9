// Times one VGPDS bound + gradient on raw-pixel-video-sized problems (issue 15): the dog clip
// (N = 53 training frames, D = 230,400, Q = 35, M = 53, time kernel RBF + periodic + bias +
// white), ocean-sized (N 75, D 101,376, Q 20) and Missa-crop-sized (N 71, D 16,384, Q 25). The
// model reads the data through Y Y^T (core/gp/vardtc_gram.h), formed once at set-up; for
// comparison, one plain VarDTC evaluation that multiplies the N x D data (what the bound
// costs without it). Synthetic smooth frames stand in for the clips (the cost does not depend
// on the pixel values). Usage: motionlab_bench_video [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/gp/psi_statistics.h"
#include "core/gp/vardtc.h"
#include "core/numerics/parallel.h"

using namespace motionlab;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void benchmark(const char* label, int n, int d, int q, const char* timeKernel, int repetitions) {
  std::mt19937 generator(1);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd weights(4, d);
  for (Eigen::Index i = 0; i < weights.size(); ++i) weights.data()[i] = normal(generator);
  Eigen::MatrixXd Y(n, d);
  for (int i = 0; i < n; ++i) {
    const double t = 0.2 * i;
    const Eigen::RowVector4d x(std::sin(t), std::cos(0.7 * t), std::sin(1.9 * t), 0.1 * t);
    Y.row(i) = 128.0 + 40.0 * (x * weights).array().tanh();
  }
  Y = (Y.rowwise() - Y.colwise().mean()) / 40.0;
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = q;
  options.inducing = n;
  options.kernel = "rbf+bias+white";
  options.timeKernel = timeKernel;
  auto start = std::chrono::steady_clock::now();
  const GpLatentModel model(Y, {}, Eigen::VectorXd(), options);
  const double setUp = seconds(start);
  const Eigen::VectorXd x = model.parameters();
  Eigen::VectorXd gradient;
  std::vector<double> times;
  for (int r = 0; r < repetitions; ++r) {
    start = std::chrono::steady_clock::now();
    model.bound(x, &gradient);
    times.push_back(seconds(start));
  }
  std::sort(times.begin(), times.end());
  // The plain bound's data products on the same statistics, once.
  const PsiStatistics psi = computePsiStatistics(model.kernel(), model.latentMeans(),
                                                 model.latentVariances(), model.inducingInputs());
  Eigen::MatrixXd K = model.kernel().K(model.inducingInputs());
  K.diagonal().array() += 1e-6 * K.diagonal().mean();
  start = std::chrono::steady_clock::now();
  varDtcBound(psi.psi0, psi.psi1, psi.psi2, K, Y, model.noisePrecision());
  const double plain = seconds(start);
  std::printf(
      "%-6s N=%d D=%d Q=%d M=%d (%s): set-up %.2f s, bound+gradient median %.2f ms (min %.2f, "
      "max %.2f) over %d, Y Y^T path %s; plain VarDTC alone (N x D products) %.1f ms; %d params, "
      "%d threads\n",
      label, n, d, q, n, timeKernel, setUp, 1e3 * times[times.size() / 2], 1e3 * times.front(),
      1e3 * times.back(), repetitions, model.usesDataGram() ? "on" : "off", 1e3 * plain,
      model.numParameters(), coreThreadCount());
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemoryForReuse();
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 21;
  benchmark("dog", 53, 230400, 35, "rbf+periodic+bias+white", repetitions);
  benchmark("ocean", 75, 101376, 20, "rbf+bias+white", repetitions);
  benchmark("missa", 71, 16384, 25, "matern32+bias+white", repetitions);
  return 0;
}
