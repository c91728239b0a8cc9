// computeOverlay (overlay_job.h): a model's version of the shown sequence and its physics.
#include "app/gui/overlay_job.h"

#include <algorithm>
#include <exception>

#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/rbm/crbm.h"
#include "widgets/background_priority.h"
#include "widgets/physics_display.h"
#include "widgets/training_data.h"

namespace motionlab {

OverlayResult computeOverlay(const OverlayRequest& request) {
  const BackgroundPriority priority;
  OverlayResult result;
  if (!request.dataset || request.sequence < 0 ||
      request.sequence >= static_cast<int>(request.dataset->sequences.size()))
    return result;
  const Sequence& sequence = request.dataset->sequences[static_cast<std::size_t>(request.sequence)];
  const Eigen::MatrixXd& raw = sequence.frames;
  const TrainingData* data = request.data.get();
  const RowRange range = request.range;
  try {
    if (data && request.gp.model) {
      // predict(mu, S) row by row: each latent point decodes to one pose.
      const Eigen::MatrixXd mu = request.gp.means.middleRows(range.start, range.size());
      Eigen::MatrixXd S = Eigen::MatrixXd::Zero(mu.rows(), mu.cols());
      if (request.gp.variances.rows() == request.gp.means.rows())
        S = request.gp.variances.middleRows(range.start, range.size());
      Eigen::MatrixXd mean;
      request.gp.model->predict(mu, S, mean);
      const int previous = std::max(0, data->rawFrameOffset - 1);
      result.frames = decodeToRaw(*data, mean, raw.row(previous).transpose());
      result.start = data->rawFrameOffset;
    } else if (data && request.crbm) {
      const int order = request.crbm->order;
      const int count = range.size() - order;
      if (count > 0) {
        const Eigen::MatrixXd seed = data->rows.middleRows(range.start, order);
        Eigen::MatrixXd generated = generateCrbm(*request.crbm, seed, count, {});
        // The root follows the planted foot, as `motionlab-cli generate` writes walks.
        plantGeneratedFeet(*data, *request.dataset, raw, range, order, generated);
        const int previous = std::max(0, order + data->rawFrameOffset - 1);
        result.frames = decodeToRaw(*data, generated, raw.row(previous).transpose());
        result.start = order + data->rawFrameOffset;
      }
    }
  } catch (const std::exception& error) {
    result.frames.resize(0, 0);
    result.error = QString::fromUtf8(error.what());
  }
  if (request.physics && request.dataset->skeleton) {
    OverlayPhysics physics = overlayPhysics(*request.dataset, sequence, result.frames,
                                            request.overlayName, {request.detail, request.cleanup});
    if (physics.frames.rows() == result.frames.rows() && result.frames.rows() > 0)
      result.frames = std::move(physics.frames);
    result.physicsTable = physics.table;
    result.physicsProblem = physics.problem;
  }
  return result;
}

}  // namespace motionlab
