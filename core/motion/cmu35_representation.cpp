// The 59-dim GP-LVM representation of CMU-35 (see cmu35_representation.h).
#include "core/motion/cmu35_representation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace motionlab {

namespace {

// kPi comes from core/motion/rotation.h (through core/motion/dataset.h).
constexpr double kDegreesToRadians = kPi / 180.0;
constexpr double kRadiansToDegrees = 180.0 / kPi;

// Raw channels (0-based) of the root.
constexpr int kTx = 0, kTy = 1, kTz = 2, kRx = 3, kRy = 4, kRz = 5;
// Columns (0-based) of the 59-dim rows after the 50 angles.
constexpr int kDx = 50, kDz = 51, kY = 52, kSinRx = 53, kSinRz = 54, kDsinRy = 55, kCosRx = 56,
              kCosRz = 57, kDcosRy = 58;

std::vector<int> makeAngleChannels() {
  // 1-based channel ranges 7–38, 41–47, 49–50, 53–59, 61–62 of PREPROCESSING.md §2.
  const int ranges[][2] = {{7, 38}, {41, 47}, {49, 50}, {53, 59}, {61, 62}};
  std::vector<int> channels;
  for (const auto& range : ranges)
    for (int c = range[0]; c <= range[1]; ++c) channels.push_back(c - 1);
  return channels;
}

}  // namespace

const std::vector<std::string>& cmu35RawChannelNames() {
  static const std::vector<std::string> names = {
      "root.TX",      "root.TY",      "root.TZ",      "root.RX",      "root.RY",
      "root.RZ",      "lfemur.rx",    "lfemur.ry",    "lfemur.rz",    "ltibia.rx",
      "lfoot.rx",     "lfoot.rz",     "ltoes.rx",     "rfemur.rx",    "rfemur.ry",
      "rfemur.rz",    "rtibia.rx",    "rfoot.rx",     "rfoot.rz",     "rtoes.rx",
      "lowerback.rx", "lowerback.ry", "lowerback.rz", "upperback.rx", "upperback.ry",
      "upperback.rz", "thorax.rx",    "thorax.ry",    "thorax.rz",    "lowerneck.rx",
      "lowerneck.ry", "lowerneck.rz", "upperneck.rx", "upperneck.ry", "upperneck.rz",
      "head.rx",      "head.ry",      "head.rz",      "lclavicle.ry", "lclavicle.rz",
      "lhumerus.rx",  "lhumerus.ry",  "lhumerus.rz",  "lradius.rx",   "lwrist.ry",
      "lhand.rx",     "lhand.rz",     "lfingers.rx",  "lthumb.rx",    "lthumb.rz",
      "rclavicle.ry", "rclavicle.rz", "rhumerus.rx",  "rhumerus.ry",  "rhumerus.rz",
      "rradius.rx",   "rwrist.ry",    "rhand.rx",     "rhand.rz",     "rfingers.rx",
      "rthumb.rx",    "rthumb.rz"};
  return names;
}

const std::vector<int>& cmu35Gplvm59AngleChannels() {
  static const std::vector<int> channels = makeAngleChannels();
  return channels;
}

const std::vector<int>& cmu35Gplvm59ConstantChannels() {
  static const std::vector<int> channels = {38, 39, 47, 50, 51, 59};
  return channels;
}

const std::vector<std::string>& cmu35Gplvm59ColumnNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const int channel : cmu35Gplvm59AngleChannels())
      result.push_back("ang:" + cmu35RawChannelNames()[static_cast<size_t>(channel)]);
    for (const char* name :
         {"d_root.TX(prev-cur)", "d_root.TZ(prev-cur)", "root.TY", "sin:root.RX", "sin:root.RZ",
          "dsin:root.RY(prev-cur)", "cos:root.RX", "cos:root.RZ", "dcos:root.RY(prev-cur)"})
      result.emplace_back(name);
    return result;
  }();
  return names;
}

std::vector<int> legIndices() {
  std::vector<int> indices;
  for (int c = 7; c <= 13; ++c) indices.push_back(c);
  return indices;
}

std::vector<int> bodyIndices() {
  std::vector<int> indices;
  for (int c = 20; c <= 49; ++c) indices.push_back(c);
  return indices;
}

