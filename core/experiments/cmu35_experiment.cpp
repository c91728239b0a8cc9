// The survey's Table 1 experiment on CMU subject 35 (see cmu35_experiment.h).
#include "core/experiments/cmu35_experiment.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "core/experiments/nearest_neighbour.h"
#include "core/experiments/taylor_errors.h"
#include "core/gp/gp_latent_model.h"

namespace motionlab {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Cmu35MethodResult nearestNeighbour(const Cmu35Problem& problem, NeighbourSpace space,
                                   const std::string& name) {
  const auto start = std::chrono::steady_clock::now();
  Cmu35MethodResult result;
  result.method = name;
  for (const std::string block : {"leg", "body"}) {
    const std::vector<int> columns = cmu35MissingColumns(block);
    const NearestNeighbourReconstruction r =
        nearestNeighbourReconstruction(problem.train.values, problem.test.values, columns,
                                       problem.taylorScale, space, kCmu35FirstMissingFrame);
    Cmu35BlockResult& out = block == "leg" ? result.leg : result.body;
    out.sc = r.errors.taylorScaled;
    out.ra = r.errors.rmsAngleDegrees;
    out.predicted = r.predicted;
  }
  result.seconds = secondsSince(start);
  return result;
}

// Training and test iterations of the GP rows. The full run trains VGPDS as long as the
// original CMU-35 demo did (50 iterations with beta fixed, then 200 + 1000 + 1300) and still
// fits the 10-minute budget of `reproduce cmu35` on this project's 2-core machines; the static
// rows keep 300. Quick is for tests (VGPDS needs ~200 training iterations to pass
// nearest neighbour on both blocks: at 100 its leg row was not there yet).
struct GpSchedule {
  int train, test;
};
GpSchedule gpSchedule(const Cmu35RunOptions& options, LatentModelKind kind) {
  if (options.quick) return GpSchedule{200, 50};
  return kind == LatentModelKind::Vgpds ? GpSchedule{2550, 150} : GpSchedule{300, 150};
}

Cmu35MethodResult gpMethod(const Cmu35Problem& problem, const Cmu35RunOptions& runOptions,
                           ProgressObserver* observer, const std::string& name,
                           GpTrainingOptions options, bool standardise) {
  const auto start = std::chrono::steady_clock::now();
  const GpSchedule schedule = gpSchedule(runOptions, options.kind);
  options.iterations = schedule.train;
  options.fixedBetaIterations = std::min(50, schedule.train / 2);
  options.seed = runOptions.seed;
  options.sequenceOffsets = runOptions.trainingOffsets;
  options.optimiser = runOptions.optimiser;
  // The fgplvm demo trains on standardised data; the variational models on centred data.
  const ColumnNormalisation normalisation = columnNormalisation(problem.train.values);
  Eigen::RowVectorXd scale = Eigen::RowVectorXd::Ones(problem.train.values.cols());
  if (standardise) scale = normalisation.scale;
  const Eigen::MatrixXd train = problem.train.values.array().rowwise() * scale.array();
  GpLatentModel model(train, problem.train.ranges, problem.train.times, options);
  model.fit(observer);
  Cmu35MethodResult result;
  result.method = name;
  result.latentDim = options.latentDim;
  result.activeDims = model.activeDimensions();
  for (const std::string block : {"leg", "body"}) {
    if (observer && observer->cancelRequested()) break;
    const std::vector<int> columns = cmu35MissingColumns(block);
    const Eigen::MatrixXd masked =
        cmu35MaskedTest(problem, columns).array().rowwise() * scale.array();
    const Reconstruction r =
        model.reconstruct(masked, problem.test.times, schedule.test, observer,
                          {ReconstructionVariant::Joint, runOptions.sequenceOffset});
    const Eigen::MatrixXd filled = r.filled.array().rowwise() / scale.array();
    (block == "leg" ? result.leg : result.body) = cmu35Score(problem, columns, filled);
  }
  result.seconds = secondsSince(start);
  return result;
}

GpTrainingOptions gpOptions(LatentModelKind kind, int latentDim,
                            const std::string& timeKernel = "rbf+bias+white") {
  GpTrainingOptions options;
  options.kind = kind;
  options.latentDim = latentDim;
  options.inducing = 100;
  options.kernel = "rbf+white";
  options.timeKernel = timeKernel;
  return options;
}

}  // namespace

std::vector<int> cmu35MissingColumns(const std::string& block) {
  if (block == "leg") return legIndices();
  if (block == "body") return bodyIndices();
  throw std::invalid_argument("unknown missing block '" + block + "' (expected leg or body)");
}

Eigen::MatrixXd cmu35MaskedTest(const Cmu35Problem& problem, const std::vector<int>& columns) {
  Eigen::MatrixXd masked = problem.test.values;
  for (Eigen::Index r = kCmu35FirstMissingFrame; r < masked.rows(); ++r)
    for (int c : columns) masked(r, c) = std::numeric_limits<double>::quiet_NaN();
  return masked;
}

