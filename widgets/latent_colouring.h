#pragma once
// What a latent view can be coloured by, one value (or category) per latent point: a channel
// of the data set, the root's speed (or the frame-to-frame speed of data without a root), the
// gait phase or the feet's support (core/physics/gait_phase.h), and the model's predictive
// variance at the point (core/authoring/latent_decoder.h). The computations live in core;
// this maps their per-frame results to the model's rows (row r of training sequence t is raw
// frame r + rawFrameOffset of data-set sequence datasetSequence[t]).
#include <Eigen/Core>
#include <QElapsedTimer>
#include <QString>
#include <vector>

namespace motionlab {

struct Dataset;
struct TrainingData;
class GpLatentModel;

struct PointQuantity {
  QString name;                  // "lfemur.rx", "root speed", ...
  QString unit;                  // "degrees", "m/s", "" ...
  Eigen::VectorXd values;        // per latent point; NaN where it has none (ramps)
  double low = 0.0, high = 1.0;  // the ramp's range: the values' range unless fixed (phase)
  std::vector<int> categories;   // per latent point, -1 for none (categorical quantities)
  std::vector<QString> categoryNames;
  QString problem;    // why the quantity is not available (empty: it is)
  QElapsedTimer age;  // started when it was computed (LatentPanel throttles the variance)
  bool categorical() const { return !categoryNames.empty(); }
  bool available() const { return problem.isEmpty(); }
};

// Channel `channel` of the data set (its unit from its name: degrees, length or none).
PointQuantity channelQuantity(const TrainingData& data, const Dataset& dataset, int channel);
// The root's horizontal speed in m/s when the data set has root translation channels and a
// skeleton whose unit is known (ASF: the :units length; BVH: inferred from the legs), else
// the frame-to-frame speed of all channels in data units per second.
PointQuantity speedQuantity(const TrainingData& data, const Dataset& dataset);
// The gait phase (fraction of the left stride, 0 at a left foot strike; range fixed to 0..1).
PointQuantity gaitPhaseQuantity(const TrainingData& data, const Dataset& dataset);
// The feet's support per frame: left stance, right stance, double support, flight.
PointQuantity supportQuantity(const TrainingData& data, const Dataset& dataset);
// The model's predictive variance (the same for every output at a point input) at each of
// `latentPoints` (N x Q, the means the view shows), in squared output units.
PointQuantity predictiveVarianceQuantity(const GpLatentModel& model,
                                         const Eigen::MatrixXd& latentPoints);

}  // namespace motionlab
