#include "core/ais.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <type_traits>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "core/crbm.h"
#include "core/progress.h"
#include "core/rbm.h"

namespace motionlab {

namespace {

constexpr double kLog2 = 0.69314718055994530942;
constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

template <typename Derived>
void sigmoidInPlace(Eigen::MatrixBase<Derived>& x) {
  x.array() = (1.0 + (-x.array()).exp()).inverse();
}

void bernoulli(const Eigen::MatrixXd& p, Eigen::MatrixXd& uniform, Eigen::MatrixXd& out,
               FastRng& rng) {
  rng.fillUniform(uniform);
  out = (uniform.array() < p.array()).cast<double>().matrix();
}

// Runs work(block, tick, cancel) for blocks 0..blocks-1 on worker threads; the calling thread
// reports progress (ticks done / totalTicks) and forwards cancellation. Returns false if
// cancelled.
template <typename Work>
bool runBlocks(int blocks, int threads, long long totalTicks, ProgressObserver* observer,
               const std::string& what, Work work) {
  std::atomic<int> nextBlock{0};
  std::atomic<long long> ticks{0};
  std::atomic<bool> cancel{false};
  std::atomic<int> running{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto worker = [&]() {
    try {
      for (int block = nextBlock++; block < blocks && !cancel.load(); block = nextBlock++)
        work(block, ticks, cancel);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failureMutex);
      if (!failure) failure = std::current_exception();
      cancel.store(true);
    }
    --running;
  };
  const int count = std::max(1, std::min(blocks, threads));
  running.store(count);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(count));
  for (int t = 0; t < count; ++t) pool.emplace_back(worker);
  bool userCancelled = false;
  if (observer != nullptr) {
    while (running.load() > 0) {
      if (observer->cancelRequested()) {
        userCancelled = true;
        cancel.store(true);
      }
      observer->progress(
          static_cast<double>(ticks.load()) / static_cast<double>(std::max(1LL, totalTicks)), what);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
  if (observer != nullptr && !userCancelled) observer->progress(1.0, what + " done");
  return !userCancelled;
}

int resolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware == 0 ? 1 : static_cast<int>(hardware);
}

AisEstimate cancelledEstimate() {
  AisEstimate e;
  e.logZ = e.logZLow = e.logZHigh = e.logZBase = kNaN;
  e.cancelled = true;
  return e;
}

// Ticks are reported every this many temperatures (also the cancellation latency).
constexpr int kTickEvery = 128;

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

void AisOptions::validate() const {
  if (chains < 1)
    throw std::invalid_argument("AIS chains must be >= 1, got " + std::to_string(chains));
  if (threads < 0)
    throw std::invalid_argument("AIS threads must be >= 0, got " + std::to_string(threads));
  if (!betas.empty()) {
    if (betas.size() < 2)
      throw std::invalid_argument("AIS schedule needs at least 2 temperatures, got " +
                                  std::to_string(betas.size()));
    if (betas.front() != 0.0 || betas.back() != 1.0) {
      std::ostringstream out;
      out << "AIS schedule must run from 0 to 1, got " << betas.front() << " .. " << betas.back();
      throw std::invalid_argument(out.str());
    }
    for (std::size_t i = 1; i < betas.size(); ++i) {
      if (!(betas[i] >= betas[i - 1])) {
        std::ostringstream out;
        out << "AIS schedule must be non-decreasing, got " << betas[i - 1] << " then " << betas[i]
            << " at index " << i;
        throw std::invalid_argument(out.str());
      }
    }
  }
}

std::vector<double> defaultAisSchedule() {
  std::vector<double> betas;
  betas.reserve(14501);
  // Multiples of the step (no accumulated rounding).
  for (int i = 0; i < 500; ++i) betas.push_back(i * 1e-3);
  for (int i = 0; i < 4000; ++i) betas.push_back(0.5 + i * 1e-4);
  for (int i = 0; i < 10000; ++i) betas.push_back(0.9 + i * 1e-5);
  betas.push_back(1.0);
  return betas;
}

std::vector<double> aisSchedule(int transitions) {
  if (transitions < 3)
    throw std::invalid_argument("AIS schedule needs at least 3 transitions, got " +
                                std::to_string(transitions));
  const int n1 = std::max(1, static_cast<int>(std::lround(transitions * 500.0 / 14500.0)));
  const int n2 = std::max(1, static_cast<int>(std::lround(transitions * 4000.0 / 14500.0)));
  const int n3 = std::max(1, transitions - n1 - n2);
  std::vector<double> betas;
  betas.reserve(static_cast<std::size_t>(n1 + n2 + n3 + 1));
  for (int i = 0; i < n1; ++i) betas.push_back(0.5 * i / n1);
  for (int i = 0; i < n2; ++i) betas.push_back(0.5 + 0.4 * i / n2);
  for (int i = 0; i < n3; ++i) betas.push_back(0.9 + 0.1 * i / n3);
  betas.push_back(1.0);
  return betas;
}

AisEstimate aisEstimateFromWeights(double logZBase, const Eigen::VectorXd& logWeights) {
  if (logWeights.size() < 1) throw std::invalid_argument("AIS estimate needs at least one chain");
  AisEstimate e;
  e.logZBase = logZBase;
  e.logWeights = logWeights;
  const double m = logWeights.maxCoeff();
  const Eigen::ArrayXd w = (logWeights.array() - m).exp();
  const double n = static_cast<double>(w.size());
  const double mean = w.mean();
  const double sd = w.size() > 1 ? std::sqrt((w - mean).square().sum() / (n - 1.0)) : 0.0;
  const double se = sd / std::sqrt(n);
  e.logZ = logZBase + m + std::log(mean);
  e.logZHigh = logZBase + m + std::log(mean + 3.0 * se);
  e.logZLow = mean - 3.0 * se > 0.0 ? logZBase + m + std::log(mean - 3.0 * se)
                                    : -std::numeric_limits<double>::infinity();
  return e;
}

AisEstimate combineAisRuns(const AisEstimate& a, const AisEstimate& b) {
  if (a.cancelled || b.cancelled) throw std::invalid_argument("cannot combine a cancelled AIS run");
  if (std::abs(a.logZBase - b.logZBase) > 1e-9 * std::max(1.0, std::abs(a.logZBase)))
    throw std::invalid_argument("AIS runs have different base models (log Z_A " +
                                std::to_string(a.logZBase) + " vs " + std::to_string(b.logZBase) +
                                ")");
  Eigen::VectorXd w(a.logWeights.size() + b.logWeights.size());
  w << a.logWeights, b.logWeights;
  return aisEstimateFromWeights(a.logZBase, w);
}

AisBatchEstimate combineAisRuns(const AisBatchEstimate& a, const AisBatchEstimate& b) {
  if (a.frames.size() != b.frames.size())
    throw std::invalid_argument("AIS batch runs cover different frame counts (" +
                                std::to_string(a.frames.size()) + " vs " +
                                std::to_string(b.frames.size()) + ")");
  AisBatchEstimate out;
  for (std::size_t f = 0; f < a.frames.size(); ++f)
    out.frames.push_back(combineAisRuns(a.frames[f], b.frames[f]));
  return out;
}

Eigen::VectorXd baseRateVisibleBias(const Eigen::MatrixXd& data, double smoothing) {
  if (data.rows() < 1 || data.cols() < 1) throw std::invalid_argument("base-rate data are empty");
  if (!(smoothing > 0.0) || !std::isfinite(smoothing))
    throw std::invalid_argument("base-rate smoothing must be > 0, got " +
                                std::to_string(smoothing));
  if (!data.allFinite() || data.minCoeff() < 0.0 || data.maxCoeff() > 1.0)
    throw std::invalid_argument("base-rate data must be finite and lie in [0, 1]");
  const Eigen::ArrayXd p =
      (data.colwise().mean().transpose().array() + smoothing) / (1.0 + 2.0 * smoothing);
  return (p / (1.0 - p)).log().matrix();
}

AisEstimate aisBinaryRbm(const Rbm& rbm, const Eigen::VectorXd& baseVisibleBias,
                         const AisOptions& options, ProgressObserver* observer) {
  rbm.validate();
  options.validate();
  if (rbm.visible != VisibleUnits::Binary)
    throw std::invalid_argument("aisBinaryRbm needs a binary RBM");
  if (baseVisibleBias.size() != rbm.visibleCount() || !baseVisibleBias.allFinite())
    throw std::invalid_argument("base visible bias must have " +
                                std::to_string(rbm.visibleCount()) + " finite entries, got " +
                                std::to_string(baseVisibleBias.size()));
  const std::vector<double> betas = options.betas.empty() ? defaultAisSchedule() : options.betas;
  const int K = static_cast<int>(betas.size()) - 1;
  const int D = rbm.visibleCount(), H = rbm.hiddenCount();
  // Chains split into blocks, each with its own stream: results independent of the thread count.
  constexpr int kChainsPerBlock = 256;
  const int blocks = (options.chains + kChainsPerBlock - 1) / kChainsPerBlock;
  Eigen::VectorXd logWeights = Eigen::VectorXd::Zero(options.chains);
  const Eigen::VectorXd db = rbm.b - baseVisibleBias;

  auto work = [&](int block, std::atomic<long long>& ticks, const std::atomic<bool>& cancel) {
    const int first = block * kChainsPerBlock;
    const int n = std::min(kChainsPerBlock, options.chains - first);
    FastRng rng(options.seed, static_cast<std::uint64_t>(block) + 1);
    Eigen::MatrixXd v(n, D), pv(n, D), uv(n, D), x(n, H), ph(n, H), h(n, H), uh(n, H);
    Eigen::VectorXd logw = Eigen::VectorXd::Zero(n);
    pv.rowwise() = baseVisibleBias.transpose();
    sigmoidInPlace(pv);
    bernoulli(pv, uv, v, rng);
    for (int k = 1; k <= K; ++k) {
      const double bk = betas[static_cast<std::size_t>(k)],
                   bprev = betas[static_cast<std::size_t>(k - 1)];
      x.noalias() = v * rbm.W;
      x.rowwise() += rbm.c.transpose();
      // log p*_k(v) - log p*_{k-1}(v), p*_beta(v) = exp((1-beta) bA.v + beta b.v) prod_j (1 +
      // e^{beta x_j})
      ph.array() = (bk * x.array()).max(0.0) + (-(bk * x.array()).abs()).exp().log1p() -
                   (bprev * x.array()).max(0.0) - (-(bprev * x.array()).abs()).exp().log1p();
      logw.noalias() += (bk - bprev) * (v * db);
      logw += ph.rowwise().sum();
      if (k < K) {
        ph = bk * x;
        sigmoidInPlace(ph);
        bernoulli(ph, uh, h, rng);
        pv.noalias() = h * rbm.W.transpose();
        pv = bk * (pv.rowwise() + rbm.b.transpose());
        pv.rowwise() += (1.0 - bk) * baseVisibleBias.transpose();
        sigmoidInPlace(pv);
        bernoulli(pv, uv, v, rng);
      }
      if (k % kTickEvery == 0) {
        ticks += kTickEvery;
        if (cancel.load()) return;
      }
    }
    logWeights.segment(first, n) = logw;  // disjoint segments: no lock needed
  };
  if (!runBlocks(blocks, resolveThreads(options.threads), static_cast<long long>(K) * blocks,
                 observer, "AIS (binary RBM)", work))
    return cancelledEstimate();
  const double logZBase = H * kLog2 + softplus(baseVisibleBias).sum();
  return aisEstimateFromWeights(logZBase, logWeights);
}

namespace {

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

#if defined(__AVX512F__)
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
#endif

// ---- one block of frames through the schedule ----------------------------------------------

// nf frames x chains rows; arithmetic in Scalar, log weights in double. State per chain: the
// bits of h, s = h.g, q = ||W h||^2, and y = beta W h + noise for the next product.
template <typename Scalar>
class GaussianAisBlock {
 public:
  explicit GaussianAisBlock(const GaussianAisModel<Scalar>& m) : m_(m) {}

