// Table 2 (video_table2.h): the three clips' protocols, the missing-pixel errors, k-NN on the
// present pixels, and one VGPDS run (train, reconstruct from present pixels, from time alone).
#include "core/experiments/video_table2.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "core/gp/fixed_mask_reconstruction.h"
#include "core/gp/fixed_mask_reoptimise.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/rotation.h"  // kPi

namespace motionlab {
namespace {

Eigen::MatrixXd selectRows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = m.row(rows[r]);
  return out;
}

void leftColumnsMissing(VideoProtocol& p, int height, int width, double fraction) {
  const int columns = static_cast<int>(std::lround(fraction * width));
  p.missing.assign(static_cast<size_t>(height) * width, false);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < columns; ++c) p.missing[static_cast<size_t>(r) * width + c] = true;
  p.missingRule = "left " + std::to_string(columns) + " of " + std::to_string(width) + " columns";
}

}  // namespace

const std::vector<std::string>& videoProtocolNames() {
  static const std::vector<std::string> names = {"missa", "ocean", "dog"};
  return names;
}

VideoProtocol videoProtocol(const std::string& name, int frames, int height, int width,
                            unsigned splitSeed) {
  if (height < 2 || width < 2)
    throw std::invalid_argument("video frames of " + std::to_string(width) + "x" +
                                std::to_string(height) + " are too small for Table 2");
  VideoProtocol p;
  p.name = name;
  if (name == "missa") {
    if (frames < 16) throw std::invalid_argument("missa needs at least 16 frames");
    const std::vector<int> moved = {48, 63, 78, 86, 96, 111, 118};
    for (int f = 0; f < frames; ++f) {
      const bool train =
          (f / 4) % 2 == 0 || std::find(moved.begin(), moved.end(), f + 1) != moved.end();
      (train ? p.train : p.test).push_back(f);
    }
    const int rows = static_cast<int>(std::lround(0.545 * height));
    p.missing.assign(static_cast<size_t>(height) * width, false);
    std::fill(p.missing.begin(), p.missing.begin() + static_cast<std::ptrdiff_t>(rows) * width,
              true);
    p.missingRule = "top " + std::to_string(rows) + " of " + std::to_string(height) + " rows";
    p.timeKernel = "matern32+bias+white";
    p.initialLatentDim = 25;
    p.surveyVgpds = 2.52, p.surveyNn = 2.63, p.surveyQ = 12;
  } else if (name == "ocean") {
    const int used = std::min(frames, 150);
    if (used < 20) throw std::invalid_argument("ocean needs at least 20 frames");
    p.splitSeed = splitSeed;
    std::mt19937 generator(splitSeed);
    std::uniform_int_distribution<int> length(1, 8);
    bool train = true;
    int f = 0;
    while (f < used - 5) {
      const int end = std::min(used - 5, f + length(generator));
      for (; f < end; ++f) (train ? p.train : p.test).push_back(f);
      train = !train;
    }
    for (; f < used; ++f) p.train.push_back(f);
    leftColumnsMissing(p, height, width, 0.625);
    p.timeKernel = "rbf+bias+white";
    p.initialLatentDim = 20;
    p.surveyVgpds = 9.36, p.surveyNn = 9.53, p.surveyQ = 9;
  } else if (name == "dog") {
    if (frames < 14) throw std::invalid_argument("dog needs at least 14 frames");
    for (int f = 0; f < frames; ++f) (f < frames - 7 ? p.train : p.test).push_back(f);
    leftColumnsMissing(p, height, width, 0.588);
    p.timeKernel = "rbf+periodic+bias+white";
    p.initialLatentDim = 35;
    p.surveyVgpds = 4.01, p.surveyNn = 4.15, p.surveyQ = 9;
  } else {
    throw std::invalid_argument("unknown video data set '" + name +
                                "' (expected missa, ocean or dog)");
  }
  if (p.test.empty() || p.train.size() < 2)
    throw std::invalid_argument(name + ": the split leaves no test or too few training frames");
  return p;
}

Eigen::VectorXd videoTimeStamps(int frames) {
  Eigen::VectorXd t(frames);
  for (int f = 0; f < frames; ++f) t(f) = 2.0 * kPi * (f + 1) / frames;
  return t;
}

