// Times the psi statistics (forward) and all their gradients (mu, S, Z, kernel parameters) at
// the size of the CMU-35 VGPDS run: N = 2613, Q = 9, M = 100, kernel rbf + bias + white.
// Usage: motionlab_bench_psi [repeats=15] [kernel=rbf+bias+white] [N] [M] [Q]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/gp/kernel.h"
#include "core/numerics/parallel.h"
#include "core/gp/psi_statistics.h"

using namespace motionlab;

namespace {

Eigen::MatrixXd randomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng, double lo,
                             double hi, bool gaussian) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(lo, hi);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = gaussian ? normal(rng) : uniform(rng);
  return m;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  keepFreedMemoryForReuse();  // as motionlab-cli and the GUI do
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const std::string name = argc > 2 ? argv[2] : "rbf+bias+white";
  const int N = argc > 3 ? std::atoi(argv[3]) : 2613;
  const int M = argc > 4 ? std::atoi(argv[4]) : 100;
  const int Q = argc > 5 ? std::atoi(argv[5]) : 9;

  std::mt19937 rng(1);
  auto kernel = makeKernel(name, Q);
  Eigen::VectorXd values = Eigen::VectorXd::Constant(kernel->numParams(), 0.135);
  values(0) = 0.0219;  // rbf variance of the CMU-35 demo; alpha = 5 / range^2 ~ 0.3
  for (int q = 0; q < Q && name.rfind("rbf", 0) == 0; ++q) values(1 + q) = 0.3;
  kernel->setValues(values);
  const Eigen::MatrixXd mu = randomMatrix(N, Q, rng, 0, 0, true);
  const Eigen::MatrixXd S = randomMatrix(N, Q, rng, 0.05, 0.5, false);
  const Eigen::MatrixXd Z = mu.topRows(M);
  const Eigen::MatrixXd G1 = randomMatrix(N, M, rng, 0, 0, true);
  Eigen::MatrixXd G2 = randomMatrix(M, M, rng, 0, 0, true);
  G2 = 0.5 * (G2 + G2.transpose()).eval();

  using Clock = std::chrono::steady_clock;
  std::vector<double> tForward, tGradient, tTotal;
  double checksum = 0.0;
  for (int r = 0; r < repeats + 1; ++r) {  // the first run warms caches and is discarded
    const auto t0 = Clock::now();
    const PsiStatistics s = computePsiStatistics(*kernel, mu, S, Z);
    const auto t1 = Clock::now();
    const PsiGradients g = computePsiGradients(*kernel, mu, S, Z, 1.0, G1, G2);
    const auto t2 = Clock::now();
    checksum += s.psi0 + s.psi2.sum() + g.dMu.sum() + g.dTheta.sum();
    if (r == 0) continue;
    tForward.push_back(std::chrono::duration<double>(t1 - t0).count());
    tGradient.push_back(std::chrono::duration<double>(t2 - t1).count());
    tTotal.push_back(std::chrono::duration<double>(t2 - t0).count());
  }
  std::printf("psi statistics, kernel %s, N=%d M=%d Q=%d, %d threads, median of %d runs\n",
              name.c_str(), N, M, Q, coreThreadCount(), repeats);
  std::printf("  forward (psi0, Psi1, Psi2):          %8.2f ms\n", 1e3 * median(tForward));
  std::printf("  gradients (mu, S, Z, theta):         %8.2f ms\n", 1e3 * median(tGradient));
  std::printf("  forward + gradients:                 %8.2f ms (min %.2f ms)\n",
              1e3 * median(tTotal), 1e3 * *std::min_element(tTotal.begin(), tTotal.end()));
  std::printf("  (checksum %.6g)\n", checksum);
  return 0;
}
