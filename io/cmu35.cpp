// Loading the bundled CMU subject-35 walk/jog benchmark (see cmu35.h).
#include "io/cmu35.h"

#include <cmath>
#include <memory>
#include <utility>

#include "io/asf_amc.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/number_format.h"
#include "io/parse_error.h"

namespace motionlab {

namespace {

constexpr double kMaxPlausibleChannelValue = 1e6;

struct ExpectedTrial {
  const char* name;
  int rows;  // frames at 30 fps, SOURCE.md
};

// The benchmark's trials in its order with their row counts (SOURCE.md).
const std::vector<ExpectedTrial>& expectedTrainTrials() {
  static const std::vector<ExpectedTrial> trials = {
      {"35_01", 90},  {"35_02", 102}, {"35_03", 107}, {"35_04", 109}, {"35_05", 107},
      {"35_06", 110}, {"35_07", 90},  {"35_08", 114}, {"35_09", 96},  {"35_10", 108},
      {"35_11", 97},  {"35_12", 100}, {"35_13", 114}, {"35_14", 103}, {"35_15", 102},
      {"35_16", 111}, {"35_17", 42},  {"35_19", 40},  {"35_20", 41},  {"35_21", 41},
      {"35_22", 42},  {"35_23", 41},  {"35_24", 38},  {"35_25", 42},  {"35_26", 35},
      {"35_28", 105}, {"35_30", 103}, {"35_31", 106}, {"35_32", 98},  {"35_33", 106},
      {"35_34", 104}};
  return trials;
}

const std::vector<ExpectedTrial>& expectedTestTrials() {
  static const std::vector<ExpectedTrial> trials = {{"35_18", 44}, {"35_29", 125}};
  return trials;
}

// Trials 17–26 are jogs, the others (01–16, 28–34) walks.
std::string activityOf(const std::string& trial) {
  const int number = std::stoi(trial.substr(3));
  return number >= 17 && number <= 26 ? "jog" : "walk";
}

std::string describe(const std::vector<std::pair<std::string, int>>& trials) {
  std::string text;
  for (const auto& [name, rows] : trials) {
    if (!text.empty()) text += ", ";
    text += name + " (" + std::to_string(rows) + ")";
  }
  return text.empty() ? "none" : text;
}

// Reads one raw CSV (trial column + the 62 channels), checks its channel names against the
// skeleton's and its trials against the expected list, and splits it into sequences.
std::vector<Sequence> readRawCsv(const std::string& path,
                                 const std::vector<std::string>& channelNames,
                                 const std::vector<ExpectedTrial>& expected,
                                 const std::string& role) {
  const CsvTable table = readCsv(path, 1);
  if (table.textColumnNames[0] != "trial")
    throw ParseError(path, 1,
                     "first column is '" + table.textColumnNames[0] + "', expected 'trial'");
  const std::vector<std::string> numeric = table.numericColumns();
  if (numeric.size() != channelNames.size())
    throw ParseError(path, 1,
                     "header has " + std::to_string(numeric.size()) +
                         " channel columns, 35.asf defines " + std::to_string(channelNames.size()));
  for (size_t c = 0; c < numeric.size(); ++c)
    if (numeric[c] != channelNames[c])
      throw ParseError(path, 1,
                       "channel column " + std::to_string(c + 1) + " is '" + numeric[c] +
                           "', but channel " + std::to_string(c + 1) + " of 35.asf is '" +
                           channelNames[c] + "'");

  // The channels are angles in degrees and positions in the skeleton's length units: a value
  // beyond a million is damage (1e308 would overflow every model's statistics), named here
  // rather than failing inside a model or being dropped as a "constant" channel.
  for (Eigen::Index r = 0; r < table.values.rows(); ++r)
    for (Eigen::Index c = 0; c < table.values.cols(); ++c)
      if (std::abs(table.values(r, c)) > kMaxPlausibleChannelValue)
        throw ParseError(path, static_cast<int>(r) + 2,
                         "column '" + numeric[static_cast<size_t>(c)] + "' holds " +
                             formatShortest(table.values(r, c)) +
                             ", not a plausible motion channel value (|value| > 1e6; corrupted "
                             "data file?)");

  // Split into runs of equal trial names, keeping the order of first appearance.
  std::vector<std::pair<std::string, int>> runs;   // name, first row
  std::vector<std::pair<std::string, int>> found;  // name, row count
  for (size_t r = 0; r < table.text.size(); ++r) {
    const std::string& trial = table.text[r][0];
    if (!runs.empty() && runs.back().first == trial) {
      ++found.back().second;
      continue;
    }
    for (const auto& run : runs)
      if (run.first == trial)
        throw ParseError(path, static_cast<int>(r) + 2,
                         "rows of trial '" + trial + "' resume after trial '" + runs.back().first +
                             "'; the rows of each trial must be contiguous (corrupted data file?)");
    runs.emplace_back(trial, static_cast<int>(r));
    found.emplace_back(trial, 1);
  }

  bool matches = found.size() == expected.size();
  for (size_t k = 0; matches && k < expected.size(); ++k)
    matches = found[k].first == expected[k].name && found[k].second == expected[k].rows;
  if (!matches) {
    std::vector<std::pair<std::string, int>> wanted;
    for (const ExpectedTrial& trial : expected) wanted.emplace_back(trial.name, trial.rows);
    throw ParseError(
        path, 0,
        "the " + role + " trials (rows) are " + describe(found) + "; the CMU-35 benchmark needs " +
            describe(wanted) +
            " in that order. The installed benchmark data are corrupted or incomplete.");
  }

  std::vector<Sequence> sequences;
  for (size_t k = 0; k < runs.size(); ++k) {
    Sequence sequence;
    sequence.name = runs[k].first;
    sequence.frames = table.values.middleRows(runs[k].second, found[k].second);
    sequence.labels = {activityOf(sequence.name), role};
    sequences.push_back(std::move(sequence));
  }
  return sequences;
}

void readTaylorScaleBias(const std::string& path, Eigen::VectorXd& scale, Eigen::VectorXd& bias) {
  const CsvTable table = readCsv(path, 1);
  constexpr Eigen::Index kEntries = 59;
  if (table.values.cols() != kEntries)
    throw ParseError(path, 1,
                     "expected 59 value columns after the row name, found " +
                         std::to_string(table.values.cols()));
  if (table.values.rows() != 2)
    throw ParseError(
        path, 0,
        "expected two rows, 'scale' and 'bias'; found " + std::to_string(table.values.rows()));
  const std::string& first = table.text[0][0];
  const std::string& second = table.text[1][0];
  int scaleRow = 0;
  if (first == "bias" && second == "scale")
    scaleRow = 1;
  else if (!(first == "scale" && second == "bias"))
    throw ParseError(path, 2,
                     "rows are named '" + first + "' and '" + second +
                         "'; expected one row 'scale' and one row 'bias'");
  const int biasRow = 1 - scaleRow;
  scale = table.values.row(scaleRow).transpose();
  bias = table.values.row(biasRow).transpose();
  for (Eigen::Index k = 0; k < kEntries; ++k)
    if (!(scale(k) > 0.0))
      throw ParseError(path, scaleRow + 2,
                       "scale entry " + std::to_string(k + 1) + " is " + std::to_string(scale(k)) +
                           ", not positive");
}

}  // namespace

Cmu35Benchmark loadCmu35(const std::string& dataDirectory) {
  const std::string directory =
      dataDirectory.empty() ? bundledDataDirectory() + "/cmu35" : dataDirectory;
  Cmu35Benchmark benchmark;
  benchmark.skeleton = readAsf(directory + "/35.asf");
  benchmark.channelNames = benchmark.skeleton.channelNames();
  benchmark.train = readRawCsv(directory + "/cmu35WalkJog_train_raw62.csv", benchmark.channelNames,
                               expectedTrainTrials(), "train");
  benchmark.test = readRawCsv(directory + "/cmu35WalkJog_test_raw62.csv", benchmark.channelNames,
                              expectedTestTrials(), "test");
  readTaylorScaleBias(directory + "/cmu35TaylorScaleBias.csv", benchmark.taylorScale,
                      benchmark.taylorBias);
  return benchmark;
}

Dataset cmu35Dataset(const Cmu35Benchmark& benchmark) {
  Dataset dataset;
  dataset.name = "cmu35";
  dataset.channelNames = benchmark.channelNames;
  dataset.frameRate = 30.0;
  dataset.sequences = benchmark.train;
  dataset.sequences.insert(dataset.sequences.end(), benchmark.test.begin(), benchmark.test.end());
  dataset.skeleton = std::make_shared<const SkeletonVariant>(benchmark.skeleton);
  dataset.description =
      "CMU motion capture subject 35, walk/jog benchmark (Lawrence's cmu35WalkJog): 31 training "
      "trials and "
      "2 test trials (35_18 jog, 35_29 walk), 62 raw channels at 30 fps (every 4th frame of the "
      "120 fps "
      "capture), rotations in degrees. Data from mocap.cs.cmu.edu (NSF EIA-0196217).";
  dataset.validate();
  return dataset;
}

}  // namespace motionlab
