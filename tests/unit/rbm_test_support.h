#pragma once
// Shared by the RBM, CRBM, AIS and checkpoint-selection tests: random RBMs with random
// biases, a known autoregressive process to learn, and an observer that records progress.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/motion/dataset.h"
#include "core/numerics/progress.h"
#include "core/rbm/rbm.h"

namespace motionlab::test_support {

inline Rbm randomModel(VisibleUnits units, int d, int h, double weightStd, double biasStd,
                       std::uint64_t seed) {
  Rbm rbm = randomRbm(units, d, h, weightStd, seed);
  std::mt19937_64 rng(seed + 100);
  std::normal_distribution<double> normal(0.0, biasStd);
  for (int i = 0; i < d; ++i) rbm.b(i) = normal(rng);
  for (int j = 0; j < h; ++j) rbm.c(j) = normal(rng);
  return rbm;
}

constexpr double kArNoise = 0.1;

// Three damped oscillators (AR(2) each, roots 0.97 e^{+-i theta}) with a cross-coupling, plus
// one constant channel: a known linear-Gaussian process of order 2.
inline std::vector<Sequence> arSequences(int count, int length, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, kArNoise);
  const double r = 0.97, theta[3] = {0.3, 0.5, 0.2};
  std::vector<Sequence> out;
  for (int s = 0; s < count; ++s) {
    Sequence seq;
    seq.name = "ar" + std::to_string(s);
    seq.frames.resize(length, 4);
    Eigen::Vector3d x1 = Eigen::Vector3d::Zero(), x2 = Eigen::Vector3d::Zero();
    for (int t = -50; t < length; ++t) {  // burn-in
      Eigen::Vector3d x;
      for (int d = 0; d < 3; ++d)
        x(d) = 2 * r * std::cos(theta[d]) * x1(d) - r * r * x2(d) + noise(rng);
      x(2) += 0.3 * x1(0);
      x2 = x1;
      x1 = x;
      if (t >= 0) seq.frames.row(t) << x.transpose(), 5.0;
    }
    out.push_back(seq);
  }
  return out;
}

class Recorder : public ProgressObserver {
 public:
  explicit Recorder(int cancelAfter = 1 << 30) : cancelAfter_(cancelAfter) {}
  void progress(double fraction, const std::string& message) override {
    fractions.push_back(fraction);
    messages.push_back(message);
  }
  bool cancelRequested() const override {
    return static_cast<int>(messages.size()) >= cancelAfter_;
  }
  std::vector<double> fractions;
  std::vector<std::string> messages;

 private:
  int cancelAfter_;
};

}  // namespace motionlab::test_support