Cmu35Gplvm59 toGplvm59(const std::vector<Sequence>& raw62) {
  if (raw62.empty()) throw std::invalid_argument("toGplvm59: no sequences");
  Eigen::Index totalRows = 0;
  Eigen::Index totalRawFrames = 0;
  for (const Sequence& sequence : raw62) {
    if (sequence.frames.cols() != kCmu35RawChannels)
      throw std::invalid_argument("toGplvm59: sequence '" + sequence.name + "' has " +
                                  std::to_string(sequence.frames.cols()) +
                                  " channels, expected 62");
    if (sequence.frames.rows() < 2)
      throw std::invalid_argument(
          "toGplvm59: sequence '" + sequence.name + "' has " +
          std::to_string(sequence.frames.rows()) +
          " frame(s); at least 2 are needed (the first one is lost to differencing)");
    if (!sequence.frames.allFinite())
      throw std::invalid_argument("toGplvm59: sequence '" + sequence.name +
                                  "' holds a non-finite value");
    totalRows += sequence.frames.rows() - 1;
    totalRawFrames += sequence.frames.rows();
  }

  const std::vector<int>& angles = cmu35Gplvm59AngleChannels();
  const std::vector<int>& constants = cmu35Gplvm59ConstantChannels();
  Cmu35Gplvm59 result;
  result.columnNames = cmu35Gplvm59ColumnNames();
  result.values.resize(totalRows, kCmu35Gplvm59Columns);
  result.times.resize(totalRows);
  result.constantChannelValues = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(constants.size()));

  int row = 0;
  for (const Sequence& sequence : raw62) {
    const Eigen::MatrixXd& f = sequence.frames;
    for (size_t k = 0; k < constants.size(); ++k)
      result.constantChannelValues(static_cast<Eigen::Index>(k)) += f.col(constants[k]).sum();
    const int start = row;
    for (Eigen::Index t = 1; t < f.rows(); ++t, ++row) {
      auto out = result.values.row(row);
      for (size_t j = 0; j < angles.size(); ++j)
        out(static_cast<Eigen::Index>(j)) =
            std::asin(std::sin(f(t, angles[j]) * kDegreesToRadians));
      out(kDx) = f(t - 1, kTx) - f(t, kTx);
      out(kDz) = f(t - 1, kTz) - f(t, kTz);
      out(kY) = f(t, kTy);
      const double rx = f(t, kRx) * kDegreesToRadians;
      const double rz = f(t, kRz) * kDegreesToRadians;
      const double ry = f(t, kRy) * kDegreesToRadians;
      const double ryPrevious = f(t - 1, kRy) * kDegreesToRadians;
      out(kSinRx) = std::sin(rx);
      out(kSinRz) = std::sin(rz);
      out(kDsinRy) = std::sin(ryPrevious) - std::sin(ry);
      out(kCosRx) = std::cos(rx);
      out(kCosRz) = std::cos(rz);
      out(kDcosRy) = std::cos(ryPrevious) - std::cos(ry);
      result.times(row) = static_cast<double>(t - 1) * kCmu35Gplvm59TimeStep;
    }
    result.sequenceNames.push_back(sequence.name);
    result.ranges.push_back({start, row});
  }
  result.constantChannelValues /= static_cast<double>(totalRawFrames);
  return result;
}

std::vector<Sequence> sequencesOf(const Cmu35Gplvm59& rows) {
  std::vector<Sequence> sequences;
  sequences.reserve(rows.ranges.size());
  for (std::size_t s = 0; s < rows.ranges.size(); ++s) {
    const RowRange& range = rows.ranges[s];
    sequences.push_back(Sequence{s < rows.sequenceNames.size() ? rows.sequenceNames[s] : "",
                                 rows.values.middleRows(range.start, range.size()),
                                 {}});
  }
  return sequences;
}

std::vector<Sequence> sequencesLabelled(const Cmu35Gplvm59& rows, const std::vector<Sequence>& raw,
                                        const std::string& label) {
  std::vector<Sequence> labelled;
  for (Sequence& sequence : sequencesOf(rows))
    for (const Sequence& trial : raw)
      if (trial.name == sequence.name && !trial.labels.empty() && trial.labels.front() == label) {
        labelled.push_back(std::move(sequence));
        break;
      }
  return labelled;
}

Cmu35Gplvm59 rowsOfSequences(const Cmu35Gplvm59& rows, const std::vector<std::string>& names) {
  if (names.empty()) throw std::invalid_argument("rowsOfSequences: no sequence named");
  Cmu35Gplvm59 subset;
  subset.columnNames = rows.columnNames;
  subset.constantChannelValues = rows.constantChannelValues;
  std::vector<RowRange> from;
  int total = 0;
  for (const std::string& name : names) {
    const auto found = std::find(rows.sequenceNames.begin(), rows.sequenceNames.end(), name);
    if (found == rows.sequenceNames.end() ||
        static_cast<size_t>(found - rows.sequenceNames.begin()) >= rows.ranges.size())
      throw std::invalid_argument("rowsOfSequences: no sequence '" + name + "'");
    from.push_back(rows.ranges[static_cast<size_t>(found - rows.sequenceNames.begin())]);
    total += from.back().size();
  }
  subset.values.resize(total, rows.values.cols());
  subset.times.resize(total);
  int row = 0;
  for (size_t s = 0; s < names.size(); ++s) {
    const RowRange& range = from[s];
    subset.values.middleRows(row, range.size()) = rows.values.middleRows(range.start, range.size());
    subset.times.segment(row, range.size()) = rows.times.segment(range.start, range.size());
    subset.sequenceNames.push_back(names[s]);
    subset.ranges.push_back({row, row + range.size()});
    row += range.size();
  }
  return subset;
}