  void run(int block, Eigen::MatrixXd& logWeights, std::atomic<long long>& ticks,
           const std::atomic<bool>& cancel) {
    const std::vector<double>& betas = *m_.betas;
    const int K = static_cast<int>(betas.size()) - 1;
    const int D = m_.D, H = m_.H, chains = m_.chains;
    const int f0 = block * m_.framesPerBlock;
    const int nf = std::min(m_.framesPerBlock, static_cast<int>(m_.g.rows()) - f0);
    const int rows = nf * chains;  // row = local frame * chains + chain
    BulkRng rng(m_.seed, static_cast<std::uint64_t>(f0) + 1);
    gS_ = m_.g.middleRows(f0, nf).template cast<Scalar>();
    gTable_.assign(static_cast<std::size_t>(nf) * m_.groups * kGroupPatterns, 0.0);
    for (int f = 0; f < nf; ++f)
      for (int group = 0; group < m_.groups; ++group)
        for (int c = 0; c < kGroupPatterns; ++c) {
          double sum = 0.0;
          for (int i = 0; i < kGroupBits; ++i)
            if (((c >> i) & 1) != 0 && group * kGroupBits + i < H)
              sum += m_.g(f0 + f, group * kGroupBits + i);
          gTable_[(static_cast<std::size_t>(f) * m_.groups + group) * kGroupPatterns + c] = sum;
        }
    const int Hp = (H + 15) / 16 * 16;
    gD_ = RowMatrixOf<double>::Zero(nf, Hp);
    gD_.leftCols(H) = m_.g.middleRows(f0, nf);
    stride_ = m_.words + 1;
    hbits_.assign(static_cast<std::size_t>(rows) * stride_, 0);
    x_.resize(rows, H);
    y_.resize(rows, m_.Dp);
    s_.resize(rows);
    q_.resize(rows);
    bits_.resize(static_cast<std::size_t>(kTileRows) * std::max(H, 2 * m_.words));
    normals_.resize(static_cast<std::size_t>(kTileRows) * D + kPad);
    scratch_.resize(static_cast<std::size_t>(std::max(H, m_.Dp)));
    Eigen::VectorXd logw = Eigen::VectorXd::Zero(rows);

    // beta = 0: the hidden units are independent fair coins.
    for (int r = 0; r < rows; ++r) {
      rng.fillUint32(bits_.data(), static_cast<std::size_t>(2 * m_.words));
      std::uint64_t* w = hbits_.data() + static_cast<std::size_t>(r) * stride_;
      for (int i = 0; i < m_.words; ++i)
        w[i] = static_cast<std::uint64_t>(bits_[2 * i]) |
               (static_cast<std::uint64_t>(bits_[2 * i + 1]) << 32);
      if (H % 64 != 0) w[m_.words - 1] &= (std::uint64_t{1} << (H % 64)) - 1;
    }
    lookupPass(rng, rows, chains, K > 1 ? static_cast<Scalar>(betas[1]) : Scalar(0), K > 1);
    for (int k = 1; k <= K; ++k) {
      const double bk = betas[static_cast<std::size_t>(k)],
                   bprev = betas[static_cast<std::size_t>(k - 1)];
      logw += (bk - bprev) * s_ + (0.5 * (bk * bk - bprev * bprev)) * q_;
      if (k < K) {
        // Gibbs step of p_beta(v, h) ∝ exp(-0.5||v - b*||^2 + beta (c*.h + v.W h)):
        // v = b* + beta W h + noise, h ~ sigmoid(beta (c* + W^T v)); v itself is never formed:
        // c* + W^T v = g + W^T y with y = beta W h + noise (made by the previous lookup pass).
        const Eigen::Map<const RowMatrixOf<Scalar>, 0, Eigen::OuterStride<>> y(
            y_.data(), rows, D, Eigen::OuterStride<>(m_.Dp));
        x_.noalias() = y * m_.W;
        bernoulliPass(rng, rows, chains, static_cast<Scalar>(bk));
        const bool more = k + 1 < K;
        lookupPass(rng, rows, chains,
                   more ? static_cast<Scalar>(betas[static_cast<std::size_t>(k + 1)]) : Scalar(0),
                   more);
      }
      if (k % kTickEvery == 0) {
        ticks += static_cast<long long>(kTickEvery) * nf;
        if (cancel.load()) return;
      }
    }
    for (int f = 0; f < nf; ++f)
      logWeights.row(f0 + f) = logw.segment(f * chains, chains).transpose();
  }

