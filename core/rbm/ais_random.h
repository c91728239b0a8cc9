#pragma once
// The random number generators of AIS (ais.cpp; internal, include it only from there): a
// scalar xoshiro256++ stream (FastRng) for the binary RBM and BulkRng, eight streams stepped
// together with exact N(0, 1) values by Marsaglia's polar method, its AVX-512 path beside the
// portable one (GCC/Clang vector extensions).
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace motionlab {
// Internal linkage, as when these lived in ais.cpp (the one file that includes them): the
// compiler then inlines the row kernels into the block loop exactly as it did there.
namespace {  // NOLINT(google-build-namespaces)

std::uint64_t splitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// xoshiro256++: AIS draws ~10^10 numbers for a full CRBM run, so the generator's speed
// matters (std::mt19937_64 + std::normal_distribution would dominate the run time).
class FastRng {
 public:
  FastRng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t x = seed ^ (stream * 0xd1b54a32d192ed03ULL);
    for (auto& s : s_) s = splitMix64(x);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  void fillUniform(Eigen::MatrixXd& m) {
    double* p = m.data();
    for (Eigen::Index i = 0; i < m.size(); ++i) p[i] = uniform();
  }
  // Marsaglia's polar method: exact N(0, 1), two values per accepted pair.
  void fillNormal(Eigen::MatrixXd& m) {
    double* p = m.data();
    const Eigen::Index n = m.size();
    Eigen::Index i = 0;
    while (i < n) {
      double u, v, s;
      do {
        u = 2.0 * uniform() - 1.0;
        v = 2.0 * uniform() - 1.0;
        s = u * u + v * v;
      } while (s >= 1.0 || s == 0.0);
      const double f = std::sqrt(-2.0 * std::log(s) / s);
      p[i++] = u * f;
      if (i < n) p[i++] = v * f;
    }
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

// Eight independent xoshiro256++ streams stepped together, so the compiler turns one step
// into a few SIMD instructions: AIS on a CRBM needs ~10^10 random numbers, and a scalar
// generator (let alone std::mt19937_64 + std::normal_distribution) would dominate.
class BulkRng {
 public:
  static constexpr int kLanes = 8;
  BulkRng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t x = seed ^ (stream * 0xd1b54a32d192ed03ULL);
    for (Lanes* s : {&s0_, &s1_, &s2_, &s3_})
      for (int lane = 0; lane < kLanes; ++lane) (*s)[lane] = splitMix64(x);
  }
  // out[0..8): one value per lane (GCC/Clang vector extensions: one SIMD step for all lanes).
  void next(std::uint64_t* out) {
    Lanes result;
    step(result);
    std::memcpy(out, &result, sizeof result);
  }
  // n uniform 32-bit integers (the sixteen 32-bit halves of each step, in memory order).
  void fillUint32(std::uint32_t* out, std::size_t n) {
    constexpr std::size_t kPerStep = 2 * kLanes;
    std::size_t i = 0;
    for (; i + kPerStep <= n; i += kPerStep) {
      Lanes r;
      step(r);
      std::memcpy(out + i, &r, sizeof r);
    }
    if (i < n) {
      Lanes r;
      step(r);
      std::memcpy(out + i, &r, (n - i) * sizeof(std::uint32_t));
    }
  }
#if defined(__AVX512F__)
  // The generator's state as values, so that a kernel can keep it in registers (members
  // reached through `this` are reloaded around every store the compiler cannot rule out as
  // aliasing them).
  struct State {
    __m512i s0, s1, s2, s3;
  };
  State state() const {
    State st;
    std::memcpy(&st.s0, &s0_, sizeof st.s0);
    std::memcpy(&st.s1, &s1_, sizeof st.s1);
    std::memcpy(&st.s2, &s2_, sizeof st.s2);
    std::memcpy(&st.s3, &s3_, sizeof st.s3);
    return st;
  }
  void setState(const State& st) {
    std::memcpy(&s0_, &st.s0, sizeof st.s0);
    std::memcpy(&s1_, &st.s1, sizeof st.s1);
    std::memcpy(&s2_, &st.s2, sizeof st.s2);
    std::memcpy(&s3_, &st.s3, sizeof st.s3);
  }
  // One step of all eight lanes (the same sequence as step()): sixteen 32-bit integers.
  static __m512i step512(State& st) {
    const __m512i result =
        _mm512_add_epi64(_mm512_rol_epi64(_mm512_add_epi64(st.s0, st.s3), 23), st.s0);
    const __m512i t = _mm512_slli_epi64(st.s1, 17);
    st.s2 = _mm512_xor_si512(st.s2, st.s0);
    st.s3 = _mm512_xor_si512(st.s3, st.s1);
    st.s1 = _mm512_xor_si512(st.s1, st.s2);
    st.s0 = _mm512_xor_si512(st.s0, st.s3);
    st.s2 = _mm512_xor_si512(st.s2, t);
    st.s3 = _mm512_rol_epi64(st.s3, 45);
    return result;
  }
#endif
  // n exact N(0, 1) values: Marsaglia's polar method on batches of candidate pairs, with the
  // logarithms and square roots vectorised over the batch. Accepted values left over from a
  // batch are handed out first by the next call.
  template <typename Scalar>
  void fillNormal(Scalar* out, Eigen::Index n) {
    Pending<Scalar>& pending = pendingOf(Scalar{});
    Eigen::Index i = 0;
    while (i < n) {
      if (pending.next == pending.count) {
        pending.count = polarBatch(pending.values);
        pending.next = 0;
      }
      const Eigen::Index take = std::min<Eigen::Index>(pending.count - pending.next, n - i);
      std::memcpy(out + i, pending.values + pending.next,
                  static_cast<std::size_t>(take) * sizeof(Scalar));
      pending.next += static_cast<int>(take);
      i += take;
    }
  }

 private:
  using Lanes = std::uint64_t __attribute__((vector_size(8 * kLanes)));
  // One step of all eight lanes (out-parameter: vectors of this width are not passed by value,
  // whose ABI differs between builds with and without AVX-512).
  void step(Lanes& result) {
    const Lanes sum = s0_ + s3_;
    result = ((sum << 23) | (sum >> 41)) + s0_;
    const Lanes t = s1_ << 17;
    s2_ ^= s0_;
    s3_ ^= s1_;
    s1_ ^= s2_;
    s0_ ^= s3_;
    s2_ ^= t;
    s3_ = (s3_ << 45) | (s3_ >> 19);
  }
  // Uniform on [-1, 1) with 53 (double) or 24 (float) random bits.
  static double toSigned(std::uint64_t x) {
    return static_cast<double>(static_cast<std::int64_t>(x) >> 11) * 0x1.0p-52;
  }
  static float toSigned(std::uint32_t x) {
    return static_cast<float>(static_cast<std::int32_t>(x) >> 8) * 0x1.0p-23f;
  }

  static constexpr int kBatch = 256;  // candidate pairs per polar batch (a multiple of kLanes)
  template <typename Scalar>
  struct Pending {
    Scalar values[2 * kBatch + 16];  // room for a full register past the last accepted value
    int next = 0, count = 0;
  };
  Pending<double>& pendingOf(double) { return pendingDouble_; }
  Pending<float>& pendingOf(float) { return pendingFloat_; }

  // One batch of candidate pairs; writes the accepted values (0 < s < 1, about 79%) to out
  // and returns their number. Double: one 64-bit output per uniform; float: one 32-bit half.
  int polarBatch(double* out) {
    alignas(64) std::uint64_t r[kLanes];
    Eigen::Array<double, kBatch, 1> u, w, s, f;
    for (int b = 0; b < kBatch; b += kLanes) {
      next(r);
      for (int l = 0; l < kLanes; ++l) u(b + l) = toSigned(r[l]);
      next(r);
      for (int l = 0; l < kLanes; ++l) w(b + l) = toSigned(r[l]);
    }
    s = u.square() + w.square();
    f = (-2.0 * s.log() / s).sqrt();
    return compact(u, w, s, f, out);
  }
  int polarBatch(float* out) {
#if defined(__AVX512F__)
    // 16 candidate pairs per iteration: u from one step's sixteen 32-bit halves, w from the
    // next's; the accepted values are compressed in registers (compress-to-memory is slow on
    // some cores), u's then w's.
    const __m512 scale = _mm512_set1_ps(0x1.0p-23f), one = _mm512_set1_ps(1.0f),
                 zero = _mm512_setzero_ps(), minusTwo = _mm512_set1_ps(-2.0f);
    const __m512 half = _mm512_set1_ps(0.5f), threeHalves = _mm512_set1_ps(1.5f);
    State st = state();
    int m = 0;
    for (int b = 0; b < kBatch; b += 16) {
      const __m512i iu = step512(st), iw = step512(st);
      const __m512 u = _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_srai_epi32(iu, 8)), scale);
      const __m512 w = _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_srai_epi32(iw, 8)), scale);
      const __m512 s = _mm512_fmadd_ps(u, u, _mm512_mul_ps(w, w));
      const __mmask16 ok =
          _mm512_cmp_ps_mask(s, one, _CMP_LT_OQ) & _mm512_cmp_ps_mask(s, zero, _CMP_GT_OQ);
      // f = sqrt(t / s) with t = -2 log s, as t / sqrt(t s): a 14-bit reciprocal square root
      // and one Newton step (float accuracy) instead of a division and a square root.
      const __m512 t =
          _mm512_mul_ps(minusTwo, Eigen::internal::plog<Eigen::internal::Packet16f>(s));
      const __m512 ts = _mm512_mul_ps(t, s);
      __m512 r = _mm512_rsqrt14_ps(ts);
      r = _mm512_mul_ps(
          r, _mm512_fnmadd_ps(_mm512_mul_ps(half, ts), _mm512_mul_ps(r, r), threeHalves));
      const __m512 f = _mm512_mul_ps(t, r);
      const int n = __builtin_popcount(static_cast<unsigned>(ok));
      _mm512_storeu_ps(out + m, _mm512_maskz_compress_ps(ok, _mm512_mul_ps(u, f)));
      _mm512_storeu_ps(out + m + n, _mm512_maskz_compress_ps(ok, _mm512_mul_ps(w, f)));
      m += 2 * n;
    }
    setState(st);
    return m;
#else
    alignas(64) std::uint64_t r[kLanes];
    Eigen::Array<float, kBatch, 1> u, w, s, f;
    for (int b = 0; b < kBatch; b += kLanes) {
      next(r);
      for (int l = 0; l < kLanes; ++l) {
        u(b + l) = toSigned(static_cast<std::uint32_t>(r[l]));
        w(b + l) = toSigned(static_cast<std::uint32_t>(r[l] >> 32));
      }
    }
    s = u.square() + w.square();
    f = (-2.0f * s.log() / s).sqrt();
    return compact(u, w, s, f, out);
#endif
  }
  // Branch-free compaction of the accepted pairs.
  template <typename Array, typename Scalar>
  static int compact(const Array& u, const Array& w, const Array& s, const Array& f, Scalar* out) {
    int m = 0;
    for (int b = 0; b < kBatch; ++b) {
      out[m] = u(b) * f(b);
      out[m + 1] = w(b) * f(b);
      m += (s(b) < Scalar(1) && s(b) > Scalar(0)) ? 2 : 0;
    }
    return m;
  }

  Lanes s0_, s1_, s2_, s3_;
  Pending<double> pendingDouble_;
  Pending<float> pendingFloat_;
};

}  // namespace
}  // namespace motionlab