Cmu35Gplvm59Split cmu35Gplvm59Split(const std::vector<Sequence>& train,
                                    const std::vector<Sequence>& test) {
  if (train.size() != 31)
    throw std::invalid_argument("cmu35Gplvm59Split: expected the 31 training sequences, got " +
                                std::to_string(train.size()));
  const Sequence* walk29 = nullptr;
  for (const Sequence& sequence : test)
    if (sequence.name == "35_29") walk29 = &sequence;
  if (walk29 == nullptr)
    throw std::invalid_argument("cmu35Gplvm59Split: the test set has no sequence '35_29'");
  Cmu35Gplvm59Split split;
  split.train = toGplvm59(train);
  split.test = toGplvm59({*walk29});
  split.test.constantChannelValues = split.train.constantChannelValues;
  return split;
}

namespace {
void checkConstantChannelValues(const Eigen::VectorXd& values) {
  const std::size_t expected = cmu35Gplvm59ConstantChannels().size();
  if (values.size() != static_cast<Eigen::Index>(expected))
    throw std::invalid_argument("fromGplvm59: expected " + std::to_string(expected) +
                                " constant channel values, got " + std::to_string(values.size()));
}
}  // namespace

Cmu35RootIntegral::Cmu35RootIntegral(const Cmu35RootState& state)
    : x(state.x),
      z(state.z),
      sinRy(std::sin(state.ryDegrees * kDegreesToRadians)),
      cosRy(std::cos(state.ryDegrees * kDegreesToRadians)) {}

void fromGplvm59Row(const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& row,
                    const Eigen::VectorXd& constantChannelValues, Cmu35RootIntegral& root,
                    Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> raw) {
  const std::vector<int>& angles = cmu35Gplvm59AngleChannels();
  const std::vector<int>& constants = cmu35Gplvm59ConstantChannels();
  if (row.size() != kCmu35Gplvm59Columns || raw.size() != kCmu35RawChannels)
    throw std::invalid_argument("fromGplvm59Row: a row of " + std::to_string(row.size()) +
                                " values into " + std::to_string(raw.size()) +
                                " channels, expected 59 into 62");
  checkConstantChannelValues(constantChannelValues);
  root.x -= row(kDx);
  root.z -= row(kDz);
  root.sinRy -= row(kDsinRy);
  root.cosRy -= row(kDcosRy);
  raw(kTx) = root.x;
  raw(kTy) = row(kY);
  raw(kTz) = root.z;
  raw(kRx) = std::atan2(row(kSinRx), row(kCosRx)) * kRadiansToDegrees;
  raw(kRy) = std::atan2(root.sinRy, root.cosRy) * kRadiansToDegrees;
  raw(kRz) = std::atan2(row(kSinRz), row(kCosRz)) * kRadiansToDegrees;
  for (size_t j = 0; j < angles.size(); ++j)
    raw(angles[j]) = row(static_cast<Eigen::Index>(j)) * kRadiansToDegrees;
  for (size_t k = 0; k < constants.size(); ++k)
    raw(constants[k]) = constantChannelValues(static_cast<Eigen::Index>(k));
}

Eigen::MatrixXd fromGplvm59(const Eigen::MatrixXd& rows,
                            const Eigen::VectorXd& constantChannelValues,
                            const Cmu35RootState& initial) {
  if (rows.cols() != kCmu35Gplvm59Columns)
    throw std::invalid_argument("fromGplvm59: rows have " + std::to_string(rows.cols()) +
                                " columns, expected 59");
  checkConstantChannelValues(constantChannelValues);
  Eigen::MatrixXd raw(rows.rows(), kCmu35RawChannels);
  Cmu35RootIntegral root(initial);
  for (Eigen::Index t = 0; t < rows.rows(); ++t)
    fromGplvm59Row(rows.row(t), constantChannelValues, root, raw.row(t));
  return raw;
}

Eigen::MatrixXd ColumnNormalisation::normalise(const Eigen::MatrixXd& values) const {
  if (values.cols() != bias.size())
    throw std::invalid_argument("ColumnNormalisation::normalise: " + std::to_string(values.cols()) +
                                " columns, the normalisation has " + std::to_string(bias.size()));
  return ((values.rowwise() - bias).array().rowwise() * scale.array()).matrix();
}

Eigen::MatrixXd ColumnNormalisation::denormalise(const Eigen::MatrixXd& values) const {
  if (values.cols() != bias.size())
    throw std::invalid_argument(
        "ColumnNormalisation::denormalise: " + std::to_string(values.cols()) +
        " columns, the normalisation has " + std::to_string(bias.size()));
  return ((values.array().rowwise() / scale.array()).matrix().rowwise() + bias);
}

ColumnNormalisation columnNormalisation(const Eigen::MatrixXd& values) {
  if (values.rows() < 2)
    throw std::invalid_argument("columnNormalisation: at least 2 rows are needed");
  ColumnNormalisation result;
  result.bias = values.colwise().mean();
  const Eigen::MatrixXd centred = values.rowwise() - result.bias;
  const Eigen::RowVectorXd variance =
      centred.colwise().squaredNorm() / static_cast<double>(values.rows() - 1);
  result.scale.resize(values.cols());
  for (Eigen::Index c = 0; c < values.cols(); ++c)
    result.scale(c) = variance(c) > 0.0 ? 1.0 / std::sqrt(variance(c)) : 1.0;
  return result;
}

}  // namespace motionlab
