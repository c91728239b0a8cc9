// Unit tests of the fork-join helper (core/numerics/parallel.h).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/gp/gp_latent_model.h"
#include "core/numerics/parallel.h"

using namespace motionlab;

namespace {

// Sets MOTIONLAB_THREADS for one scope and restores what was there.
class ThreadsEnvironment {
 public:
  explicit ThreadsEnvironment(const std::string& value) {
    if (const char* old = std::getenv("MOTIONLAB_THREADS")) previous_ = old, had_ = true;
    setenv("MOTIONLAB_THREADS", value.c_str(), 1);
  }
  ~ThreadsEnvironment() {
    if (had_)
      setenv("MOTIONLAB_THREADS", previous_.c_str(), 1);
    else
      unsetenv("MOTIONLAB_THREADS");
  }
  ThreadsEnvironment(const ThreadsEnvironment&) = delete;
  ThreadsEnvironment& operator=(const ThreadsEnvironment&) = delete;

 private:
  std::string previous_;
  bool had_ = false;
};

}  // namespace

TEST(Parallel, RunsEveryTaskExactlyOnceOnAnyThreadCount) {
  for (const int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(37);
    parallelFor(
        37, [&](int task) { ++runs[static_cast<std::size_t>(task)]; }, threads);
    for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i].load(), 1) << i;
  }
  parallelFor(
      0, [](int) { FAIL() << "no task expected"; }, 2);
}

TEST(Parallel, RethrowsATaskFailure) {
  for (const int threads : {1, 4}) {
    try {
      parallelFor(
          20,
          [](int task) {
            if (task == 13) throw std::runtime_error("task 13 failed");
          },
          threads);
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 13 failed");
    }
  }
}

TEST(Parallel, ThreadCountComesFromTheEnvironment) {
  {
    const ThreadsEnvironment env("3");
    EXPECT_EQ(coreThreadCount(), 3);
  }
  {
    const ThreadsEnvironment env("zero");  // ignored: the hardware count
    EXPECT_GE(coreThreadCount(), 1);
  }
}

// The VGPDS bound sums psi statistics over point chunks and the temporal prior over
// sequences in parallel; neither may change a bit with the number of threads.
TEST(Parallel, VgpdsBoundAndGradientDoNotDependOnTheThreadCount) {
  std::mt19937 generator(5);
  std::normal_distribution<double> normal;
  const int sequences = 3, perSequence = 90, D = 4;
  Eigen::MatrixXd Y(sequences * perSequence, D);
  Eigen::VectorXd times(Y.rows());
  std::vector<RowRange> ranges;
  for (int s = 0; s < sequences; ++s) {
    ranges.push_back(RowRange{s * perSequence, (s + 1) * perSequence});
    for (int i = 0; i < perSequence; ++i) {
      const int row = s * perSequence + i;
      times(row) = 0.05 * i;
      for (int d = 0; d < D; ++d)
        Y(row, d) = std::sin((1.0 + d) * times(row) + s) + 0.1 * normal(generator);
    }
  }
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 3;
  options.inducing = 12;
  const GpLatentModel model(Y, ranges, times, options);
  Eigen::VectorXd x = model.parameters();
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) += 0.05 * normal(generator);
  auto evaluate = [&](const std::string& threads, Eigen::VectorXd& gradient) {
    const ThreadsEnvironment env(threads);
    return model.bound(x, &gradient);
  };
  Eigen::VectorXd one, two, five;
  const double bound1 = evaluate("1", one);
  EXPECT_EQ(evaluate("2", two), bound1);
  EXPECT_EQ(evaluate("5", five), bound1);
  EXPECT_TRUE(one == two);
  EXPECT_TRUE(one == five);
  EXPECT_TRUE(std::isfinite(bound1));
}