 private:
  void bernoulliPass(BulkRng& rng, int rows, int chains, Scalar beta) {
    const int H = m_.H;
#if defined(__AVX512F__)
    if constexpr (std::is_same_v<Scalar, float>) {
      BulkRng::State st = rng.state();
      for (int r = 0; r < rows; ++r)
        bernoulliRowAvx512(x_.row(r).data(), gS_.row(r / chains).data(), st, H, beta,
                           hbits_.data() + static_cast<std::size_t>(r) * stride_);
      rng.setState(st);
      return;
    }
#endif
    for (int r0 = 0; r0 < rows; r0 += kTileRows) {
      const int tr = std::min(kTileRows, rows - r0);
      rng.fillUint32(bits_.data(), static_cast<std::size_t>(tr) * H);
      for (int r = r0; r < r0 + tr; ++r)
        bernoulliRowPortable(x_.row(r).data(), gS_.row(r / chains).data(),
                             bits_.data() + static_cast<std::ptrdiff_t>(r - r0) * H, H, beta,
                             hbits_.data() + static_cast<std::size_t>(r) * stride_,
                             scratch_.data());
    }
  }

  void lookupPass(BulkRng& rng, int rows, int chains, Scalar beta, bool wantY) {
    const int D = m_.D;
    for (int r0 = 0; r0 < rows; r0 += kTileRows) {
      const int tr = std::min(kTileRows, rows - r0);
      if (wantY) rng.fillNormal(normals_.data(), static_cast<Eigen::Index>(tr) * D);
#if defined(__AVX512F__)
      if constexpr (std::is_same_v<Scalar, float>) {
        if (lookupTileAvx512(r0, tr, chains, beta, wantY)) continue;
      }
#endif
      for (int r = r0; r < r0 + tr; ++r) {
        const std::uint64_t* words = hbits_.data() + static_cast<std::size_t>(r) * stride_;
        const double* gTable =
            gTable_.data() + static_cast<std::size_t>(r / chains) * m_.groups * kGroupPatterns;
        const Scalar* z = normals_.data() + static_cast<std::ptrdiff_t>(r - r0) * D;
        Scalar* y = wantY ? y_.row(r).data() : nullptr;
        switch (m_.Dp) {
          case 16:
            lookupRowPortable<16>(m_, words, gTable, z, beta, y, s_(r), q_(r), scratch_.data());
            break;
          case 32:
            lookupRowPortable<32>(m_, words, gTable, z, beta, y, s_(r), q_(r), scratch_.data());
            break;
          case 48:
            lookupRowPortable<48>(m_, words, gTable, z, beta, y, s_(r), q_(r), scratch_.data());
            break;
          case 64:
            lookupRowPortable<64>(m_, words, gTable, z, beta, y, s_(r), q_(r), scratch_.data());
            break;
          default:
            lookupRowPortable<0>(m_, words, gTable, z, beta, y, s_(r), q_(r), scratch_.data());
        }
      }
    }
  }

#if defined(__AVX512F__)
  // Rows r0 .. r0 + tr - 1 (normals_ holds their noise), two at a time; false when Dp is
  // wider than the compiled register counts.
  bool lookupTileAvx512(int r0, int tr, int chains, float beta, bool wantY) {
    switch (m_.Dp / 16) {
      case 1:
        return lookupTile<1>(r0, tr, chains, beta, wantY);
      case 2:
        return lookupTile<2>(r0, tr, chains, beta, wantY);
      case 3:
        return lookupTile<3>(r0, tr, chains, beta, wantY);
      case 4:
        return lookupTile<4>(r0, tr, chains, beta, wantY);
      case 5:
        return lookupTile<5>(r0, tr, chains, beta, wantY);
      case 6:
        return lookupTile<6>(r0, tr, chains, beta, wantY);
      case 7:
        return lookupTile<7>(r0, tr, chains, beta, wantY);
      case 8:
        return lookupTile<8>(r0, tr, chains, beta, wantY);
      default:
        return false;
    }
  }
  template <int NV>
  bool lookupTile(int r0, int tr, int chains, float beta, bool wantY) {
    const std::uint64_t* words[2];
    const double* gRow[2];
    const float* z[2];
    float* y[2];
    for (int r = r0; r < r0 + tr; r += 2) {
      const int n = std::min(2, r0 + tr - r);
      for (int i = 0; i < n; ++i) {
        words[i] = hbits_.data() + static_cast<std::size_t>(r + i) * stride_;
        gRow[i] = gD_.row((r + i) / chains).data();
        z[i] = normals_.data() + static_cast<std::ptrdiff_t>(r + i - r0) * m_.D;
        y[i] = wantY ? y_.row(r + i).data() : nullptr;
      }
      if (n == 2)
        lookupRowsAvx512<NV, 2>(m_, words, gRow, z, beta, y, &s_(r), &q_(r));
      else
        lookupRowsAvx512<NV, 1>(m_, words, gRow, z, beta, y, &s_(r), &q_(r));
    }
    return true;
  }
#endif

