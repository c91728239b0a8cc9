// A trained CRBM's quality beside trivial references (see crbm_quality.h).
#include "core/rbm/crbm_quality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace motionlab {

namespace {

constexpr double kLog2Pi = 1.8378770664093454836;

std::string numberText(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void requireRidge(double ridge) {
  if (!(ridge >= 0.0) || !std::isfinite(ridge))
    throw std::invalid_argument("baseline ridge must be >= 0, got " + numberText(ridge));
}

// log N(r; 0, covariance) of every row of residuals.
Eigen::VectorXd gaussianLogDensity(const Eigen::MatrixXd& residuals,
                                   const Eigen::MatrixXd& covariance) {
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("baseline covariance is not positive definite");
  const Eigen::MatrixXd L = llt.matrixL();
  const double logDet = 2.0 * L.diagonal().array().log().sum();
  // Solve L y = r^T for all rows at once: ||y||^2 = r^T covariance^-1 r.
  const Eigen::MatrixXd y = llt.matrixL().solve(residuals.transpose());
  const double D = static_cast<double>(covariance.rows());
  return (-0.5 * (D * kLog2Pi + logDet + y.colwise().squaredNorm().array())).matrix().transpose();
}

}  // namespace

Eigen::VectorXd GaussianBaseline::logDensity(const Eigen::MatrixXd& rows) const {
  if (rows.cols() != mean.size())
    throw std::invalid_argument("Gaussian baseline has dimension " + std::to_string(mean.size()) +
                                ", rows have " + std::to_string(rows.cols()));
  return gaussianLogDensity(rows.rowwise() - mean.transpose(), covariance);
}

GaussianBaseline fitGaussianBaseline(const Eigen::MatrixXd& rows, bool diagonal, double ridge) {
  requireRidge(ridge);
  if (rows.rows() < 2 || rows.cols() < 1)
    throw std::invalid_argument("Gaussian baseline needs at least 2 rows, got " +
                                std::to_string(rows.rows()));
  if (!rows.allFinite())
    throw std::invalid_argument("Gaussian baseline data contain NaN or infinite values");
  GaussianBaseline g;
  g.diagonal = diagonal;
  g.mean = rows.colwise().mean().transpose();
  const Eigen::MatrixXd centred = rows.rowwise() - g.mean.transpose();
  g.covariance = centred.transpose() * centred / static_cast<double>(rows.rows());
  if (diagonal) g.covariance = Eigen::MatrixXd(g.covariance.diagonal().asDiagonal());
  g.covariance.diagonal().array() += ridge;
  return g;
}

Eigen::VectorXd LinearArBaseline::logDensity(const Eigen::MatrixXd& history,
                                             const Eigen::MatrixXd& visible) const {
  if (history.rows() != visible.rows())
    throw std::invalid_argument("AR baseline: " + std::to_string(history.rows()) +
                                " history rows but " + std::to_string(visible.rows()) + " frames");
  if (visible.cols() != residualCovariance.rows())
    throw std::invalid_argument("AR baseline has dimension " +
                                std::to_string(residualCovariance.rows()) + ", frames have " +
                                std::to_string(visible.cols()));
  return gaussianLogDensity(visible - ar.predict(history), residualCovariance);
}

LinearArBaseline fitLinearArBaseline(const std::vector<Eigen::MatrixXd>& modelSpaceSequences,
                                     int order, double ridge, bool diagonal) {
  requireRidge(ridge);
  if (order < 1) throw std::invalid_argument("AR order must be >= 1, got " + std::to_string(order));
  const CrbmFrames frames = usableFrames(modelSpaceSequences, order);
  if (!frames.visible.allFinite() || !frames.history.allFinite())
    throw std::invalid_argument("AR baseline data contain NaN or infinite values");
  const Eigen::Index coefficients = frames.history.cols() + 1;
  if (frames.visible.rows() <= coefficients)
    throw std::invalid_argument("AR baseline of order " + std::to_string(order) +
                                " needs more than " + std::to_string(coefficients) +
                                " usable frames, got " + std::to_string(frames.visible.rows()));
  LinearArBaseline b;
  b.ar = fitLinearAr(modelSpaceSequences, order, 1e-9);
  const Eigen::MatrixXd residuals = frames.visible - b.ar.predict(frames.history);
  b.residualCovariance = residuals.transpose() * residuals / static_cast<double>(residuals.rows());
  if (diagonal)
    b.residualCovariance = Eigen::MatrixXd(b.residualCovariance.diagonal().asDiagonal());
  b.residualCovariance.diagonal().array() += ridge;
  return b;
}

CrbmBaselineLogLikelihoods crbmBaselineLogLikelihoods(const Crbm& crbm,
                                                      const std::vector<Sequence>& training,
                                                      const std::vector<Sequence>& test) {
  crbm.validate();
  if (crbm.visible != VisibleUnits::Gaussian)
    throw std::invalid_argument("the likelihood baselines need a Gaussian-visible CRBM");
  const std::vector<Eigen::MatrixXd> train = normaliseSequences(crbm, training);
  Eigen::Index rows = 0;
  for (const Eigen::MatrixXd& z : train) rows += z.rows();
  Eigen::MatrixXd all(rows, crbm.visibleCount());
  rows = 0;
  for (const Eigen::MatrixXd& z : train) {
    all.middleRows(rows, z.rows()) = z;
    rows += z.rows();
  }
  const GaussianBaseline full = fitGaussianBaseline(all, false);
  const GaussianBaseline diagonal = fitGaussianBaseline(all, true);
  const LinearArBaseline ar = fitLinearArBaseline(train, crbm.order);
  const LinearArBaseline arDiagonal = fitLinearArBaseline(train, crbm.order, 1e-6, true);
  const CrbmFrames frames = usableFrames(normaliseSequences(crbm, test), crbm.order);
  CrbmBaselineLogLikelihoods out;
  out.gaussianFull = full.logDensity(frames.visible);
  out.gaussianDiagonal = diagonal.logDensity(frames.visible);
  out.linearAr = ar.logDensity(frames.history, frames.visible);
  out.linearArDiagonal = arDiagonal.logDensity(frames.history, frames.visible);
  out.meanGaussianFull = out.gaussianFull.mean();
  out.meanGaussianDiagonal = out.gaussianDiagonal.mean();
  out.meanLinearAr = out.linearAr.mean();
  out.meanLinearArDiagonal = out.linearArDiagonal.mean();
  out.logJacobian = -crbm.normalisation.keptScale().array().log().sum();
  return out;
}

// ---- generated motion against the training range ------------------------------------------

void GenerationRangeOptions::validate() const {
  if (!(divergeFactor >= 1.0) || !std::isfinite(divergeFactor))
    throw std::invalid_argument("diverge factor must be >= 1, got " + numberText(divergeFactor));
  if (!(freezeFraction >= 0.0) || !std::isfinite(freezeFraction))
    throw std::invalid_argument("freeze fraction must be >= 0, got " + numberText(freezeFraction));
}

GenerationRangeReport generationRangeReport(const Eigen::MatrixXd& training,
                                            const Eigen::MatrixXd& generated,
                                            const std::vector<std::string>& names,
                                            const GenerationRangeOptions& options) {
  options.validate();
  const Eigen::Index D = training.cols();
  if (training.rows() < 1 || D < 1) throw std::invalid_argument("training frames are empty");
  if (generated.cols() != D || static_cast<Eigen::Index>(names.size()) != D)
    throw std::invalid_argument("range report: " + std::to_string(D) + " training channels, " +
                                std::to_string(generated.cols()) + " generated, " +
                                std::to_string(names.size()) + " names");
  if (generated.rows() < 2)
    throw std::invalid_argument("range report needs at least 2 generated frames, got " +
                                std::to_string(generated.rows()));
  if (!training.allFinite())
    throw std::invalid_argument("training frames contain NaN or infinite values");
  GenerationRangeReport report;
  report.frames = static_cast<int>(generated.rows());
  const Eigen::Index half = generated.rows() / 2;
  const Eigen::MatrixXd last = generated.bottomRows(generated.rows() - half);
  auto stdOf = [](const Eigen::VectorXd& x) {
    return std::sqrt((x.array() - x.mean()).square().mean());
  };
  for (Eigen::Index d = 0; d < D; ++d) {
    ChannelRange c;
    c.name = names[static_cast<std::size_t>(d)];
    c.trainMin = training.col(d).minCoeff();
    c.trainMax = training.col(d).maxCoeff();
    c.trainStd = stdOf(training.col(d));
    const bool finite = generated.col(d).allFinite();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    c.generatedMin = finite ? generated.col(d).minCoeff() : nan;
    c.generatedMax = finite ? generated.col(d).maxCoeff() : nan;
    c.lastHalfStd = finite ? stdOf(last.col(d)) : nan;
    const double centre = 0.5 * (c.trainMax + c.trainMin);
    const double reach = 0.5 * options.divergeFactor * (c.trainMax - c.trainMin);
    c.diverged = !finite || c.generatedMin < centre - reach || c.generatedMax > centre + reach;
    c.frozen = finite && c.trainStd > 0.0 && c.lastHalfStd < options.freezeFraction * c.trainStd;
    report.frozen += c.frozen ? 1 : 0;
    report.diverged += c.diverged ? 1 : 0;
    report.channels.push_back(std::move(c));
  }
  return report;
}

namespace {

// A fixed-width cell: 4 decimals, or scientific notation where a diverged value would
// otherwise print hundreds of digits and break the table.
std::string rangeCell(double value, int width) {
  char cell[64];
  const bool plain = std::isfinite(value) && std::abs(value) < 1e6;
  std::snprintf(cell, sizeof cell, plain ? "%*.4f" : "%*.3e", width, value);
  return cell;
}

}  // namespace

std::string formatGenerationRangeReport(const GenerationRangeReport& report) {
  std::size_t width = 7;
  for (const ChannelRange& c : report.channels) width = std::max(width, c.name.size());
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %10s %10s %10s %10s %11s  %s\n", static_cast<int>(width),
                "channel", "train min", "train max", "gen min", "gen max", "sd 2nd half", "flag");
  out << line;
  for (const ChannelRange& c : report.channels) {
    const char* flag = c.diverged ? "DIVERGES" : c.frozen ? "FROZEN" : "ok";
    std::snprintf(line, sizeof line, "%-*s", static_cast<int>(width), c.name.c_str());
    out << line << ' ' << rangeCell(c.trainMin, 10) << ' ' << rangeCell(c.trainMax, 10) << ' '
        << rangeCell(c.generatedMin, 10) << ' ' << rangeCell(c.generatedMax, 10) << ' '
        << rangeCell(c.lastHalfStd, 11) << "  " << flag << '\n';
  }
  out << report.channels.size() << " channels over " << report.frames
      << " generated frames: " << report.frozen << " frozen, " << report.diverged << " diverged\n";
  return out.str();
}

}  // namespace motionlab
