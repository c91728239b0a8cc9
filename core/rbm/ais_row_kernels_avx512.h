#pragma once
// The AVX-512 row kernels of Gaussian-RBM AIS, float path (ais.cpp; internal, include it only
// from there): the Bernoulli draw of h with the generator's state in registers, and W h of one
// or two rows at once from the lookup tables. Without AVX-512 this header is empty and ais.cpp
// uses the portable kernels (ais_row_kernels.h).
#if defined(__AVX512F__)
#include <immintrin.h>

#include <cstdint>

#include "core/rbm/ais_random.h"
#include "core/rbm/ais_row_kernels.h"

namespace motionlab {
// Internal linkage, as when these lived in ais.cpp (the one file that includes them): the
// compiler then inlines the row kernels into the block loop exactly as it did there.
namespace {  // NOLINT(google-build-namespaces)

// ---- row kernels: AVX-512 versions of the float path ---------------------------------------

inline __mmask16 tailMask(int remaining) {
  return remaining >= 16 ? static_cast<__mmask16>(0xFFFF)
                         : static_cast<__mmask16>((1U << remaining) - 1U);
}

void bernoulliRowAvx512(const float* x, const float* g, BulkRng::State& st, int H, float beta,
                        std::uint64_t* words) {
  const __m512 minusBeta = _mm512_set1_ps(-beta), scale = _mm512_set1_ps(0x1.0p-24f),
               one = _mm512_set1_ps(1.0f);
  const __m512i low = _mm512_set1_epi32(1);
  for (int j0 = 0, w = 0; j0 < H; j0 += 64, ++w) {
    std::uint64_t word = 0;
    for (int j = j0; j < std::min(H, j0 + 64); j += 16) {
      const __mmask16 valid = tailMask(H - j);
      const __m512 a = _mm512_mul_ps(minusBeta, _mm512_add_ps(_mm512_maskz_loadu_ps(valid, x + j),
                                                              _mm512_maskz_loadu_ps(valid, g + j)));
      const __m512 e = Eigen::internal::pexp<Eigen::internal::Packet16f>(a);
      const __m512i b = _mm512_or_si512(_mm512_srli_epi32(BulkRng::step512(st), 8), low);
      const __m512 u = _mm512_mul_ps(_mm512_cvtepi32_ps(b), scale);
      const __mmask16 on =
          _mm512_mask_cmp_ps_mask(valid, _mm512_fmadd_ps(u, e, u), one, _CMP_LT_OQ);
      word |= static_cast<std::uint64_t>(on) << (j - j0);
    }
    words[w] = word;
  }
}

// s = h.g by masked adds over g (gRow: double, padded with zeros to a multiple of 16),
// q = ||W h||^2 in double and, when y is non-null, y = beta W h + z, from the row's W h in NV
// registers.
template <int NV>
inline void finishRowAvx512(const GaussianAisModel<float>& m, const std::uint64_t* words,
                            const double* gRow, const __m512* u, const float* z, float beta,
                            float* y, double& s, double& q) {
  __m512d s0 = _mm512_setzero_pd(), s1 = _mm512_setzero_pd();
  for (int j = 0; j < m.H; j += 16) {
    const unsigned mask = static_cast<unsigned>(words[j >> 6] >> (j & 63)) & 0xFFFFU;
    s0 = _mm512_mask_add_pd(s0, static_cast<__mmask8>(mask), s0, _mm512_loadu_pd(gRow + j));
    s1 =
        _mm512_mask_add_pd(s1, static_cast<__mmask8>(mask >> 8), s1, _mm512_loadu_pd(gRow + j + 8));
  }
  s = _mm512_reduce_add_pd(_mm512_add_pd(s0, s1));
  // Padding entries are zero, so the squared norm may run over all NV * 16.
  __m512d norm0 = _mm512_setzero_pd(), norm1 = _mm512_setzero_pd();
  for (int v = 0; v < NV; ++v) {
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(u[v]));
    const __m512d hi =
        _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(u[v]), 1)));
    norm0 = _mm512_fmadd_pd(lo, lo, norm0);
    norm1 = _mm512_fmadd_pd(hi, hi, norm1);
  }
  q = _mm512_reduce_add_pd(_mm512_add_pd(norm0, norm1));
  if (y != nullptr) {
    const __m512 bv = _mm512_set1_ps(beta);
    for (int v = 0; v < NV; ++v) {
      const __mmask16 valid = tailMask(m.D - 16 * v);
      _mm512_storeu_ps(y + 16 * v,
                       _mm512_fmadd_ps(bv, u[v], _mm512_maskz_loadu_ps(valid, z + 16 * v)));
    }
  }
}

