// Writing 59-dim CMU-35 rows made by a model as CSV, AMC or BVH (see cmu35_export.h).
#include "io/cmu35_export.h"

#include <filesystem>
#include <stdexcept>

#include "core/motion/skeleton_conversion.h"
#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/csv.h"

namespace motionlab {

Cmu35Trial findCmu35Trial(const Cmu35Benchmark& benchmark, const Cmu35Gplvm59Split& split,
                          const std::string& name) {
  Cmu35Trial trial;
  trial.name = name;
  for (const Cmu35Gplvm59* part : {&split.train, &split.test})
    for (size_t s = 0; s < part->sequenceNames.size(); ++s)
      if (part->sequenceNames[s] == name) {
        trial.split = part;
        trial.index = s;
        trial.range = part->ranges[s];
      }
  for (const auto* list : {&benchmark.train, &benchmark.test})
    for (const Sequence& sequence : *list)
      if (sequence.name == name) trial.raw = &sequence;
  if (trial.split == nullptr || trial.raw == nullptr) {
    std::string names;
    for (const Cmu35Gplvm59* part : {&split.train, &split.test})
      for (const std::string& known : part->sequenceNames)
        names += (names.empty() ? "" : " ") + known;
    throw std::invalid_argument("cmu35 has no trial '" + name +
                                "' (trials with 59-dim rows: " + names + ")");
  }
  return trial;
}

Cmu35RootState cmu35RootBefore(const Cmu35Trial& trial) {
  const std::vector<std::string>& names = cmu35RawChannelNames();
  auto channel = [&](const std::string& name) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<Eigen::Index>(i);
    throw std::logic_error("no raw channel " + name);
  };
  if (trial.raw == nullptr || trial.raw->frames.rows() == 0)
    throw std::invalid_argument("trial '" + trial.name + "' has no raw frames");
  Cmu35RootState initial;
  initial.x = trial.raw->frames(0, channel("root.TX"));
  initial.z = trial.raw->frames(0, channel("root.TZ"));
  initial.ryDegrees = trial.raw->frames(0, channel("root.RY"));
  return initial;
}

void writeCmu35Motion(const std::string& path, const Cmu35Benchmark& benchmark,
                      const Cmu35Trial& trial, const Eigen::MatrixXd& precedingRows,
                      const Eigen::MatrixXd& newRows) {
  const std::string type = std::filesystem::path(path).extension().string();
  if (type != ".bvh" && type != ".amc" && type != ".csv")
    throw std::invalid_argument("'" + path + "': the output must end in .bvh, .amc or .csv");
  if (newRows.cols() != kCmu35Gplvm59Columns ||
      (precedingRows.size() > 0 && precedingRows.cols() != kCmu35Gplvm59Columns))
    throw std::invalid_argument("motion rows must have 59 columns");
  if (!newRows.allFinite()) throw std::invalid_argument("motion rows hold NaN or infinite values");
  Eigen::MatrixXd all(precedingRows.rows() + newRows.rows(), kCmu35Gplvm59Columns);
  if (precedingRows.rows() > 0) all.topRows(precedingRows.rows()) = precedingRows;
  all.bottomRows(newRows.rows()) = newRows;
  const std::vector<std::string>& names = cmu35RawChannelNames();
  const Eigen::MatrixXd raw62 =
      fromGplvm59(all, trial.split->constantChannelValues, cmu35RootBefore(trial))
          .bottomRows(newRows.rows());
  if (type == ".csv") {
    writeCsvFile(path, names, raw62);
  } else if (type == ".amc") {
    writeAmcFile(path, benchmark.skeleton, raw62);
  } else {
    BvhConversion converted = asfToBvh(benchmark.skeleton, raw62);
    writeBvhFile(path,
                 BvhMotion{std::move(converted.skeleton), std::move(converted.frames), 1.0 / 30.0});
  }
}

void writeCmu35BlockPrediction(const std::string& path, const Cmu35Gplvm59& rows,
                               const std::vector<int>& columns, const Eigen::MatrixXd& predicted) {
  std::vector<std::string> names;
  for (int column : columns) names.push_back(rows.columnNames.at(static_cast<size_t>(column)));
  writeCsvFile(path, names, predicted);
}

}  // namespace motionlab
