#pragma once
// The VarDTC bound (vardtc.h) for data with many more columns than rows (raw-pixel video:
// D = 10^5..10^6, N = 10^2): the data enter only through the N x N Gram matrix Y Y^T, formed
// once, so one bound + gradient costs O(N^2 M + N M^2 + M^3) whatever D is. The identities:
//   Psi1^T Y (Psi1^T Y)^T = Psi1^T (Y Y^T) Psi1 = G (M x M)
//   ||c||^2 = beta^2 tr(Sigma^-1 G),  E E^T = Sigma^-1 G Sigma^-1,
//   dF/dPsi1 = beta^2 Y E^T = beta^2 (Y Y^T) Psi1 Sigma^-1,
// with Sigma = Kuu + beta Psi2 and E = Sigma^-1 Psi1^T Y as in vardtc.cpp. The M x D posterior
// alpha (prediction) is formed separately, once: varDtcPosterior(..., Y, beta).
#include <Eigen/Core>

#include "core/gp/vardtc.h"

namespace motionlab {

// Y Y^T and the number of columns D of Y: all the bound needs of the data.
struct DataGram {
  Eigen::MatrixXd yyT;  // N x N
  Eigen::Index columns = 0;
};
// One pass over Y (rows are frames); the result is symmetrised.
DataGram dataGram(const Eigen::Ref<const Eigen::MatrixXd>& Y);

// The same values and gradients as varDtcBound(psi0, Psi1, Psi2, Kuu, Y, beta) (to rounding),
// except that `alpha` stays empty. Throws as varDtcBound does.
VarDtcGradients varDtcBoundFromGram(double psi0, const Eigen::MatrixXd& Psi1,
                                    const Eigen::MatrixXd& Psi2, const Eigen::MatrixXd& Kuu,
                                    const DataGram& gram, double beta);

}  // namespace motionlab