// W h of R = 1 or 2 rows at once (NV = Dp / 16 registers per row), then finishRowAvx512 for
// each: two rows keep twice as many independent table loads and adds in flight.
template <int NV, int R>
void lookupRowsAvx512(const GaussianAisModel<float>& m, const std::uint64_t* const* words,
                      const double* const* gRow, const float* const* z, float beta, float* const* y,
                      double* s, double* q) {
  static_assert(64 % kGroupBits == 0, "groups must not straddle words");
  static_assert(R == 1 || R == 2, "one or two rows");
  constexpr int kGroupsPerWord = 64 / kGroupBits;
  constexpr std::size_t kGroupStride = static_cast<std::size_t>(kGroupPatterns) * NV * 16;
  constexpr std::size_t kPattern = NV * 16;
  // One row: two sets of accumulators (even and odd groups); two rows: one set each.
  __m512 a[NV], b[NV];
  for (int v = 0; v < NV; ++v) a[v] = b[v] = _mm512_setzero_ps();
  const float* table = m.table.data();
  for (int w = 0, group = 0; w < m.words; ++w) {
    const int end = std::min(m.groups, group + kGroupsPerWord);
    if constexpr (R == 2) {
      std::uint64_t bits0 = words[0][w], bits1 = words[1][w];
      for (; group < end; ++group) {
        const float* t = table + group * kGroupStride;
        const float* t0 = t + (bits0 & (kGroupPatterns - 1)) * kPattern;
        const float* t1 = t + (bits1 & (kGroupPatterns - 1)) * kPattern;
        bits0 >>= kGroupBits;
        bits1 >>= kGroupBits;
        for (int v = 0; v < NV; ++v) {
          a[v] = _mm512_add_ps(a[v], _mm512_loadu_ps(t0 + 16 * v));
          b[v] = _mm512_add_ps(b[v], _mm512_loadu_ps(t1 + 16 * v));
        }
      }
    } else {
      std::uint64_t bits = words[0][w];
      for (; group + 1 < end; group += 2) {
        const float* t0 = table + group * kGroupStride + (bits & (kGroupPatterns - 1)) * kPattern;
        bits >>= kGroupBits;
        const float* t1 =
            table + (group + 1) * kGroupStride + (bits & (kGroupPatterns - 1)) * kPattern;
        bits >>= kGroupBits;
        for (int v = 0; v < NV; ++v) {
          a[v] = _mm512_add_ps(a[v], _mm512_loadu_ps(t0 + 16 * v));
          b[v] = _mm512_add_ps(b[v], _mm512_loadu_ps(t1 + 16 * v));
        }
      }
      if (group < end) {
        const float* t0 = table + group * kGroupStride + (bits & (kGroupPatterns - 1)) * kPattern;
        for (int v = 0; v < NV; ++v) a[v] = _mm512_add_ps(a[v], _mm512_loadu_ps(t0 + 16 * v));
        ++group;
      }
    }
  }
  if constexpr (R == 2) {
    finishRowAvx512<NV>(m, words[0], gRow[0], a, z[0], beta, y[0], s[0], q[0]);
    finishRowAvx512<NV>(m, words[1], gRow[1], b, z[1], beta, y[1], s[1], q[1]);
  } else {
    for (int v = 0; v < NV; ++v) a[v] = _mm512_add_ps(a[v], b[v]);
    finishRowAvx512<NV>(m, words[0], gRow[0], a, z[0], beta, y[0], s[0], q[0]);
  }
}

}  // namespace
}  // namespace motionlab

#endif  // __AVX512F__
