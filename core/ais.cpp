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

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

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
    const Lanes result = rotl(s0_ + s3_, 23) + s0_;
    const Lanes t = s1_ << 17;
    s2_ ^= s0_;
    s3_ ^= s1_;
    s1_ ^= s2_;
    s0_ ^= s3_;
    s2_ ^= t;
    s3_ = rotl(s3_, 45);
    std::memcpy(out, &result, sizeof result);
  }
  // n uniform 32-bit integers (both halves of every 64-bit output).
  void fillUint32(std::uint32_t* out, std::size_t n) {
    alignas(64) std::uint64_t r[kLanes];
    std::size_t i = 0;
    for (; i + 2 * kLanes <= n; i += 2 * kLanes) {
      next(r);
      for (int l = 0; l < kLanes; ++l) {
        out[i + l] = static_cast<std::uint32_t>(r[l]);
        out[i + kLanes + l] = static_cast<std::uint32_t>(r[l] >> 32);
      }
    }
    if (i < n) {
      next(r);
      for (int l = 0; i < n; ++l, ++i)
        out[i] = static_cast<std::uint32_t>(l < kLanes ? r[l] : r[l - kLanes] >> 32);
    }
  }
  // n exact N(0, 1) values: Marsaglia's polar method on batches of candidate pairs, with the
  // logarithms and square roots vectorised over the batch.
  void fillNormal(double* out, Eigen::Index n) {
    constexpr int kBatch = 256;  // candidate pairs per batch (a multiple of kLanes)
    alignas(64) std::uint64_t r[kLanes];
    Eigen::Array<double, kBatch, 1> u, w, s, f;
    double accepted[2 * kBatch + 2];
    Eigen::Index i = 0;
    while (i < n) {
      for (int b = 0; b < kBatch; b += kLanes) {
        next(r);
        for (int l = 0; l < kLanes; ++l) u(b + l) = toSigned(r[l]);
        next(r);
        for (int l = 0; l < kLanes; ++l) w(b + l) = toSigned(r[l]);
      }
      s = u.square() + w.square();
      f = (-2.0 * s.log() / s).sqrt();
      // Branch-free compaction of the accepted pairs (0 < s < 1, about 79%).
      int m = 0;
      for (int b = 0; b < kBatch; ++b) {
        accepted[m] = u(b) * f(b);
        accepted[m + 1] = w(b) * f(b);
        m += (s(b) < 1.0 && s(b) > 0.0) ? 2 : 0;
      }
      const Eigen::Index take = std::min<Eigen::Index>(m, n - i);
      std::memcpy(out + i, accepted, static_cast<std::size_t>(take) * sizeof(double));
      i += take;
    }
  }

 private:
  using Lanes = std::uint64_t __attribute__((vector_size(8 * kLanes)));
  static Lanes rotl(Lanes x, int k) { return (x << k) | (x >> (64 - k)); }
  // Uniform on [-1, 1) with 53 random bits.
  static double toSigned(std::uint64_t x) {
    return static_cast<double>(static_cast<std::int64_t>(x) >> 11) * 0x1.0p-52;
  }
  Lanes s0_, s1_, s2_, s3_;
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
  const int K = static_cast<int>(betas.size()) - 1;
  const int chains = options.chains;
  // ~512 chain rows per block keeps the matrix products efficient; the block layout depends
  // only on the chain count, so results do not depend on the thread count.
  const int framesPerBlock = std::max(1, 512 / chains);
  const int blocks = (frames + framesPerBlock - 1) / framesPerBlock;
  Eigen::MatrixXd logWeights(frames, chains);

  const RowMatrix Wr = W;  // row-major operands for the row-major chain matrices

  auto work = [&](int block, std::atomic<long long>& ticks, const std::atomic<bool>& cancel) {
    const int f0 = block * framesPerBlock;
    const int nf = std::min(framesPerBlock, frames - f0);
    const int rows = nf * chains;  // row = local frame * chains + chain
    BulkRng rng(options.seed, static_cast<std::uint64_t>(f0) + 1);
    RowMatrix vb(rows, D), hb(rows, H);
    for (int f = 0; f < nf; ++f) {
      vb.middleRows(f * chains, chains).rowwise() = visibleBias.row(f0 + f);
      hb.middleRows(f * chains, chains).rowwise() = hiddenBias.row(f0 + f);
    }
    // g = c* + W^T b*: the hidden marginal's linear term is h.g.
    RowMatrix g = hb;
    g.noalias() += vb * Wr;
    RowMatrix h(rows, H), e(rows, H), wh(rows, D), v(rows, D);
    std::vector<std::uint32_t> bits(static_cast<std::size_t>(rows) * H);
    // beta = 0: the hidden units are independent fair coins.
    rng.fillUint32(bits.data(), bits.size());
    for (std::size_t i = 0; i < bits.size(); ++i) h.data()[i] = static_cast<double>(bits[i] & 1U);
    Eigen::VectorXd logw = Eigen::VectorXd::Zero(rows);
    for (int k = 1; k <= K; ++k) {
      const double bk = betas[static_cast<std::size_t>(k)],
                   bprev = betas[static_cast<std::size_t>(k - 1)];
      wh.noalias() = h * Wr.transpose();
      logw += (bk - bprev) * h.cwiseProduct(g).rowwise().sum() +
              (0.5 * (bk * bk - bprev * bprev)) * wh.rowwise().squaredNorm();
      if (k < K) {
        // Gibbs step of p_beta(v, h) ∝ exp(-0.5||v - b*||^2 + beta (c*.h + v.W h)):
        // v ~ N(b* + beta W h, I), then h ~ sigmoid(beta (c* + W^T v)).
        rng.fillNormal(v.data(), v.size());
        v += vb + bk * wh;
        e.noalias() = v * Wr;
        e = (-bk * (e + hb).array()).exp().matrix();
        // h_j = 1 iff u_j < sigmoid(x_j) = 1 / (1 + e_j), u_j uniform from 32 random bits.
        rng.fillUint32(bits.data(), bits.size());
        const double* ep = e.data();
        double* hp = h.data();
        const std::uint32_t* up = bits.data();
        for (std::size_t i = 0; i < bits.size(); ++i) {
          const double uniform = (static_cast<double>(up[i]) + 0.5) * 0x1.0p-32;
          hp[i] = uniform * (1.0 + ep[i]) < 1.0 ? 1.0 : 0.0;
        }
      }
      if (k % kTickEvery == 0) {
        ticks += static_cast<long long>(kTickEvery) * nf;
        if (cancel.load()) return;
      }
    }
    for (int f = 0; f < nf; ++f)
      logWeights.row(f0 + f) = logw.segment(f * chains, chains).transpose();
  };
  AisBatchEstimate result;
  if (!runBlocks(blocks, resolveThreads(options.threads), static_cast<long long>(K) * frames,
                 observer, "AIS (Gaussian RBM, " + std::to_string(frames) + " frames)", work)) {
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