  const GaussianAisModel<Scalar>& m_;
  RowMatrixOf<Scalar> gS_, x_, y_;
  RowMatrixOf<double> gD_;
  std::vector<double> gTable_;
  std::vector<std::uint64_t> hbits_;
  int stride_ = 0;
  Eigen::VectorXd s_, q_;
  std::vector<std::uint32_t> bits_;
  std::vector<Scalar> normals_, scratch_;
};

template <typename Scalar>
bool runGaussianAis(const Eigen::MatrixXd& W, const Eigen::MatrixXd& g,
                    const std::vector<double>& betas, const AisOptions& options,
                    Eigen::MatrixXd& logWeights, ProgressObserver* observer) {
  GaussianAisModel<Scalar> model(W, g);
  model.betas = &betas;
  model.chains = options.chains;
  // ~512 chain rows per block keeps the matrix products efficient; the block layout depends
  // only on the chain count, so results do not depend on the thread count.
  model.framesPerBlock = std::max(1, 512 / options.chains);
  model.seed = options.seed;
  const int frames = static_cast<int>(g.rows());
  const int blocks = (frames + model.framesPerBlock - 1) / model.framesPerBlock;
  const int K = static_cast<int>(betas.size()) - 1;
  auto work = [&](int block, std::atomic<long long>& ticks, const std::atomic<bool>& cancel) {
    GaussianAisBlock<Scalar>(model).run(block, logWeights, ticks, cancel);
  };
  return runBlocks(blocks, resolveThreads(options.threads), static_cast<long long>(K) * frames,
                   observer, "AIS (Gaussian RBM, " + std::to_string(frames) + " frames)", work);
}

}  // namespace

std::string toString(AisPrecision precision) {
  return precision == AisPrecision::Single ? "single" : "double";
}

AisPrecision aisPrecisionFromString(const std::string& text) {
  if (text == "single") return AisPrecision::Single;
  if (text == "double") return AisPrecision::Double;
  throw std::invalid_argument("unknown AIS precision '" + text + "' (single or double)");
}

AisBatchEstimate aisGaussian(const Eigen::MatrixXd& W, const Eigen::MatrixXd& visibleBias,
                             const Eigen::MatrixXd& hiddenBias, const AisOptions& options,
                             ProgressObserver* observer) {
  options.validate();
  const int D = static_cast<int>(W.rows()), H = static_cast<int>(W.cols());
  const int frames = static_cast<int>(visibleBias.rows());
  if (D < 1 || H < 1) throw std::invalid_argument("AIS weight matrix is empty");
  if (frames < 1 || visibleBias.cols() != D || hiddenBias.rows() != frames ||
      hiddenBias.cols() != H)
    throw std::invalid_argument(
        "AIS biases must be frames x " + std::to_string(D) + " and frames x " + std::to_string(H) +
        ", got " + std::to_string(visibleBias.rows()) + " x " + std::to_string(visibleBias.cols()) +
        " and " + std::to_string(hiddenBias.rows()) + " x " + std::to_string(hiddenBias.cols()));
  if (!W.allFinite() || !visibleBias.allFinite() || !hiddenBias.allFinite())
    throw std::invalid_argument("AIS model parameters contain NaN or infinite values");
  const std::vector<double> betas = options.betas.empty() ? defaultAisSchedule() : options.betas;
  const Eigen::MatrixXd g = hiddenBias + visibleBias * W;
  Eigen::MatrixXd logWeights(frames, options.chains);
  AisBatchEstimate result;
  const bool done = options.precision == AisPrecision::Single
                        ? runGaussianAis<float>(W, g, betas, options, logWeights, observer)
                        : runGaussianAis<double>(W, g, betas, options, logWeights, observer);
  if (!done) {
    result.cancelled = true;
    result.frames.assign(static_cast<std::size_t>(frames), cancelledEstimate());
    return result;
  }
  const double logZBase = H * kLog2 + 0.5 * D * kLog2Pi;
  result.frames.reserve(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f)
    result.frames.push_back(aisEstimateFromWeights(logZBase, logWeights.row(f).transpose()));
  return result;
}

namespace {

template <typename Scalar>
Eigen::VectorXd normalVariates(Eigen::Index n, std::uint64_t seed) {
  BulkRng rng(seed, 1);
  std::vector<Scalar> values(static_cast<std::size_t>(n));
  rng.fillNormal(values.data(), n);
  Eigen::VectorXd out(n);
  for (Eigen::Index i = 0; i < n; ++i) out(i) = values[static_cast<std::size_t>(i)];
  return out;
}

template <typename Scalar>
Eigen::VectorXd bernoulliVariates(const Eigen::VectorXd& logits, std::uint64_t seed) {
  const int n = static_cast<int>(logits.size());
  BulkRng rng(seed, 1);
  const std::vector<Scalar> x(logits.data(), logits.data() + n), g(static_cast<std::size_t>(n));
  std::vector<std::uint64_t> words(static_cast<std::size_t>((n + 63) / 64 + 1), 0);
  bool done = false;
#if defined(__AVX512F__)
  if constexpr (std::is_same_v<Scalar, float>) {
    BulkRng::State st = rng.state();
    bernoulliRowAvx512(x.data(), g.data(), st, n, 1.0f, words.data());
    done = true;
  }
#endif
  if (!done) {
    std::vector<std::uint32_t> bits(static_cast<std::size_t>(n));
    std::vector<Scalar> scratch(static_cast<std::size_t>(n));
    rng.fillUint32(bits.data(), bits.size());
    bernoulliRowPortable(x.data(), g.data(), bits.data(), n, Scalar(1), words.data(),
                         scratch.data());
  }
  Eigen::VectorXd out(n);
  for (int j = 0; j < n; ++j)
    out(j) = static_cast<double>((words[static_cast<std::size_t>(j >> 6)] >> (j & 63)) & 1U);
  return out;
}

}  // namespace

Eigen::VectorXd aisNormalVariates(Eigen::Index n, AisPrecision precision, std::uint64_t seed) {
  if (n < 0) throw std::invalid_argument("variate count must be >= 0");
  return precision == AisPrecision::Single ? normalVariates<float>(n, seed)
                                           : normalVariates<double>(n, seed);
}

Eigen::VectorXd aisBernoulliVariates(const Eigen::VectorXd& logits, AisPrecision precision,
                                     std::uint64_t seed) {
  return precision == AisPrecision::Single ? bernoulliVariates<float>(logits, seed)
                                           : bernoulliVariates<double>(logits, seed);
}

AisEstimate aisGaussianRbm(const Rbm& rbm, const AisOptions& options, ProgressObserver* observer) {
  rbm.validate();
  if (rbm.visible != VisibleUnits::Gaussian)
    throw std::invalid_argument("aisGaussianRbm needs a Gaussian RBM");
  AisBatchEstimate batch =
      aisGaussian(rbm.W, rbm.b.transpose(), rbm.c.transpose(), options, observer);
  return batch.frames.front();
}

CrbmLogLikelihood crbmLogLikelihood(const Crbm& crbm, const std::vector<Sequence>& sequences,
                                    const AisOptions& options, ProgressObserver* observer) {
  crbm.validate();
  const CrbmFrames frames = crbmUsableFrames(crbm, sequences);
  Eigen::MatrixXd vb, hb;
  crbmDynamicBiases(crbm, frames.history, vb, hb);
  CrbmLogLikelihood result;
  result.partition = aisGaussian(crbm.W, vb, hb, options, observer);
  result.logJacobian = -crbm.normalisation.keptScale().array().log().sum();
  if (result.partition.cancelled) {
    result.cancelled = true;
    result.meanLogLikelihood = kNaN;
    return result;
  }
  const Eigen::VectorXd f = crbmFreeEnergy(crbm, frames.visible, vb, hb);
  const Eigen::Index n = f.size();
  result.logLikelihood.resize(n);
  result.low.resize(n);
  result.high.resize(n);
  for (Eigen::Index t = 0; t < n; ++t) {
    const AisEstimate& e = result.partition.frames[static_cast<std::size_t>(t)];
    result.logLikelihood(t) = -f(t) - e.logZ;
    result.low(t) = -f(t) - e.logZHigh;
    result.high(t) = -f(t) - e.logZLow;
  }
  result.meanLogLikelihood = result.logLikelihood.mean();
  return result;
}

}  // namespace motionlab
