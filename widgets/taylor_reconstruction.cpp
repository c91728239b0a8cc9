// The window's CMU-35 Taylor reconstruction (taylor_reconstruction.h): the same core calls as
// `motionlab-cli reconstruct --model` (a held model) and `reproduce cmu35` (a table row).
#include "widgets/taylor_reconstruction.h"

#include <stdexcept>

#include "core/gp/gp_latent_model.h"
#include "core/motion/cmu35_representation.h"
#include "core/numerics/progress.h"
#include "core/rbm/crbm.h"
#include "io/cmu35.h"

namespace motionlab {

std::shared_ptr<const TaylorTask> loadTaylorTask() {
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  auto task = std::make_shared<TaylorTask>();
  task->problem = Cmu35Problem{split.train, split.test, benchmark.taylorScale};
  task->skeleton = benchmark.skeleton;
  for (const Sequence& sequence : benchmark.test)
    if (sequence.name == "35_29" && sequence.frames.rows() > 0) {
      // Raw channels 0, 2 and 4: root.TX, root.TZ, root.RY (what the rows difference away).
      task->firstRoot =
          Cmu35RootState{sequence.frames(0, 0), sequence.frames(0, 2), sequence.frames(0, 4)};
      return task;
    }
  throw std::runtime_error("the bundled CMU-35 benchmark has no test trial 35_29");
}

Eigen::MatrixXd fillTestBlock(const Cmu35Problem& problem, const std::vector<int>& columns,
                              const Eigen::MatrixXd& predicted) {
  const Eigen::Index frames = problem.test.values.rows() - kCmu35FirstMissingFrame;
  if (predicted.rows() != frames || predicted.cols() != static_cast<Eigen::Index>(columns.size()))
    throw std::invalid_argument("a predicted block must be " + std::to_string(frames) + " x " +
                                std::to_string(columns.size()));
  Eigen::MatrixXd filled = problem.test.values;
  for (Eigen::Index r = 0; r < frames; ++r)
    for (std::size_t k = 0; k < columns.size(); ++k)
      filled(kCmu35FirstMissingFrame + r, columns[k]) = predicted(r, static_cast<Eigen::Index>(k));
  return filled;
}

TaylorOutcome runTaylorReconstruction(const TaylorTask& task, const TaylorRequest& request,
                                      ProgressObserver* observer) {
  const Cmu35Problem& problem = task.problem;
  const std::vector<int> columns = cmu35MissingColumns(request.block);  // throws on a bad name
  TaylorOutcome outcome;
  const auto cancelled = [observer] { return observer && observer->cancelRequested(); };
  switch (request.source) {
    case TaylorSource::GpModel: {
      if (!request.gp) throw std::invalid_argument("no GP model to reconstruct with");
      if (request.gp->outputDim() != kCmu35Gplvm59Columns)
        throw std::invalid_argument("the GP model has " + std::to_string(request.gp->outputDim()) +
                                    " outputs; the CMU-35 task needs the 59-column representation");
      if (request.testIterations < 0)
        throw std::invalid_argument("test iterations must be 0 or more");
      const Reconstruction r =
          request.gp->reconstruct(cmu35MaskedTest(problem, columns), problem.test.times,
                                  request.testIterations, observer, {});
      if (cancelled()) {
        outcome.cancelled = true;
        return outcome;
      }
      outcome.score = cmu35Score(problem, columns, r.filled);
      outcome.notes = std::to_string(r.report.iterations) +
                      " test iterations (stop: " + r.report.stopReason + ")";
      break;
    }
    case TaylorSource::Crbm: {
      if (!request.crbm) throw std::invalid_argument("no CRBM to reconstruct with");
      if (request.crbm->visible != VisibleUnits::Gaussian ||
          request.crbm->inputDimension() != kCmu35Gplvm59Columns)
        throw std::invalid_argument("the CRBM has " +
                                    std::to_string(request.crbm->inputDimension()) +
                                    " inputs; the CMU-35 task needs 59 Gaussian ones");
      if (observer) observer->progress(0.0, "filling the missing frames in time order");
      // The defaults of `motionlab-cli reconstruct` for a CRBM: 30 mean-field steps, seed 1.
      const Eigen::MatrixXd filled =
          reconstructMissingCrbm(*request.crbm, cmu35MaskedTest(problem, columns), {});
      outcome.score = cmu35Score(problem, columns, filled);
      outcome.notes = "mean-field filling with the observed columns clamped";
      break;
    }
    case TaylorSource::TableMethod: {
      const auto& methods = cmu35Methods();
      const auto method = methods.find(request.method);
      if (method == methods.end())
        throw std::invalid_argument("no Table 1 method '" + request.method + "'");
      Cmu35RunOptions options;
      options.quick = request.quick;
      const Cmu35MethodResult result = method->second(problem, options, observer);
      if (cancelled()) {
        outcome.cancelled = true;
        return outcome;
      }
      outcome.score = request.block == "leg" ? result.leg : result.body;
      outcome.notes = result.notes;
      break;
    }
  }
  outcome.filled = fillTestBlock(problem, columns, outcome.score.predicted);
  const Eigen::VectorXd& constants = problem.test.constantChannelValues;
  // Both through the same inverse: they differ only where the block was filled in.
  outcome.truthRaw = fromGplvm59(problem.test.values, constants, task.firstRoot);
  outcome.reconstructedRaw = fromGplvm59(outcome.filled, constants, task.firstRoot);
  return outcome;
}

}  // namespace motionlab