Cmu35BlockResult cmu35Score(const Cmu35Problem& problem, const std::vector<int>& columns,
                            const Eigen::MatrixXd& filledTest) {
  if (filledTest.rows() != problem.test.values.rows() ||
      filledTest.cols() != problem.test.values.cols())
    throw std::invalid_argument("a reconstruction of the test sequence must be 124 x 59");
  const Eigen::Index frames = problem.test.values.rows() - kCmu35FirstMissingFrame;
  Eigen::MatrixXd truth(frames, static_cast<Eigen::Index>(columns.size()));
  Cmu35BlockResult result;
  result.predicted.resize(frames, static_cast<Eigen::Index>(columns.size()));
  for (Eigen::Index r = 0; r < frames; ++r)
    for (size_t k = 0; k < columns.size(); ++k) {
      truth(r, static_cast<Eigen::Index>(k)) =
          problem.test.values(kCmu35FirstMissingFrame + r, columns[k]);
      result.predicted(r, static_cast<Eigen::Index>(k)) =
          filledTest(kCmu35FirstMissingFrame + r, columns[k]);
    }
  if (!result.predicted.allFinite())
    throw std::invalid_argument("the reconstruction holds NaN or infinite values");
  const TaylorAngleErrors errors =
      taylorAngleErrors(truth, result.predicted, columns, problem.taylorScale);
  result.sc = errors.taylorScaled;
  result.ra = errors.rmsAngleDegrees;
  result.columns = errors.columns;
  return result;
}

const std::map<std::string, Cmu35Method>& cmu35Methods() {
  static const std::map<std::string, Cmu35Method> methods = {
      {"nn",
       [](const Cmu35Problem& p, const Cmu35RunOptions&, ProgressObserver*) {
         return nearestNeighbour(p, NeighbourSpace::Normalised, "nn");
       }},
      {"nn-scaled",
       [](const Cmu35Problem& p, const Cmu35RunOptions&, ProgressObserver*) {
         return nearestNeighbour(p, NeighbourSpace::CentredOriginal, "nn-scaled");
       }},
      {"gplvm3",
       [](const Cmu35Problem& p, const Cmu35RunOptions& o, ProgressObserver* obs) {
         return gpMethod(p, o, obs, "gplvm3", gpOptions(LatentModelKind::Gplvm, 3), true);
       }},
      {"gplvm4",
       [](const Cmu35Problem& p, const Cmu35RunOptions& o, ProgressObserver* obs) {
         return gpMethod(p, o, obs, "gplvm4", gpOptions(LatentModelKind::Gplvm, 4), true);
       }},
      {"gplvm5",
       [](const Cmu35Problem& p, const Cmu35RunOptions& o, ProgressObserver* obs) {
         return gpMethod(p, o, obs, "gplvm5", gpOptions(LatentModelKind::Gplvm, 5), true);
       }},
      {"bgplvm",
       [](const Cmu35Problem& p, const Cmu35RunOptions& o, ProgressObserver* obs) {
         return gpMethod(p, o, obs, "bgplvm", gpOptions(LatentModelKind::BayesianGplvm, 9), false);
       }},
      {"vgpds-rbf",
       [](const Cmu35Problem& p, const Cmu35RunOptions& o, ProgressObserver* obs) {
         return gpMethod(p, o, obs, "vgpds-rbf",
                         gpOptions(LatentModelKind::Vgpds, 9, "rbf+bias+white"), false);
       }},
      {"vgpds-matern",
       [](const Cmu35Problem& p, const Cmu35RunOptions& o, ProgressObserver* obs) {
         return gpMethod(p, o, obs, "vgpds-matern",
                         gpOptions(LatentModelKind::Vgpds, 9, "matern32+bias+white"), false);
       }},
      {"crbm", runCmu35Crbm},
  };
  return methods;
}

const std::map<std::string, Cmu35Published>& cmu35PublishedFigures() {
  // Survey Table 1; the NN rows under the labels of what they compute (see PREPROCESSING.md).
  static const std::map<std::string, Cmu35Published> figures = {
      {"nn", {"13.5", "4.44", "20.8", "2.62", ""}},
      {"nn-scaled", {"14.0", "4.11", "30.9", "3.20", ""}},
      {"gplvm3", {"11.4", "3.40", "16.9", "2.49", ""}},
      {"gplvm4", {"9.7", "3.34", "21.8", "2.78", ""}},
      {"gplvm5", {"13.4", "4.10", "23.4", "2.77", ""}},
      {"vgpds-rbf", {"8.19", "3.57", "10.73", "1.90", "4 of 9"}},
      {"vgpds-matern", {"6.99", "1.90", "14.22", "2.33", "3 of 9"}},
  };
  return figures;
}

}  // namespace motionlab
