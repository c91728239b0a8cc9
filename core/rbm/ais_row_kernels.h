#pragma once
// The per-row kernels of Gaussian-RBM AIS (ais.cpp; internal, include it only from there):
// the shared read-only model (W, the "four Russians" tables of partial column sums of W, the
// hidden marginal's linear term) and the portable row kernels, one Bernoulli draw of h per
// row and the table lookup of W h. The AVX-512 versions of the float path are in
// ais_row_kernels_avx512.h.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace motionlab {
// Internal linkage, as when these lived in ais.cpp (the one file that includes them): the
// compiler then inlines the row kernels into the block loop exactly as it did there.
namespace {  // NOLINT(google-build-namespaces)

template <typename Scalar>
using RowMatrixOf = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// u = W h is formed from tables of partial column sums ("four Russians"): the hidden units
// are cut into groups of kGroupBits, and for each group the table holds W times each of its
// 2^kGroupBits patterns, so W h is a sum of H / kGroupBits table rows instead of a product.
// The tables are built once per run (W does not change); h is kept as bits.
constexpr int kGroupBits = 4;
constexpr int kGroupPatterns = 1 << kGroupBits;
// Chain rows whose random numbers are drawn together (they stay in the L1 cache).
constexpr int kTileRows = 16;
// Rows of W^T and of the chain matrices are padded to a multiple of this many entries.
constexpr int kPad = 16;

// Uniform in (0, 1) from 32 random bits: float keeps 24 of them (an odd multiple of 2^-24,
// exactly representable), double all 32.
inline float uniformFromBits(std::uint32_t bits, float) {
  return static_cast<float>(static_cast<std::int32_t>((bits >> 8) | 1U)) * 0x1.0p-24f;
}
inline double uniformFromBits(std::uint32_t bits, double) {
  return (static_cast<double>(bits) + 0.5) * 0x1.0p-32;
}

// What every block shares (read-only).
template <typename Scalar>
struct GaussianAisModel {
  int D = 0, H = 0, Dp = 0, groups = 0, words = 0;
  RowMatrixOf<Scalar> W;      // D x H, the sampling product's operand
  std::vector<Scalar> table;  // groups x kGroupPatterns x Dp, zero-padded
  Eigen::MatrixXd g;          // frames x H: c* + W^T b*, the hidden marginal's linear term
  const std::vector<double>* betas = nullptr;
  int chains = 0, framesPerBlock = 0;
  std::uint64_t seed = 0;

  GaussianAisModel(const Eigen::MatrixXd& w, Eigen::MatrixXd linear) : g(std::move(linear)) {
    D = static_cast<int>(w.rows());
    H = static_cast<int>(w.cols());
    Dp = (D + kPad - 1) / kPad * kPad;
    groups = (H + kGroupBits - 1) / kGroupBits;
    words = (H + 63) / 64;
    W = w.cast<Scalar>();
    table.assign(static_cast<std::size_t>(groups) * kGroupPatterns * Dp, Scalar(0));
    for (int group = 0; group < groups; ++group)
      for (int c = 1; c < kGroupPatterns; ++c)
        for (int d = 0; d < D; ++d) {
          double sum = 0.0;  // summed in double, rounded once
          for (int i = 0; i < kGroupBits; ++i)
            if (((c >> i) & 1) != 0 && group * kGroupBits + i < H)
              sum += w(d, group * kGroupBits + i);
          table[(static_cast<std::size_t>(group) * kGroupPatterns + c) * Dp + d] =
              static_cast<Scalar>(sum);
        }
  }
};

// ---- row kernels: portable versions -------------------------------------------------------

// Bits of h_j ~ Bernoulli(sigmoid(beta (x_j + g_j))): h_j = 1 iff u_j (1 + exp(-beta (x_j +
// g_j))) < 1, u_j uniform. scratch: H entries.
template <typename Scalar>
void bernoulliRowPortable(const Scalar* x, const Scalar* g, const std::uint32_t* bits, int H,
                          Scalar beta, std::uint64_t* words, Scalar* scratch) {
  using Array = Eigen::Array<Scalar, Eigen::Dynamic, 1>;
  Eigen::Map<Array> e(scratch, H);
  e = (-beta * (Eigen::Map<const Array>(x, H) + Eigen::Map<const Array>(g, H))).exp();
  for (int j0 = 0, w = 0; j0 < H; j0 += 64, ++w) {
    const int n = std::min(64, H - j0);
    std::uint64_t word = 0;
    for (int k = 0; k < n; ++k) {
      const Scalar u = uniformFromBits(bits[j0 + k], Scalar{});
      word |= static_cast<std::uint64_t>(u + u * e[j0 + k] < Scalar(1)) << k;
    }
    words[w] = word;
  }
}

// From the bits of h: s = h.g (gTable: the frame's groups x kGroupPatterns sums of g),
// q = ||W h||^2 and, when y is non-null, y = beta W h + z. DP: m.Dp when it is one of the
// compiled widths (the accumulator then lives in registers), 0 for any other width
// (scratch: Dp entries).
template <int DP, typename Scalar>
void lookupRowPortable(const GaussianAisModel<Scalar>& m, const std::uint64_t* words,
                       const double* gTable, const Scalar* z, Scalar beta, Scalar* y, double& s,
                       double& q, Scalar* scratch) {
  static_assert(64 % kGroupBits == 0, "groups must not straddle words");
  constexpr int kGroupsPerWord = 64 / kGroupBits;
  const int Dp = DP > 0 ? DP : m.Dp;
  Scalar fixed[DP > 0 ? DP : 1];
  Scalar* acc = DP > 0 ? fixed : scratch;
  for (int d = 0; d < Dp; ++d) acc[d] = Scalar(0);
  double sum0 = 0.0, sum1 = 0.0;
  const Scalar* table = m.table.data();
  const std::size_t groupStride = static_cast<std::size_t>(kGroupPatterns) * Dp;
  for (int w = 0, group = 0; w < m.words; ++w) {
    std::uint64_t bits = words[w];
    const int end = std::min(m.groups, group + kGroupsPerWord);
    for (; group < end; ++group, bits >>= kGroupBits) {
      const unsigned c = static_cast<unsigned>(bits & (kGroupPatterns - 1));
      const Scalar* t = table + group * groupStride + c * static_cast<std::size_t>(Dp);
      for (int d = 0; d < Dp; ++d) acc[d] += t[d];
      ((group & 1) != 0 ? sum1 : sum0) += gTable[group * kGroupPatterns + static_cast<int>(c)];
    }
  }
  s = sum0 + sum1;
  double norm = 0.0;
  for (int d = 0; d < Dp; ++d) norm += static_cast<double>(acc[d]) * acc[d];  // padding is 0
  q = norm;
  if (y != nullptr)
    for (int d = 0; d < m.D; ++d) y[d] = beta * acc[d] + z[d];
}

}  // namespace
}  // namespace motionlab
