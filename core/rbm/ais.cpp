// Annealed importance sampling (Neal 2001; Salakhutdinov & Murray 2008) for the partition
// functions of the RBM family: the binary RBM against a base-rate RBM, the Gaussian RBM with the
// hidden units' marginal in closed form, and a CRBM's held-out log-likelihood frame by frame.
// The random generators are in ais_random.h, the Gaussian path's row kernels in
// ais_row_kernels.h (portable) and ais_row_kernels_avx512.h.
#include "core/rbm/ais.h"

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

#include "core/numerics/progress.h"
#include "core/rbm/ais_random.h"
#include "core/rbm/ais_row_kernels.h"
#include "core/rbm/ais_row_kernels_avx512.h"
#include "core/rbm/crbm.h"
#include "core/rbm/rbm.h"

namespace motionlab {

namespace {

constexpr double kLog2 = 0.69314718055994530942;
constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
