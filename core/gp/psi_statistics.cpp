// Psi statistics of the Bayesian GP-LVM / VGPDS bound (see psi_statistics.h).
#include "core/gp/psi_statistics.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/numerics/parallel.h"

namespace motionlab {

namespace {

enum class Kind { Rbf, Linear, Bias, White };

struct Component {
  Kind kind;
  const Kernel* kernel;
  int offset;  // into the flat values vector of the root kernel
};

bool flatten(const Kernel& kernel, int offset, std::vector<Component>& out, std::string* reason) {
  if (const auto* sum = dynamic_cast<const SumKernel*>(&kernel)) {
    for (int i = 0; i < sum->numComponents(); ++i) {
      if (!flatten(sum->component(i), offset + sum->paramOffset(i), out, reason)) return false;
    }
    return true;
  }
  if (dynamic_cast<const RbfArdKernel*>(&kernel)) {
    out.push_back({Kind::Rbf, &kernel, offset});
  } else if (dynamic_cast<const LinearArdKernel*>(&kernel)) {
    out.push_back({Kind::Linear, &kernel, offset});
  } else if (dynamic_cast<const BiasKernel*>(&kernel)) {
    out.push_back({Kind::Bias, &kernel, offset});
  } else if (dynamic_cast<const WhiteKernel*>(&kernel)) {
    out.push_back({Kind::White, &kernel, offset});
  } else {
    if (reason) {
      *reason =
          "psi statistics are implemented for rbf, linear, bias, white and their sums, not '" +
          kernel.name() + "'";
    }
    return false;
  }
  return true;
}

bool components(const Kernel& kernel, std::vector<Component>& out, std::string* reason) {
  out.clear();
  return flatten(kernel, 0, out, reason);
}

std::vector<Component> checkedComponents(const Kernel& kernel, const Eigen::MatrixXd& mu,
                                         const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z) {
  std::vector<Component> out;
  std::string reason;
  if (!components(kernel, out, &reason)) throw std::invalid_argument(reason);
  const Eigen::Index Q = kernel.inputDim();
  if (mu.cols() != Q || S.cols() != Q || Z.cols() != Q || S.rows() != mu.rows()) {
    throw std::invalid_argument("psi statistics: mu and S must be N x Q and Z M x Q with Q = " +
                                std::to_string(Q));
  }
  if (!mu.allFinite() || !Z.allFinite() || !S.allFinite() || (S.array() < 0.0).any()) {
    throw std::invalid_argument("psi statistics: mu, Z must be finite and S finite, >= 0");
  }
  return out;
}

// ------------------------------------------------------------------ RBF

// Centred copies: the RBF statistics are translation invariant; shifting by the mean of Z keeps
// the expanded exponents of Psi2 free of cancellation for inputs far from the origin.
struct Centred {
  Eigen::MatrixXd mu, Z;
};

Centred centre(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& Z) {
  const Eigen::RowVectorXd shift = Z.colwise().mean();
  return {mu.rowwise() - shift, Z.rowwise() - shift};
}

// Psi1_nm = sf2 prod_q (1 + a_q S_nq)^-1/2 exp(-0.5 a_q (mu_nq - z_mq)^2 / (1 + a_q S_nq)).
Eigen::MatrixXd rbfPsi1(const RbfArdKernel& k, const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S,
                        const Eigen::MatrixXd& Z) {
  const Eigen::Index N = mu.rows(), M = Z.rows(), Q = mu.cols();
  const Eigen::VectorXd a = k.alpha();
  Eigen::ArrayXXd invD(N, Q);
  Eigen::ArrayXd base = Eigen::ArrayXd::Constant(N, std::log(k.variance()));
  for (Eigen::Index q = 0; q < Q; ++q) {
    const Eigen::ArrayXd D = 1.0 + a(q) * S.col(q).array();
    invD.col(q) = D.inverse();
    base -= 0.5 * D.log();
  }
  Eigen::MatrixXd P1(N, M);
  for (Eigen::Index m = 0; m < M; ++m) {
    Eigen::ArrayXd e = base;
    for (Eigen::Index q = 0; q < Q; ++q) {
      e -= (0.5 * a(q)) * (mu.col(q).array() - Z(m, q)).square() * invD.col(q);
    }
    P1.col(m) = e.exp().matrix();
  }
  return P1;
}

// Accumulates the gradient of sum(G o Psi1) into dMu, dS, dZ, dValues (rbf segment), where
// G = G1 + 1 r^T (+ extra, when given). P1 (Psi1 of this rbf) is overwritten by G o Psi1.
void rbfPsi1Gradient(const RbfArdKernel& k, const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S,
                     const Eigen::MatrixXd& Z, Eigen::MatrixXd& P1, const Eigen::MatrixXd& G1,
                     const Eigen::RowVectorXd& r, const Eigen::MatrixXd* extra,
                     Eigen::MatrixXd& dMu, Eigen::MatrixXd& dS, Eigen::MatrixXd& dZ,
                     Eigen::Ref<Eigen::VectorXd> dValues) {
  const Eigen::Index N = mu.rows(), M = Z.rows(), Q = mu.cols();
  const Eigen::VectorXd a = k.alpha();
  if (extra) {
    P1.array() *= (G1.array().rowwise() + r.array()) + extra->array();
  } else {
    P1.array() *= G1.array().rowwise() + r.array();
  }
  const Eigen::MatrixXd& W = P1;
  dValues(0) += W.sum() / k.variance();
  const Eigen::ArrayXd wsum = W.rowwise().sum();
  Eigen::ArrayXd gMu(N), gSq(N);
  for (Eigen::Index q = 0; q < Q; ++q) {
    const Eigen::ArrayXd invD = (1.0 + a(q) * S.col(q).array()).inverse();
    const Eigen::ArrayXd muq = mu.col(q).array();
    gMu.setZero();
    gSq.setZero();  // sum_m W r^2, r = (mu - z) / D
    for (Eigen::Index m = 0; m < M; ++m) {
      const double z = Z(m, q);
      dZ(m, q) += a(q) * (W.col(m).array() * (muq - z) * invD).sum();
      gMu += W.col(m).array() * (muq - z);
      gSq += W.col(m).array() * (muq - z).square();
    }
    gMu *= invD;
    gSq *= invD.square();
    // dPsi1/dmu = -Psi1 a r; dPsi1/dS = Psi1 (-0.5 a / D + 0.5 a^2 r^2);
    // dPsi1/da = Psi1 (-0.5 S / D - 0.5 r^2).
    dMu.col(q).array() -= a(q) * gMu;
    dS.col(q).array() += -0.5 * a(q) * invD * wsum + 0.5 * a(q) * a(q) * gSq;
    dValues(1 + q) += (-0.5 * S.col(q).array() * invD * wsum - 0.5 * gSq).sum();
  }
}

// The pairs (m, m') a Psi2 pass sums over: for one kernel the unordered pairs m <= m' (its
// Psi2 is symmetric); for the cross term of two kernels every ordered pair (the first kernel
// at z_m, the second at z_m').
struct PairTable {
  std::vector<Eigen::Index> first, second;
};

PairTable pairs(Eigen::Index M, bool ordered) {
  PairTable t;
  const auto count = static_cast<size_t>(ordered ? M * M : M * (M + 1) / 2);
  t.first.reserve(count);
  t.second.reserve(count);
  for (Eigen::Index m2 = 0; m2 < M; ++m2) {
    for (Eigen::Index m = 0; m < (ordered ? M : m2 + 1); ++m) {
      t.first.push_back(m);
      t.second.push_back(m2);
    }
  }
  return t;
}

// Tile of the Psi2 pass: kBlock points x kPairTile pairs (a 128 KB exponent block). Measured
// at N = 2613, M = 100, Q = 9 (forward + gradients): 64 x 256 ~ 76 ms, 128 x 512 ~ 79 ms,
// 32 points x all 5050 pairs ~ 101 ms (repacking the whole pair table for every block).
constexpr Eigen::Index kBlock = 64;
constexpr Eigen::Index kPairTile = 256;
// Point chunks of the Psi2 pass, run in parallel (core/numerics/parallel.h).
constexpr Eigen::Index kPsi2Chunks = 4;

// The kernels of one Psi2 pass: E[k1(x, z_m) k2(x, z_m')] under q(x_n). For one kernel
// (k1 == k2) that is its own Psi2; for two, the cross term of their sum, added to Psi2 as
// C + C^T. offset1 / offset2: where each kernel's values sit in the flat dValues.
struct RbfPair {
  const RbfArdKernel& k1;
  const RbfArdKernel& k2;
  int offset1, offset2;
  bool cross() const { return &k1 != &k2; }
};

// One pass over blocks of points. Per dimension, with a = alpha1, b = alpha2, c = a + b, the
// tilted centre m_pq = (a z_mq + b z_m'q) / c, e_nq = 1 + c S_nq and g_nq = c / e_nq,
//   log E_n(p) = log sf1 + log sf2 - 0.5 sum_q (a b / c) (z_mq - z_m'q)^2      [pair constant]
//                - 0.5 sum_q log e_nq - 0.5 sum_q g_nq mu_nq^2                 [point constant]
//                + sum_q m_pq (g_nq mu_nq) + sum_q m_pq^2 (-g_nq / 2)          [affine in m, m^2]
// = Phi(p, :) . B(:, n) with Phi = [m, m^2, 1, const_p], B = [g mu; -g/2; const_n; 1], so the
// exponents of a block are one matrix product followed by one vectorised exp. (For one
// kernel m is the midpoint zbar and the pair constant -0.25 a dz^2.)
// forward: psi2 (M x M) = sum_n E_n (one kernel) or C + C^T (cross). With G2 given,
// accumulates the gradient of sum(G2 o that) into dMu, dS, dZ, dValues.
void rbfPsi2Pass(const RbfPair& kernels, const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S,
                 const Eigen::MatrixXd& Z, Eigen::MatrixXd* psi2, const Eigen::MatrixXd* G2,
                 Eigen::MatrixXd* dMu, Eigen::MatrixXd* dS, Eigen::MatrixXd* dZ,
                 Eigen::VectorXd* dValues) {
  const Eigen::Index N = mu.rows(), M = Z.rows(), Q = mu.cols();
  const bool cross = kernels.cross();
  const Eigen::VectorXd a = kernels.k1.alpha(), b = kernels.k2.alpha();
  const Eigen::VectorXd c = a + b;
  const double sf1 = kernels.k1.variance(), sf2 = kernels.k2.variance();
  const PairTable pt = pairs(M, cross);
  const Eigen::Index P = static_cast<Eigen::Index>(pt.first.size());
  const Eigen::Index width = 2 * Q + 2;

  Eigen::MatrixXd Phi(P, width);
  for (Eigen::Index p = 0; p < P; ++p) {
    const Eigen::Index m = pt.first[static_cast<size_t>(p)], m2 = pt.second[static_cast<size_t>(p)];
    double constant = std::log(sf1) + std::log(sf2);
    for (Eigen::Index q = 0; q < Q; ++q) {
      const double centre =
          cross ? (a(q) * Z(m, q) + b(q) * Z(m2, q)) / c(q) : 0.5 * (Z(m, q) + Z(m2, q));
      const double dz = Z(m, q) - Z(m2, q);
      Phi(p, q) = centre;
      Phi(p, Q + q) = centre * centre;
      constant -= 0.5 * a(q) * b(q) / c(q) * dz * dz;
    }
    Phi(p, 2 * Q) = 1.0;
    Phi(p, 2 * Q + 1) = constant;
  }

  const bool gradient = G2 != nullptr;
  const bool forward = !gradient;  // one or the other per pass
  if (forward && psi2 == nullptr) throw std::logic_error("rbfPsi2Pass: nothing to compute");
  Eigen::VectorXd w;  // dL/dE(p)
  if (gradient) {
    w.resize(P);
    for (Eigen::Index p = 0; p < P; ++p) {
      const Eigen::Index m = pt.first[static_cast<size_t>(p)],
                         m2 = pt.second[static_cast<size_t>(p)];
      w(p) = m == m2 && !cross ? (*G2)(m, m) : (*G2)(m, m2) + (*G2)(m2, m);
    }
  }

  // The points are split into a fixed number of chunks (whatever the thread count, so the
  // sums are the same bits on every machine); each chunk accumulates its own pair sums.
  const Eigen::Index blocks = (N + kBlock - 1) / kBlock;
  const int chunks = static_cast<int>(std::min<Eigen::Index>(kPsi2Chunks, blocks));
  // Kept between calls (per calling thread): fresh ~1 MB buffers on every evaluation cost
  // page faults, which are dear on this project's VMs (~3% of the pass, measured with perf).
  struct ChunkSums {
    Eigen::VectorXd acc;                 // forward: sum_n E_n(p)
    Eigen::MatrixXd V;                   // gradient: sum_n A [g mu, g, 1], A = w o E_n
    Eigen::VectorXd gShape;              // gradient: point terms of d/dc (c = a + b)
    Eigen::MatrixXd B, E, gBlock, U, C;  // work space of one block
  };
  thread_local std::vector<ChunkSums> cache;
  if (cache.size() < static_cast<std::size_t>(chunks))
    cache.resize(static_cast<std::size_t>(chunks));
  // A reference, not the name: inside the workers `cache` would be their own thread's copy.
  std::vector<ChunkSums>& sums = cache;
  auto processChunk = [&](int chunk) {
    ChunkSums& out = sums[static_cast<std::size_t>(chunk)];
    out.acc.setZero(forward ? P : 0);
    out.V.setZero(gradient ? P : 0, 2 * Q + 1);
    out.gShape.setZero(Q);
    Eigen::VectorXd& acc = out.acc;
    Eigen::MatrixXd& V = out.V;
    Eigen::VectorXd& gShape = out.gShape;
    const Eigen::Index pTile = std::min(kPairTile, P);
    Eigen::MatrixXd& B = out.B;
    Eigen::MatrixXd& E = out.E;
    Eigen::MatrixXd& gBlock = out.gBlock;
    Eigen::MatrixXd& U = out.U;
    Eigen::MatrixXd& C = out.C;
    B.resize(width, kBlock);
    E.resize(pTile, kBlock);
    gBlock.resize(kBlock, Q);
    U.resize(kBlock, 2 * Q + 1);
    C.resize(kBlock, 2 * Q + 1);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(kBlock);
    const Eigen::Index firstBlock = blocks * chunk / chunks,
                       endBlock = blocks * (chunk + 1) / chunks;
    for (Eigen::Index n0 = firstBlock * kBlock; n0 < std::min(N, endBlock * kBlock); n0 += kBlock) {
      const Eigen::Index nb = std::min(kBlock, N - n0);
      for (Eigen::Index j = 0; j < nb; ++j) {
        const Eigen::Index n = n0 + j;
        double pointConst = 0.0;
        for (Eigen::Index q = 0; q < Q; ++q) {
          const double e = 1.0 + c(q) * S(n, q);
          const double g = c(q) / e;
          gBlock(j, q) = g;
          B(q, j) = g * mu(n, q);
          B(Q + q, j) = -0.5 * g;
          pointConst -= 0.5 * (std::log(e) + g * mu(n, q) * mu(n, q));
        }
        B(2 * Q, j) = pointConst;
        B(2 * Q + 1, j) = 1.0;
      }
      auto Bb = B.leftCols(nb);
      auto Ub = U.topRows(nb);
      auto Cb = C.topRows(nb);
      if (gradient) {
        Ub.setZero();
        for (Eigen::Index q = 0; q < Q; ++q) {
          Cb.col(q) = gBlock.col(q).head(nb).cwiseProduct(mu.col(q).segment(n0, nb));
          Cb.col(Q + q) = gBlock.col(q).head(nb);
        }
        Cb.col(2 * Q).setOnes();
      }
      // Tiles of pairs keep the exponent block (pTile x nb) in cache.
      for (Eigen::Index p0 = 0; p0 < P; p0 += pTile) {
        const Eigen::Index pb = std::min(pTile, P - p0);
        auto Eb = E.topLeftCorner(pb, nb);
        const auto PhiTile = Phi.middleRows(p0, pb);
        Eb.noalias() = PhiTile * Bb;
        if (forward) {
          Eb.array() = Eb.array().exp();
          acc.segment(p0, pb).noalias() += Eb * ones.head(nb);
          continue;
        }
        // A = w o E_n, column by column (a colwise-replicated product would not vectorise exp).
        const auto wTile = w.segment(p0, pb).array();
        for (Eigen::Index j = 0; j < nb; ++j) Eb.col(j).array() = Eb.col(j).array().exp() * wTile;
        Ub.noalias() += Eb.transpose() * PhiTile.leftCols(2 * Q + 1);  // sum_p A [m, m^2, 1]
        V.middleRows(p0, pb).noalias() += Eb * Cb;
      }
      if (!gradient) continue;

      for (Eigen::Index j = 0; j < nb; ++j) {
        const Eigen::Index n = n0 + j;
        const double cs = Ub(j, 2 * Q);
        for (Eigen::Index q = 0; q < Q; ++q) {
          const double g = gBlock(j, q), m1 = mu(n, q), inverseE = g / c(q);
          const double u1 = Ub(j, q), u2 = Ub(j, Q + q);
          const double quad = m1 * m1 * cs - 2.0 * m1 * u1 + u2;  // sum_p A (mu - m)^2
          (*dMu)(n, q) += -g * (m1 * cs - u1);
          (*dS)(n, q) += -0.5 * g * cs + 0.5 * g * g * quad;
          gShape(q) += -0.5 * S(n, q) * inverseE * cs - 0.5 * inverseE * inverseE * quad;
        }
      }
    }
  };
  parallelFor(chunks, processChunk);
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(forward ? P : 0);
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(gradient ? P : 0, 2 * Q + 1);
  Eigen::VectorXd gShape = Eigen::VectorXd::Zero(Q);
  for (int chunk = 0; chunk < chunks; ++chunk) {
    const ChunkSums& sum = sums[static_cast<std::size_t>(chunk)];
    if (forward) acc += sum.acc;
    if (gradient) V += sum.V;
    gShape += sum.gShape;
  }

  if (forward) {
    psi2->setZero(M, M);
    for (Eigen::Index p = 0; p < P; ++p) {
      const Eigen::Index m = pt.first[static_cast<size_t>(p)],
                         m2 = pt.second[static_cast<size_t>(p)];
      if (cross) {
        (*psi2)(m, m2) += acc(p);
        (*psi2)(m2, m) += acc(p);
      } else {
        (*psi2)(m, m2) = acc(p);
        (*psi2)(m2, m) = acc(p);
      }
    }
  }
  if (!gradient) return;

  // Pair terms. dL/dm_pq = sum_n A g (mu - m) = V_q - m V_{Q+q}; m moves with z_m (a / c),
  // z_m' (b / c), a ((z_m - m) / c) and b ((z_m' - m) / c); the pair constant with z and with
  // a, b (d(ab/c)/da = (b/c)^2).
  Eigen::VectorXd gA = gShape, gB = gShape;
  for (Eigen::Index p = 0; p < P; ++p) {
    const Eigen::Index m = pt.first[static_cast<size_t>(p)], m2 = pt.second[static_cast<size_t>(p)];
    const double rowSum = V(p, 2 * Q);
    for (Eigen::Index q = 0; q < Q; ++q) {
      const double centre = Phi(p, q);
      const double dz = Z(m, q) - Z(m2, q);
      const double R = V(p, q) - centre * V(p, Q + q);
      const double T = -a(q) * b(q) / c(q) * dz * rowSum;
      (*dZ)(m, q) += R * a(q) / c(q) + T;
      (*dZ)(m2, q) += R * b(q) / c(q) - T;
      const double ra = b(q) / c(q), rb = a(q) / c(q);
      gA(q) += R * (Z(m, q) - centre) / c(q) - 0.5 * ra * ra * dz * dz * rowSum;
      gB(q) += R * (Z(m2, q) - centre) / c(q) - 0.5 * rb * rb * dz * dz * rowSum;
    }
  }
  const double total = V.col(2 * Q).sum();
  (*dValues)(kernels.offset1) += total / sf1;
  (*dValues)(kernels.offset2) += total / sf2;
  dValues->segment(kernels.offset1 + 1, Q) += gA;
  dValues->segment(kernels.offset2 + 1, Q) += gB;
}

// ------------------------------------------------------------------ linear

// Psi2 = Z A (mu^T mu + diag(sum_n S_n)) A Z^T.
Eigen::MatrixXd linearSecondMoment(const Eigen::MatrixXd& mu, const Eigen::MatrixXd& S) {
  Eigen::MatrixXd C = mu.transpose() * mu;
  C.diagonal() += S.colwise().sum().transpose();
  return C;
}

// ------------------------------------------------------------------ RBF x linear

// t_nmq = (mu_nq + a_q S_nq z_mq) / (1 + a_q S_nq): the mean of x_q under q(x_n) tilted by
// k_rbf(x, z_m). T_mq = sum_n Psi1rbf_nm t_nmq; C = T A_lin Z^T; cross Psi2 = C + C^T.
Eigen::MatrixXd rbfLinearT(const RbfArdKernel& rbf, const Eigen::MatrixXd& mu,
                           const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z,
                           const Eigen::MatrixXd& P1) {
  const Eigen::Index M = Z.rows(), Q = mu.cols();
  const Eigen::VectorXd a = rbf.alpha();
  Eigen::MatrixXd T(M, Q);
  for (Eigen::Index q = 0; q < Q; ++q) {
    const Eigen::ArrayXd aS = a(q) * S.col(q).array();
    const Eigen::ArrayXd invD = (1.0 + aS).inverse();
    for (Eigen::Index m = 0; m < M; ++m) {
      T(m, q) = (P1.col(m).array() * (mu.col(q).array() + aS * Z(m, q)) * invD).sum();
    }
  }
  return T;
}

void checkGradientShapes(Eigen::Index N, Eigen::Index M, const Eigen::MatrixXd& dPsi1,
                         const Eigen::MatrixXd& dPsi2) {
  if (dPsi1.rows() != N || dPsi1.cols() != M || dPsi2.rows() != M || dPsi2.cols() != M) {
    throw std::invalid_argument("psi gradients: dL/dPsi1 must be N x M and dL/dPsi2 M x M");
  }
}

}  // namespace

bool psiStatisticsSupported(const Kernel& kernel, std::string* reason) {
  std::vector<Component> out;
  return components(kernel, out, reason);
}

PsiStatistics computePsiStatistics(const Kernel& kernel, const Eigen::MatrixXd& mu,
                                   const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z,
                                   const PsiOptions& options) {
  const std::vector<Component> parts = checkedComponents(kernel, mu, S, Z);
  const Eigen::Index N = mu.rows(), M = Z.rows();
  const double n = static_cast<double>(N);
  PsiStatistics out;
  out.psi1 = Eigen::MatrixXd::Zero(N, M);
  out.psi2 = Eigen::MatrixXd::Zero(M, M);
  std::vector<Eigen::MatrixXd> rbfPsi1Parts(parts.size());  // kept for the rbf x linear term
  const bool hasLinear = std::any_of(parts.begin(), parts.end(),
                                     [](const Component& c) { return c.kind == Kind::Linear; });
  std::vector<Eigen::VectorXd> colSums(parts.size());  // column sums of each Psi1
  const Centred cen = centre(mu, Z);

  for (size_t i = 0; i < parts.size(); ++i) {
    const Component& c = parts[i];
    switch (c.kind) {
      case Kind::Rbf: {
        const auto& k = static_cast<const RbfArdKernel&>(*c.kernel);
        out.psi0 += n * k.variance();
        Eigen::MatrixXd p1 = rbfPsi1(k, cen.mu, S, cen.Z);
        colSums[i] = p1.colwise().sum().transpose();
        out.psi1 += p1;
        if (hasLinear) rbfPsi1Parts[i] = std::move(p1);
        Eigen::MatrixXd p2;
        rbfPsi2Pass(RbfPair{k, k, c.offset, c.offset}, cen.mu, S, cen.Z, &p2, nullptr, nullptr,
                    nullptr, nullptr, nullptr);
        out.psi2 += p2;
        break;
      }
      case Kind::Linear: {
        const auto& k = static_cast<const LinearArdKernel&>(*c.kernel);
        const Eigen::VectorXd a = k.variances();
        out.psi0 +=
            ((mu.array().square() + S.array()).colwise().sum().transpose() * a.array()).sum();
        const Eigen::MatrixXd Zs = Z * a.asDiagonal();
        out.psi1.noalias() += mu * Zs.transpose();
        colSums[i] = Zs * mu.colwise().sum().transpose();
        out.psi2.noalias() += Zs * linearSecondMoment(mu, S) * Zs.transpose();
        break;
      }
      case Kind::Bias: {
        const double sb2 = static_cast<const BiasKernel&>(*c.kernel).variance();
        out.psi0 += n * sb2;
        out.psi1.array() += sb2;
        colSums[i] = Eigen::VectorXd::Constant(M, n * sb2);
        out.psi2.array() += n * sb2 * sb2;
        break;
      }
      case Kind::White: {
        if (options.whiteInPsi0)
          out.psi0 += n * static_cast<const WhiteKernel&>(*c.kernel).variance();
        colSums[i] = Eigen::VectorXd::Zero(M);
        break;
      }
    }
  }

  for (size_t i = 0; i < parts.size(); ++i) {
    for (size_t j = i + 1; j < parts.size(); ++j) {
      if (parts[i].kind == Kind::White || parts[j].kind == Kind::White) continue;
      size_t bi = i, oj = j;
      if (parts[j].kind == Kind::Bias && parts[i].kind != Kind::Bias) std::swap(bi, oj);
      if (parts[bi].kind == Kind::Bias) {
        // <sb2 k_other(x, z_m')> summed over n: sb2 (s 1^T + 1 s^T), s = colsum(Psi1_other).
        const double sb2 = static_cast<const BiasKernel&>(*parts[bi].kernel).variance();
        out.psi2.colwise() += sb2 * colSums[oj];
        out.psi2.rowwise() += sb2 * colSums[oj].transpose();
        continue;
      }
      if (parts[i].kind == Kind::Rbf && parts[j].kind == Kind::Rbf) {
        Eigen::MatrixXd cross;
        rbfPsi2Pass(RbfPair{static_cast<const RbfArdKernel&>(*parts[i].kernel),
                            static_cast<const RbfArdKernel&>(*parts[j].kernel), parts[i].offset,
                            parts[j].offset},
                    cen.mu, S, cen.Z, &cross, nullptr, nullptr, nullptr, nullptr, nullptr);
        out.psi2 += cross;
        continue;
      }
      if (parts[i].kind == Kind::Linear && parts[j].kind == Kind::Linear) {
        // E[(x A_i z_m)(x A_j z_m')] = Zs_i C Zs_j^T, plus its transpose.
        const Eigen::MatrixXd Zi =
            Z * static_cast<const LinearArdKernel&>(*parts[i].kernel).variances().asDiagonal();
        const Eigen::MatrixXd Zj =
            Z * static_cast<const LinearArdKernel&>(*parts[j].kernel).variances().asDiagonal();
        const Eigen::MatrixXd cross = Zi * linearSecondMoment(mu, S) * Zj.transpose();
        out.psi2 += cross + cross.transpose();
        continue;
      }
      // RBF x linear.
      const size_t ir = parts[i].kind == Kind::Rbf ? i : j;
      const size_t il = ir == i ? j : i;
      const auto& rbf = static_cast<const RbfArdKernel&>(*parts[ir].kernel);
      const auto& lin = static_cast<const LinearArdKernel&>(*parts[il].kernel);
      const Eigen::MatrixXd T = rbfLinearT(rbf, mu, S, Z, rbfPsi1Parts[ir]);
      const Eigen::MatrixXd C = T * lin.variances().asDiagonal() * Z.transpose();
      out.psi2 += C + C.transpose();
    }
  }
  // Exactly symmetric (the GEMM and the cross terms are symmetric only up to rounding).
  out.psi2 = (0.5 * (out.psi2 + out.psi2.transpose())).eval();
  return out;
}

PsiGradients computePsiGradients(const Kernel& kernel, const Eigen::MatrixXd& mu,
                                 const Eigen::MatrixXd& S, const Eigen::MatrixXd& Z, double dPsi0,
                                 const Eigen::MatrixXd& dPsi1, const Eigen::MatrixXd& dPsi2,
                                 const PsiOptions& options) {
  const std::vector<Component> parts = checkedComponents(kernel, mu, S, Z);
  const Eigen::Index N = mu.rows(), M = Z.rows(), Q = mu.cols();
  checkGradientShapes(N, M, dPsi1, dPsi2);
  const double n = static_cast<double>(N);
  const Centred cen = centre(mu, Z);

  PsiGradients g;
  g.dMu = Eigen::MatrixXd::Zero(N, Q);
  g.dS = Eigen::MatrixXd::Zero(N, Q);
  g.dZ = Eigen::MatrixXd::Zero(M, Q);
  g.dValues = Eigen::VectorXd::Zero(kernel.numParams());

  // Psi1 of the rbf component (the only one materialised), column sums of every Psi1, and the
  // effective dL/dPsi1 of each component: dPsi1 + 1 r_i^T (+ a full extra for the rbf x linear
  // term), the bias cross terms adding only constant columns.
  std::vector<Eigen::MatrixXd> rbfP1(parts.size());
  std::vector<Eigen::VectorXd> colSums(parts.size());
  std::vector<Eigen::RowVectorXd> rowAdd(parts.size(), Eigen::RowVectorXd::Zero(M));
  std::vector<Eigen::MatrixXd> rbfExtra(parts.size());  // rbf x linear terms of dL/dPsi1
  for (size_t i = 0; i < parts.size(); ++i) {
    const Component& c = parts[i];
    switch (c.kind) {
      case Kind::Rbf:
        rbfP1[i] = rbfPsi1(static_cast<const RbfArdKernel&>(*c.kernel), cen.mu, S, cen.Z);
        colSums[i] = rbfP1[i].colwise().sum().transpose();
        break;
      case Kind::Linear:
        colSums[i] = Z * static_cast<const LinearArdKernel&>(*c.kernel).variances().asDiagonal() *
                     mu.colwise().sum().transpose();
        break;
      case Kind::Bias:
        colSums[i] =
            Eigen::VectorXd::Constant(M, n * static_cast<const BiasKernel&>(*c.kernel).variance());
        break;
      case Kind::White:
        colSums[i] = Eigen::VectorXd::Zero(M);
        break;
    }
  }

  const Eigen::MatrixXd H = dPsi2 + dPsi2.transpose();
  const Eigen::VectorXd h = H.rowwise().sum();

  // Cross terms first: they add to the components' effective dL/dPsi1.
  for (size_t i = 0; i < parts.size(); ++i) {
    for (size_t j = i + 1; j < parts.size(); ++j) {
      if (parts[i].kind == Kind::White || parts[j].kind == Kind::White) continue;
      size_t bi = i, oj = j;
      if (parts[j].kind == Kind::Bias && parts[i].kind != Kind::Bias) std::swap(bi, oj);
      if (parts[bi].kind == Kind::Bias) {
        // L = sb2 s^T (G + G^T) 1, s = colsum(Psi1_other).
        const double sb2 = static_cast<const BiasKernel&>(*parts[bi].kernel).variance();
        g.dValues(parts[bi].offset) += colSums[oj].dot(h);
        rowAdd[oj] += sb2 * h.transpose();
        continue;
      }
      if (parts[i].kind == Kind::Rbf && parts[j].kind == Kind::Rbf) {
        rbfPsi2Pass(RbfPair{static_cast<const RbfArdKernel&>(*parts[i].kernel),
                            static_cast<const RbfArdKernel&>(*parts[j].kernel), parts[i].offset,
                            parts[j].offset},
                    cen.mu, S, cen.Z, nullptr, &dPsi2, &g.dMu, &g.dS, &g.dZ, &g.dValues);
        continue;
      }
      if (parts[i].kind == Kind::Linear && parts[j].kind == Kind::Linear) {
        // L = sum H o (Zs_i C Zs_j^T), H = G + G^T, C = mu^T mu + diag(sum_n S_n).
        const Eigen::VectorXd ai =
            static_cast<const LinearArdKernel&>(*parts[i].kernel).variances();
        const Eigen::VectorXd aj =
            static_cast<const LinearArdKernel&>(*parts[j].kernel).variances();
        const Eigen::MatrixXd Zi = Z * ai.asDiagonal(), Zj = Z * aj.asDiagonal();
        const Eigen::MatrixXd C = linearSecondMoment(mu, S);
        const Eigen::MatrixXd dC = Zi.transpose() * H * Zj;
        g.dMu.noalias() += mu * (dC + dC.transpose());
        g.dS.rowwise() += dC.diagonal().transpose();
        const Eigen::MatrixXd dZi = H * Zj * C, dZj = H * Zi * C;
        g.dZ.noalias() += dZi * ai.asDiagonal() + dZj * aj.asDiagonal();
        g.dValues.segment(parts[i].offset, Q) +=
            (Z.array() * dZi.array()).colwise().sum().transpose().matrix();
        g.dValues.segment(parts[j].offset, Q) +=
            (Z.array() * dZj.array()).colwise().sum().transpose().matrix();
        continue;
      }
      const size_t ir = parts[i].kind == Kind::Rbf ? i : j;
      const size_t il = ir == i ? j : i;
      const auto& rbf = static_cast<const RbfArdKernel&>(*parts[ir].kernel);
      const auto& lin = static_cast<const LinearArdKernel&>(*parts[il].kernel);
      const Eigen::VectorXd ar = rbf.alpha();
      const Eigen::VectorXd al = lin.variances();
      const Eigen::MatrixXd& P1 = rbfP1[ir];
      const Eigen::MatrixXd T = rbfLinearT(rbf, mu, S, Z, P1);
      // L = sum H o (T A Z^T).
      const Eigen::MatrixXd HZ = H * Z;
      const Eigen::MatrixXd dT = HZ * al.asDiagonal();
      g.dValues.segment(parts[il].offset, Q) +=
          (T.array() * HZ.array()).colwise().sum().transpose().matrix();
      g.dZ.noalias() += H.transpose() * T * al.asDiagonal();
      // T_mq = sum_n Psi1_nm t_nmq.
      Eigen::MatrixXd& extra = rbfExtra[ir];
      if (extra.size() == 0) extra = Eigen::MatrixXd::Zero(N, M);
      for (Eigen::Index q = 0; q < Q; ++q) {
        const Eigen::ArrayXd Sq = S.col(q).array();
        const Eigen::ArrayXd invD = (1.0 + ar(q) * Sq).inverse();
        Eigen::ArrayXd gMu = Eigen::ArrayXd::Zero(N), gS = Eigen::ArrayXd::Zero(N);
        double gAlpha = 0.0;
        for (Eigen::Index m = 0; m < M; ++m) {
          const Eigen::ArrayXd t = (mu.col(q).array() + ar(q) * Sq * Z(m, q)) * invD;
          extra.col(m).array() += dT(m, q) * t;
          const Eigen::ArrayXd wt = dT(m, q) * P1.col(m).array();  // dL/dt_nmq
          const Eigen::ArrayXd zmu = (Z(m, q) - mu.col(q).array()) * invD * invD;
          gMu += wt * invD;
          g.dZ(m, q) += (wt * ar(q) * Sq * invD).sum();
          gS += wt * ar(q) * zmu;
          gAlpha += (wt * Sq * zmu).sum();
        }
        g.dMu.col(q).array() += gMu;
        g.dS.col(q).array() += gS;
        g.dValues(parts[ir].offset + 1 + q) += gAlpha;
      }
    }
  }

  for (size_t i = 0; i < parts.size(); ++i) {
    const Component& c = parts[i];
    switch (c.kind) {
      case Kind::Rbf: {
        const auto& k = static_cast<const RbfArdKernel&>(*c.kernel);
        g.dValues(c.offset) += n * dPsi0;
        rbfPsi1Gradient(k, cen.mu, S, cen.Z, rbfP1[i], dPsi1, rowAdd[i],
                        rbfExtra[i].size() ? &rbfExtra[i] : nullptr, g.dMu, g.dS, g.dZ,
                        g.dValues.segment(c.offset, 1 + Q));
        rbfPsi2Pass(RbfPair{k, k, c.offset, c.offset}, cen.mu, S, cen.Z, nullptr, &dPsi2, &g.dMu,
                    &g.dS, &g.dZ, &g.dValues);
        break;
      }
      case Kind::Linear: {
        const Eigen::VectorXd a = static_cast<const LinearArdKernel&>(*c.kernel).variances();
        auto dA = g.dValues.segment(c.offset, Q);
        // psi0 = sum_nq a_q (mu_nq^2 + S_nq)
        g.dMu.noalias() += 2.0 * dPsi0 * mu * a.asDiagonal();
        g.dS.rowwise() += dPsi0 * a.transpose();
        dA += dPsi0 * (mu.array().square() + S.array()).colwise().sum().transpose().matrix();
        // Psi1 = mu A Z^T with dL/dPsi1 = G1 + 1 r^T
        const Eigen::RowVectorXd& r = rowAdd[i];
        Eigen::MatrixXd G1Z = dPsi1 * Z;
        G1Z.rowwise() += r * Z;
        g.dMu.noalias() += G1Z * a.asDiagonal();
        Eigen::MatrixXd G1tMu = dPsi1.transpose() * mu;
        G1tMu.noalias() += r.transpose() * mu.colwise().sum();
        g.dZ.noalias() += G1tMu * a.asDiagonal();
        dA += (mu.array() * G1Z.array()).colwise().sum().transpose().matrix();
        // Psi2 = Zs C Zs^T, Zs = Z A, C = mu^T mu + diag(sum S)
        const Eigen::MatrixXd Zs = Z * a.asDiagonal();
        const Eigen::MatrixXd C = linearSecondMoment(mu, S);
        const Eigen::MatrixXd dC = Zs.transpose() * dPsi2 * Zs;
        g.dMu.noalias() += mu * (dC + dC.transpose());
        g.dS.rowwise() += dC.diagonal().transpose();
        const Eigen::MatrixXd dZs = H * Zs * C;
        g.dZ.noalias() += dZs * a.asDiagonal();
        dA += (Z.array() * dZs.array()).colwise().sum().transpose().matrix();
        break;
      }
      case Kind::Bias: {
        const double sb2 = static_cast<const BiasKernel&>(*c.kernel).variance();
        g.dValues(c.offset) +=
            n * dPsi0 + dPsi1.sum() + n * rowAdd[i].sum() + 2.0 * n * sb2 * dPsi2.sum();
        break;
      }
      case Kind::White: {
        if (options.whiteInPsi0) g.dValues(c.offset) += n * dPsi0;
        break;
      }
    }
  }
  g.dTheta = kernel.valuesGradientToParams(g.dValues);
  return g;
}

}  // namespace motionlab
