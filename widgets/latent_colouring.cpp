// The per-point quantities a latent view is coloured by: core's per-frame computations mapped
// to the model's rows.
#include "widgets/latent_colouring.h"

#include <QCoreApplication>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <variant>

#include "core/authoring/latent_decoder.h"
#include "core/motion/dataset.h"
#include "core/motion/motion_speed.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/gait_phase.h"
#include "widgets/channel_plot.h"
#include "widgets/physics_display.h"
#include "widgets/training_types.h"

namespace motionlab {

namespace {

QString tr(const char* text) { return QCoreApplication::translate("LatentColouring", text); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Why the model's rows cannot be matched to the data set's frames (empty: they can).
QString mappingProblem(const TrainingData& data, const Dataset& dataset) {
  if (data.datasetSequence.size() != data.ranges.size())
    return tr("the model's sequences are not linked to a data set");
  for (std::size_t t = 0; t < data.ranges.size(); ++t) {
    const int s = data.datasetSequence[t];
    if (s < 0 || s >= static_cast<int>(dataset.sequences.size()))
      return tr("the model's training data are not open");
    const auto frames = dataset.sequences[static_cast<std::size_t>(s)].frames.rows();
    if (data.ranges[t].size() + data.rawFrameOffset > frames)
      return tr("sequence %1 of %2 is shorter than the model's rows")
          .arg(QString::fromStdString(dataset.sequences[static_cast<std::size_t>(s)].name),
               QString::fromStdString(dataset.name));
  }
  return {};
}

// Per-frame values of each data-set sequence, placed at the model's rows.
Eigen::VectorXd perRow(const TrainingData& data, const Dataset& dataset,
                       const std::function<Eigen::VectorXd(const Sequence&)>& perFrame) {
  const int rows = data.ranges.empty() ? 0 : data.ranges.back().end;
  Eigen::VectorXd values = Eigen::VectorXd::Constant(rows, kNaN);
  for (std::size_t t = 0; t < data.ranges.size(); ++t) {
    const Sequence& sequence = dataset.sequences[static_cast<std::size_t>(data.datasetSequence[t])];
    const Eigen::VectorXd frameValues = perFrame(sequence);
    const RowRange& range = data.ranges[t];
    for (int r = range.start; r < range.end; ++r) {
      const int frame = r - range.start + data.rawFrameOffset;
      if (frame >= 0 && frame < frameValues.size()) values(r) = frameValues(frame);
    }
  }
  return values;
}

void setDataRange(PointQuantity& quantity) {
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (Eigen::Index i = 0; i < quantity.values.size(); ++i) {
    const double v = quantity.values(i);
    if (!std::isfinite(v)) continue;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  if (!(low <= high)) {
    quantity.problem = tr("no values");
    low = 0.0;
    high = 1.0;
  }
  quantity.low = low;
  quantity.high = high;
}

// Runs `compute`; a core refusal (std::exception) becomes the quantity's problem.
PointQuantity guarded(const QString& name, const std::function<void(PointQuantity&)>& compute) {
  PointQuantity quantity;
  quantity.name = name;
  try {
    compute(quantity);
  } catch (const std::exception& error) {
    quantity.values.resize(0);
    quantity.categories.clear();
    quantity.problem = QString::fromUtf8(error.what());
  }
  return quantity;
}

}  // namespace

PointQuantity channelQuantity(const TrainingData& data, const Dataset& dataset, int channel) {
  const QString name =
      channel >= 0 && channel < dataset.dimension()
          ? QString::fromStdString(dataset.channelNames[static_cast<std::size_t>(channel)])
          : tr("channel %1").arg(channel + 1);
  PointQuantity quantity;
  quantity.name = name;
  quantity.unit = ChannelPlot::channelUnit(name);
  if (channel < 0 || channel >= dataset.dimension()) {
    quantity.problem =
        tr("%1 has no channel %2").arg(QString::fromStdString(dataset.name)).arg(channel + 1);
    return quantity;
  }
  quantity.problem = mappingProblem(data, dataset);
  if (!quantity.available()) return quantity;
  quantity.values = perRow(data, dataset, [channel](const Sequence& sequence) {
    return Eigen::VectorXd(sequence.frames.col(channel));
  });
  setDataRange(quantity);
  return quantity;
}

PointQuantity speedQuantity(const TrainingData& data, const Dataset& dataset) {
  const std::array<int, 3> root = rootTranslationChannels(dataset.channelNames);
  const bool hasRoot = root[0] >= 0;
  AcclaimMotion acclaim;
  QString skeletonProblem;
  const bool metres =
      hasRoot && acclaimMotion(dataset, acclaim, skeletonProblem) && acclaim.metresPerUnit > 0.0;
  // Without a frame rate, speeds are per frame.
  const double rate = dataset.frameRate > 0.0 ? dataset.frameRate : 1.0;
  const QString name = metres ? tr("root speed") : tr("frame-to-frame speed");
  return guarded(name, [&](PointQuantity& quantity) {
    quantity.unit = metres                    ? tr("m/s")
                    : dataset.frameRate > 0.0 ? tr("data units/s")
                                              : tr("data units/frame");
    quantity.problem = mappingProblem(data, dataset);
    if (!quantity.available()) return;
    quantity.values = perRow(data, dataset, [&](const Sequence& sequence) -> Eigen::VectorXd {
      if (metres) return rootHorizontalSpeed(sequence.frames, root, rate, acclaim.metresPerUnit);
      return frameSpeed(sequence.frames, rate);
    });
    setDataRange(quantity);
  });
}

namespace {

// The gait phase of every data-set sequence the model uses (phase and support together).
PointQuantity gaitQuantity(const TrainingData& data, const Dataset& dataset, bool support) {
  return guarded(support ? tr("support") : tr("gait phase"), [&](PointQuantity& quantity) {
    quantity.unit = support ? QString() : tr("fraction of the left stride");
    quantity.problem = mappingProblem(data, dataset);
    if (!quantity.available()) return;
    AcclaimMotion acclaim;
    if (!acclaimMotion(dataset, acclaim, quantity.problem)) return;
    if (!(dataset.frameRate > 0.0)) {
      quantity.problem = tr("%1 has no frame rate").arg(QString::fromStdString(dataset.name));
      return;
    }
    quantity.values = perRow(data, dataset, [&](const Sequence& sequence) -> Eigen::VectorXd {
      const PhysicsMotion motion =
          acclaimPhysicsMotion(dataset, acclaim, acclaimFrames(dataset, sequence, acclaim.fromBvh));
      const GaitPhase gait = gaitPhase(motion);
      if (!support) return gait.phase;
      Eigen::VectorXd states(static_cast<Eigen::Index>(gait.support.size()));
      for (std::size_t f = 0; f < gait.support.size(); ++f)
        states(static_cast<Eigen::Index>(f)) = static_cast<int>(gait.support[f]);
      return states;
    });
    if (support) {
      for (Support s : {Support::Flight, Support::Left, Support::Right, Support::Double})
        quantity.categoryNames.push_back(QString::fromStdString(supportName(s)));
      quantity.categories.resize(static_cast<std::size_t>(quantity.values.size()));
      for (Eigen::Index r = 0; r < quantity.values.size(); ++r)
        quantity.categories[static_cast<std::size_t>(r)] =
            std::isfinite(quantity.values(r)) ? static_cast<int>(quantity.values(r)) : -1;
      return;
    }
    quantity.low = 0.0;  // a fraction of the stride: the ramp spans all of it
    quantity.high = 1.0;
  });
}

}  // namespace

PointQuantity gaitPhaseQuantity(const TrainingData& data, const Dataset& dataset) {
  return gaitQuantity(data, dataset, false);
}

PointQuantity supportQuantity(const TrainingData& data, const Dataset& dataset) {
  return gaitQuantity(data, dataset, true);
}

PointQuantity predictiveVarianceQuantity(const GpLatentModel& model,
                                         const Eigen::MatrixXd& latentPoints) {
  return guarded(tr("predictive variance"), [&](PointQuantity& quantity) {
    quantity.unit = tr("output units²");
    quantity.values = LatentDecoder(model).variance(latentPoints);
    setDataRange(quantity);
  });
}

}  // namespace motionlab