PixelErrors missingPixelErrors(const Eigen::MatrixXd& prediction, const Eigen::MatrixXd& truth,
                               const std::vector<bool>& missing) {
  if (prediction.rows() != truth.rows() || prediction.cols() != truth.cols() ||
      static_cast<size_t>(truth.cols()) != missing.size())
    throw std::invalid_argument("prediction, truth and mask sizes disagree");
  PixelErrors e;
  double absolute = 0, squared = 0;
  for (Eigen::Index c = 0; c < truth.cols(); ++c) {
    if (!missing[static_cast<size_t>(c)]) continue;
    for (Eigen::Index r = 0; r < truth.rows(); ++r) {
      const double diff = prediction(r, c) - truth(r, c);
      absolute += std::abs(diff);
      squared += diff * diff;
    }
    e.count += truth.rows();
  }
  if (e.count == 0) throw std::invalid_argument("the mask has no missing pixel");
  e.mae = absolute / static_cast<double>(e.count);
  e.mse = squared / static_cast<double>(e.count);
  return e;
}

namespace {

// For each test frame, the training frames ordered by squared Euclidean distance on the
// present columns (||a||^2 + ||b||^2 - 2 a.b, as one product), nearest first.
std::vector<std::vector<int>> neighbourOrder(const Eigen::MatrixXd& train,
                                             const Eigen::MatrixXd& test,
                                             const std::vector<bool>& missing, int maxK) {
  if (train.cols() != test.cols() || static_cast<size_t>(test.cols()) != missing.size())
    throw std::invalid_argument("k-NN: training, test and mask sizes disagree");
  if (maxK < 1 || maxK > train.rows())
    throw std::invalid_argument("k-NN: k = " + std::to_string(maxK) + " with " +
                                std::to_string(train.rows()) + " training frames");
  std::vector<Eigen::Index> present;
  for (Eigen::Index c = 0; c < test.cols(); ++c)
    if (!missing[static_cast<size_t>(c)]) present.push_back(c);
  Eigen::MatrixXd trainPresent(train.rows(), static_cast<Eigen::Index>(present.size())),
      testPresent(test.rows(), static_cast<Eigen::Index>(present.size()));
  for (size_t k = 0; k < present.size(); ++k) {
    trainPresent.col(static_cast<Eigen::Index>(k)) = train.col(present[k]);
    testPresent.col(static_cast<Eigen::Index>(k)) = test.col(present[k]);
  }
  const Eigen::MatrixXd distance = (-2.0 * testPresent * trainPresent.transpose()).colwise() +
                                   testPresent.rowwise().squaredNorm();
  const Eigen::RowVectorXd trainNorms = trainPresent.rowwise().squaredNorm().transpose();
  std::vector<std::vector<int>> orders;
  for (Eigen::Index r = 0; r < test.rows(); ++r) {
    const Eigen::RowVectorXd d = distance.row(r) + trainNorms;
    std::vector<int> order(static_cast<size_t>(train.rows()));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return d(a) < d(b); });
    orders.push_back(std::move(order));
  }
  return orders;
}

// The k-NN prediction for one k: the mean of the k nearest training frames, the present
// columns copied from the test frames.
Eigen::MatrixXd nearestNeighbourPrediction(const Eigen::MatrixXd& train,
                                           const Eigen::MatrixXd& test,
                                           const std::vector<bool>& missing,
                                           const std::vector<std::vector<int>>& orders, int k) {
  Eigen::MatrixXd weights = Eigen::MatrixXd::Zero(test.rows(), train.rows());
  for (Eigen::Index r = 0; r < test.rows(); ++r)
    for (int j = 0; j < k; ++j)
      weights(r, orders[static_cast<size_t>(r)][static_cast<size_t>(j)]) = 1.0 / k;
  Eigen::MatrixXd p = weights * train;
  for (Eigen::Index c = 0; c < test.cols(); ++c)
    if (!missing[static_cast<size_t>(c)]) p.col(c) = test.col(c);
  return p;
}

}  // namespace

