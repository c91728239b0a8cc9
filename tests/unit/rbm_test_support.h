#pragma once
// Random RBMs with random biases, shared by the RBM and AIS tests.
#include <random>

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

}  // namespace motionlab::test_support
