// From a Dataset to the rows a model trains on, and back (see training_data.h).
#include "widgets/training_data.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/motion/dataset.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/planted_root.h"
#include "core/physics/walk_gait.h"
#include "widgets/physics_display.h"

namespace motionlab {

QString modelFamilyName(ModelFamily family) {
  switch (family) {
    case ModelFamily::Vgpds:
      return QStringLiteral("VGPDS");
    case ModelFamily::BayesianGplvm:
      return QStringLiteral("Bayesian GP-LVM");
    case ModelFamily::Gplvm:
      return QStringLiteral("GP-LVM");
    case ModelFamily::Crbm:
      return QStringLiteral("CRBM");
  }
  return {};
}

bool isGpFamily(ModelFamily family) { return family != ModelFamily::Crbm; }

QString timeKernelLabel(const std::string& name) {
  if (name == "rbf") return QStringLiteral("RBF");
  if (name == "matern32") return QStringLiteral("Matern 3/2");
  if (name == "matern52") return QStringLiteral("Matern 5/2");
  if (name == "rbf+periodic") return QStringLiteral("RBF + periodic");
  return QString::fromStdString(name);
}

std::vector<Sequence> TrainingData::sequences() const {
  std::vector<Sequence> out;
  out.reserve(ranges.size());
  for (std::size_t s = 0; s < ranges.size(); ++s) {
    Sequence sequence;
    sequence.name = names[s];
    sequence.frames = rows.middleRows(ranges[s].start, ranges[s].size());
    if (!labels[s].empty()) sequence.labels = {labels[s]};
    out.push_back(std::move(sequence));
  }
  return out;
}

namespace {

std::string motionLabel(const Sequence& sequence) {
  if (sequence.hasLabel("walk")) return "walk";
  if (sequence.hasLabel("jog")) return "jog";
  return {};
}

// Raw channels 0, 2 and 4 of a CMU frame are root.TX, root.TZ and root.RY.
Cmu35RootState rootState(const Eigen::VectorXd& rawFrame) {
  Cmu35RootState state;
  state.x = rawFrame(0);
  state.z = rawFrame(2);
  state.ryDegrees = rawFrame(4);
  return state;
}

}  // namespace

bool hasWalks(const Dataset& dataset) {
  return std::any_of(dataset.sequences.begin(), dataset.sequences.end(),
                     [](const Sequence& s) { return s.hasLabel("walk"); });
}

TrainingData prepareTrainingData(const Dataset& dataset, int maxSequences, bool walksOnly) {
  std::vector<int> trainIndices, testIndices;
  const bool labelled = std::any_of(dataset.sequences.begin(), dataset.sequences.end(),
                                    [](const Sequence& s) { return s.hasLabel("train"); });
  for (std::size_t s = 0; s < dataset.sequences.size(); ++s) {
    const Sequence& sequence = dataset.sequences[s];
    if (sequence.frames.rows() < 2) continue;
    if (!labelled || sequence.hasLabel("train"))
      trainIndices.push_back(static_cast<int>(s));
    else if (sequence.hasLabel("test"))
      testIndices.push_back(static_cast<int>(s));
  }
  if (walksOnly) {
    trainIndices.erase(
        std::remove_if(trainIndices.begin(), trainIndices.end(),
                       [&](int s) {
                         return !dataset.sequences[static_cast<std::size_t>(s)].hasLabel("walk");
                       }),
        trainIndices.end());
    if (trainIndices.empty())
      throw std::invalid_argument(dataset.name +
                                  " has no training sequence labelled walk (untick 'walks only')");
  }
  if (maxSequences > 0 && static_cast<int>(trainIndices.size()) > maxSequences)
    trainIndices.resize(static_cast<std::size_t>(maxSequences));
  if (trainIndices.empty())
    throw std::invalid_argument(dataset.name + " has no sequence with two or more frames");

  TrainingData data;
  data.datasetName = dataset.name;
  data.datasetSequence = trainIndices;
  std::vector<Sequence> train, test;
  for (int s : trainIndices) train.push_back(dataset.sequences[static_cast<std::size_t>(s)]);
  for (int s : testIndices) test.push_back(dataset.sequences[static_cast<std::size_t>(s)]);
  for (const Sequence& s : train) {
    data.names.push_back(s.name);
    data.labels.push_back(motionLabel(s));
  }

  data.cmu35 = dataset.channelNames == cmu35RawChannelNames();
  if (data.cmu35) {
    const Cmu35Gplvm59 representation = toGplvm59(train);
    data.rows = representation.values;
    data.ranges = representation.ranges;
    data.times = representation.times;
    data.constantChannelValues = representation.constantChannelValues;
    data.rawFrameOffset = 1;
    if (!test.empty()) {
      const Cmu35Gplvm59 held = toGplvm59(test);
      for (std::size_t s = 0; s < held.ranges.size(); ++s) {
        Sequence sequence;
        sequence.name = held.sequenceNames[s];
        sequence.frames = held.values.middleRows(held.ranges[s].start, held.ranges[s].size());
        data.heldOut.push_back(std::move(sequence));
      }
    }
    return data;
  }

  const double step = dataset.frameRate > 0 ? 1.0 / dataset.frameRate : 1.0 / 30.0;
  int total = 0;
  for (const Sequence& s : train) total += static_cast<int>(s.frames.rows());
  data.rows.resize(total, dataset.dimension());
  data.times.resize(total);
  int row = 0;
  for (const Sequence& s : train) {
    const int n = static_cast<int>(s.frames.rows());
    data.rows.middleRows(row, n) = s.frames;
    for (int f = 0; f < n; ++f) data.times(row + f) = f * step;
    data.ranges.push_back({row, row + n});
    row += n;
  }
  data.heldOut = test;
  return data;
}

double trainingWalkCadence(const Dataset& dataset, const TrainingData& data) {
  AcclaimMotion acclaim;
  QString problem;
  if (!acclaimMotion(dataset, acclaim, problem) || !(dataset.frameRate > 0.0)) return std::nan("");
  std::vector<PhysicsMotion> walks;
  for (int index : data.datasetSequence) {
    const Sequence& sequence = dataset.sequences[static_cast<std::size_t>(index)];
    if (!sequence.hasLabel("walk")) continue;
    walks.push_back(
        acclaimPhysicsMotion(dataset, acclaim, acclaimFrames(dataset, sequence, acclaim.fromBvh)));
  }
  try {
    return meanWalkCadence(walks);
  } catch (const std::invalid_argument&) {
    return std::nan("");  // a skeleton without feet: no stride to start from
  }
}

bool plantGeneratedFeet(const TrainingData& data, const Dataset& dataset,
                        const Eigen::MatrixXd& raw, RowRange range, int precedingRows,
                        Eigen::MatrixXd& generatedRows) {
  if (!data.cmu35 || !dataset.skeleton || raw.rows() == 0) return false;
  const auto* asf = std::get_if<AsfSkeleton>(dataset.skeleton.get());
  if (asf == nullptr) return false;
  const int before = std::clamp(data.rawFrameOffset - 1, 0, static_cast<int>(raw.rows()) - 1);
  PlantedRoot root(*asf, asfLengthToMetres(*asf), data.constantChannelValues,
                   rootState(raw.row(before).transpose()),
                   data.rows.middleRows(range.start, range.size()), precedingRows);
  applyPlantedRoot(root, generatedRows);
  return true;
}

Eigen::MatrixXd decodeToRaw(const TrainingData& data, const Eigen::MatrixXd& modelRows,
                            const Eigen::VectorXd& previousRawFrame) {
  if (!data.cmu35) return modelRows;
  return fromGplvm59(modelRows, data.constantChannelValues, rootState(previousRawFrame));
}

}  // namespace motionlab