std::vector<Eigen::MatrixXd> nearestNeighbourVideo(const Eigen::MatrixXd& train,
                                                   const Eigen::MatrixXd& test,
                                                   const std::vector<bool>& missing, int maxK) {
  const std::vector<std::vector<int>> orders = neighbourOrder(train, test, missing, maxK);
  std::vector<Eigen::MatrixXd> predictions;
  for (int k = 1; k <= maxK; ++k)
    predictions.push_back(nearestNeighbourPrediction(train, test, missing, orders, k));
  return predictions;
}

int videoFixedNoiseIterations(int iterations) {
  return std::min(300, static_cast<int>(std::lround(0.3 * std::max(iterations, 0))));
}

VideoRunResult runVideoTable2(const VideoFrames& clip, const VideoProtocol& protocol,
                              const VideoSchedule& schedule, ProgressObserver* observer) {
  if (clip.channels != 1) throw std::invalid_argument("Table 2 runs on grey frames");
  if (static_cast<size_t>(clip.values.cols()) != protocol.missing.size())
    throw std::invalid_argument("the protocol's mask does not fit the clip's frames");
  VideoRunResult run;
  Eigen::MatrixXd train = selectRows(clip.values, protocol.train);
  const Eigen::MatrixXd truth = selectRows(clip.values, protocol.test);
  const Eigen::VectorXd allTimes = videoTimeStamps(clip.frames());
  Eigen::VectorXd trainTimes(static_cast<Eigen::Index>(protocol.train.size())),
      testTimes(static_cast<Eigen::Index>(protocol.test.size()));
  for (size_t i = 0; i < protocol.train.size(); ++i)
    trainTimes(static_cast<Eigen::Index>(i)) = allTimes(protocol.train[i]);
  for (size_t i = 0; i < protocol.test.size(); ++i)
    testTimes(static_cast<Eigen::Index>(i)) = allTimes(protocol.test[i]);

  // k-NN first: it needs nothing but the frames. One k at a time, so that without
  // keepPredictions a single T x D prediction is alive.
  {
    const auto start = std::chrono::steady_clock::now();
    const int maxK = std::min<int>(5, static_cast<int>(train.rows()));
    const std::vector<std::vector<int>> orders =
        neighbourOrder(train, truth, protocol.missing, maxK);
    const double orderSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (int k = 1; k <= maxK; ++k) {
      const auto kStart = std::chrono::steady_clock::now();
      VideoMethodResult m;
      m.method = "nn k=" + std::to_string(k);
      Eigen::MatrixXd prediction =
          nearestNeighbourPrediction(train, truth, protocol.missing, orders, k);
      m.errors = missingPixelErrors(prediction, truth, protocol.missing);
      if (schedule.keepPredictions) m.prediction = std::move(prediction);
      m.seconds = orderSeconds +
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - kStart).count();
      run.methods.push_back(std::move(m));
    }
  }

  // VGPDS: each pixel centred (inside the model), one global scale.
  const auto start = std::chrono::steady_clock::now();
  // One global scale, the toolbox's scaleVal = sqrt(var(Ytr(:))): the sample standard
  // deviation of all training entries about their overall mean (no N x D temporary).
  const double overall = train.mean();
  const double squares = (train.array() - overall).square().sum();
  const double scale =
      std::max(std::sqrt(squares / std::max(1.0, static_cast<double>(train.size()) - 1.0)), 1e-9);
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = schedule.latentDim > 0 ? schedule.latentDim : protocol.initialLatentDim;
  options.latentDim = std::min<int>(options.latentDim, static_cast<int>(train.rows()) - 1);
  options.inducing = static_cast<int>(train.rows());
  options.kernel = "rbf+bias+white";
  options.timeKernel = protocol.timeKernel;
  options.iterations = schedule.iterations;
  options.fixedBetaIterations = schedule.fixedBetaIterations;
  options.seed = schedule.seed;
  options.initialJitter = schedule.initialJitter;
  options.signalToNoise = schedule.signalToNoise;
  if (schedule.timeInverseWidthMultiplier > 0) {
    const double range = allTimes(allTimes.size() - 1) - allTimes(0);
    options.timeInverseWidth = schedule.timeInverseWidthMultiplier / (range * range);
    options.timeWhiteVariance = schedule.timeWhiteVariance;
  }
  options.optimiser = schedule.optimiser;
  train /= scale;  // in place: no second N x D copy beside the model's
  GpLatentModel model(train, {}, trainTimes, options);
  train.resize(0, 0);  // the model keeps its own
  // L-BFGS's line search ends runs on these clips early (the curvature of the bound changes
  // sharply between noise and latent parameters): each time it does, the run goes on from the
  // point reached with a fresh memory, until the iterations are spent, it converges, or a
  // restart gains nothing.
  int remaining = schedule.iterations;
  for (int restart = 0; remaining > 0 && restart <= schedule.restarts; ++restart) {
    const FitReport report = model.fit(observer, remaining);
    run.boundTrace.insert(run.boundTrace.end(), report.boundTrace.begin(), report.boundTrace.end());
    run.stopReason = report.stopReason;
    remaining -= std::max(report.iterations, 1);
    if (report.cancelled || report.stopReason.rfind("line search ended", 0) != 0) break;
    ++run.restarts;
    if (report.iterations < 2) break;  // stuck where it is
  }
  run.trainingSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.parameters = model.numParameters();
  const int kept = static_cast<int>(model.activeDimensions().size());

  Eigen::MatrixXd observed = truth / scale;
  for (Eigen::Index c = 0; c < observed.cols(); ++c)
    if (protocol.missing[static_cast<size_t>(c)])
      observed.col(c).setConstant(std::numeric_limits<double>::quiet_NaN());
  // A VGPDS prediction in model units (only its missing columns are read) scaled to grey
  // levels in place, scored, and kept with the present pixels copied from the truth.
  auto score = [&](VideoMethodResult& m, Eigen::MatrixXd& predicted) {
    predicted *= scale;
    m.errors = missingPixelErrors(predicted, truth, protocol.missing);
    if (!schedule.keepPredictions) return;
    for (Eigen::Index c = 0; c < truth.cols(); ++c)
      if (!protocol.missing[static_cast<size_t>(c)]) predicted.col(c) = truth.col(c);
    m.prediction = std::move(predicted);
  };
  // The two fixed-mask variants: decoupled (the table's row) and joint with training fixed.
  for (const ReconstructionVariant variant :
       {ReconstructionVariant::Decoupled, ReconstructionVariant::Joint}) {
    const auto testStart = std::chrono::steady_clock::now();
    const FixedMaskReconstructor reconstructor(model, observed, testTimes, variant);
    FixedMaskResult filled = reconstructor.run(schedule.testIterations, observer);
    VideoMethodResult m;
    m.method = variant == ReconstructionVariant::Decoupled ? "vgpds" : "vgpds (joint)";
    m.latentKept = kept;
    m.seconds = run.trainingSeconds +
                std::chrono::duration<double>(std::chrono::steady_clock::now() - testStart).count();
    score(m, filled.filled);
    run.methods.insert(run.methods.begin() + (variant == ReconstructionVariant::Joint ? 1 : 0),
                       std::move(m));
  }
  // The toolbox's own test-time procedure: training latents, time kernel and inducing inputs
  // re-optimised with the test block (fixed_mask_reoptimise.h).
  {
    const auto testStart = std::chrono::steady_clock::now();
    const ReoptimisingReconstructor reconstructor(model, observed, testTimes);
    FixedMaskResult filled = reconstructor.run(schedule.testIterations, observer);
    VideoMethodResult m;
    m.method = "vgpds (re-optimised)";
    m.latentKept = kept;
    m.seconds = run.trainingSeconds +
                std::chrono::duration<double>(std::chrono::steady_clock::now() - testStart).count();
    score(m, filled.filled);
    run.methods.insert(run.methods.begin() + 2, std::move(m));
  }
  observed.resize(0, 0);
  {
    const auto testStart = std::chrono::steady_clock::now();
    Eigen::MatrixXd predicted;
    model.predictFromTimes(0, testTimes, predicted);
    VideoMethodResult m;
    m.method = "vgpds (time only)";
    m.latentKept = kept;
    m.seconds = run.trainingSeconds +
                std::chrono::duration<double>(std::chrono::steady_clock::now() - testStart).count();
    score(m, predicted);
    run.methods.insert(run.methods.begin() + 3, std::move(m));
  }
  return run;
}

}  // namespace motionlab
