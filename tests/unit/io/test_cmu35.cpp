// Unit tests of the bundled CMU-35 benchmark and its 59-dim representation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "core/motion/cmu35_representation.h"
#include "io/asf_amc.h"
#include "io/cmu35.h"
#include "io/parse_error.h"

using namespace motionlab;

namespace {

namespace fs = std::filesystem;

std::string cmu35Directory() { return std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35"; }

// Loaded once: the benchmark is ~1.5 MB of text.
const Cmu35Benchmark& benchmark() {
  static const Cmu35Benchmark loaded = loadCmu35(cmu35Directory());
  return loaded;
}

// The raw CSV as plain strings and numbers, read without io/csv (an independent reading).
struct RawCsv {
  std::vector<std::string> header;
  std::vector<std::string> trial;
  std::vector<std::vector<double>> values;
};

std::vector<std::string> splitComma(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  return cells;
}

RawCsv readRawIndependently(const std::string& file) {
  std::ifstream in(cmu35Directory() + "/" + file);
  RawCsv raw;
  std::string line;
  std::getline(in, line);
  raw.header = splitComma(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitComma(line);
    raw.trial.push_back(cells[0]);
    std::vector<double> row;
    for (size_t c = 1; c < cells.size(); ++c) row.push_back(std::stod(cells[c]));
    raw.values.push_back(row);
  }
  return raw;
}

double radians(double degrees) { return degrees * kPi / 180.0; }

// Folds an angle in degrees into [-90, 90] the way asin(sin(.)) does, computed without it.
double foldDegrees(double degrees) {
  double a = std::fmod(degrees, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  if (a > 90.0) return 180.0 - a;
  if (a < -90.0) return -180.0 - a;
  return a;
}

class Cmu35TempDir {
 public:
  Cmu35TempDir() {
    std::random_device device;
    path_ = fs::temp_directory_path() /
            ("motionlab_cmu35_test_" + std::to_string(device()) + std::to_string(device()));
    fs::create_directories(path_);
    for (const char* name : {"35.asf", "cmu35WalkJog_train_raw62.csv",
                             "cmu35WalkJog_test_raw62.csv", "cmu35TaylorScaleBias.csv"})
      fs::copy_file(fs::path(cmu35Directory()) / name, path_ / name);
  }
  ~Cmu35TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  Cmu35TempDir(const Cmu35TempDir&) = delete;
  Cmu35TempDir& operator=(const Cmu35TempDir&) = delete;
  std::string path() const { return path_.string(); }
  std::vector<std::string> lines(const std::string& name) const {
    std::ifstream in(path_ / name);
    std::vector<std::string> result;
    std::string line;
    while (std::getline(in, line)) result.push_back(line);
    return result;
  }
  void write(const std::string& name, const std::vector<std::string>& lines) const {
    std::ofstream out(path_ / name, std::ios::trunc);
    for (const std::string& line : lines) out << line << '\n';
  }

 private:
  fs::path path_;
};

// Loads from `dir` expecting a ParseError whose message holds every one of `parts`.
void expectLoadFails(const Cmu35TempDir& dir, const std::vector<std::string>& parts) {
  try {
    loadCmu35(dir.path());
    ADD_FAILURE() << "expected ParseError";
  } catch (const ParseError& error) {
    for (const std::string& part : parts)
      EXPECT_NE(std::string(error.what()).find(part), std::string::npos)
          << error.what() << "\n  lacks: " << part;
  }
}

const std::vector<std::pair<std::string, int>> kTrainTrials = {
    {"35_01", 90},  {"35_02", 102}, {"35_03", 107}, {"35_04", 109}, {"35_05", 107}, {"35_06", 110},
    {"35_07", 90},  {"35_08", 114}, {"35_09", 96},  {"35_10", 108}, {"35_11", 97},  {"35_12", 100},
    {"35_13", 114}, {"35_14", 103}, {"35_15", 102}, {"35_16", 111}, {"35_17", 42},  {"35_19", 40},
    {"35_20", 41},  {"35_21", 41},  {"35_22", 42},  {"35_23", 41},  {"35_24", 38},  {"35_25", 42},
    {"35_26", 35},  {"35_28", 105}, {"35_30", 103}, {"35_31", 106}, {"35_32", 98},  {"35_33", 106},
    {"35_34", 104}};

}  // namespace

TEST(Cmu35, LoadsTheBundledBenchmark) {
  const Cmu35Benchmark& b = benchmark();
  ASSERT_EQ(b.train.size(), 31u);
  for (size_t k = 0; k < kTrainTrials.size(); ++k) {
    const Sequence& s = b.train[k];
    EXPECT_EQ(s.name, kTrainTrials[k].first);
    EXPECT_EQ(s.frames.rows(), kTrainTrials[k].second) << s.name;
    EXPECT_EQ(s.frames.cols(), 62);
    const int number = std::stoi(s.name.substr(3));
    const std::string activity = (number >= 17 && number <= 26) ? "jog" : "walk";
    EXPECT_EQ(s.labels, (std::vector<std::string>{activity, "train"})) << s.name;
  }
  ASSERT_EQ(b.test.size(), 2u);
  EXPECT_EQ(b.test[0].name, "35_18");
  EXPECT_EQ(b.test[0].frames.rows(), 44);
  EXPECT_EQ(b.test[0].labels, (std::vector<std::string>{"jog", "test"}));
  EXPECT_EQ(b.test[1].name, "35_29");
  EXPECT_EQ(b.test[1].frames.rows(), 125);
  EXPECT_EQ(b.test[1].labels, (std::vector<std::string>{"walk", "test"}));

  // Channel names: CSV header == 35.asf == the core's list == channel_names_62.txt.
  EXPECT_EQ(b.channelNames, b.skeleton.channelNames());
  EXPECT_EQ(b.channelNames, cmu35RawChannelNames());
  ASSERT_EQ(b.channelNames.size(), 62u);
  EXPECT_EQ(b.channelNames[0], "root.TX");
  EXPECT_EQ(b.channelNames[6], "lfemur.rx");
  std::ifstream names(cmu35Directory() + "/channel_names_62.txt");
  int index = 0;
  std::string name;
  size_t count = 0;
  while (names >> index >> name) {
    ASSERT_LE(static_cast<size_t>(index), b.channelNames.size());
    EXPECT_EQ(b.channelNames[static_cast<size_t>(index - 1)], name);
    ++count;
  }
  EXPECT_EQ(count, 62u);

  // Spot values straight from the CSV text.
  const RawCsv raw = readRawIndependently("cmu35WalkJog_train_raw62.csv");
  EXPECT_EQ(raw.header[0], "trial");
  EXPECT_EQ(b.train[0].frames(0, 0), raw.values[0][0]);
  EXPECT_EQ(b.train[30].frames(103, 61), raw.values.back()[61]);
  ASSERT_EQ(b.taylorScale.size(), 59);
  ASSERT_EQ(b.taylorBias.size(), 59);
  EXPECT_EQ(b.taylorScale(0), 0.6705538217127629);
  EXPECT_EQ(b.taylorScale(58), 0.14399312548133095);
  EXPECT_EQ(b.taylorBias(0), 0.9693235939714431);
  EXPECT_EQ(b.taylorBias(58), -5.105995868456879);
}

TEST(Cmu35, DatasetHas33SequencesAt30FpsWithTheAsfSkeleton) {
  const Dataset dataset = cmu35Dataset(benchmark());
  EXPECT_EQ(dataset.sequences.size(), 33u);
  EXPECT_EQ(dataset.dimension(), 62);
  EXPECT_EQ(dataset.frameRate, 30.0);
  EXPECT_EQ(dataset.totalFrames(), 2644 + 169);
  EXPECT_EQ(dataset.sequences[31].name, "35_18");
  EXPECT_EQ(dataset.sequences[32].name, "35_29");
  ASSERT_TRUE(dataset.skeleton);
  const auto* asf = std::get_if<AsfSkeleton>(dataset.skeleton.get());
  ASSERT_NE(asf, nullptr);
  EXPECT_EQ(asf->channelCount(), 62);
  EXPECT_EQ(asf->bones.size(), benchmark().skeleton.bones.size());
  EXPECT_NO_THROW(dataset.validate());
}

TEST(Cmu35, CorruptedInstallsGiveClearErrors) {
  const std::string train = "cmu35WalkJog_train_raw62.csv";
  const std::string test = "cmu35WalkJog_test_raw62.csv";
  {  // a trial's rows lost
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines(train);
    lines.erase(lines.begin() + 421, lines.begin() + 431);  // rows 420..429, all of 35_05
    dir.write(train, lines);
    expectLoadFails(dir, {train, "corrupted", "35_05 (97)", "35_05 (107)"});
  }
  {  // the file cut short (last trial missing)
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines(train);
    lines.resize(lines.size() - 104);
    dir.write(train, lines);
    expectLoadFails(dir, {train, "corrupted"});
  }
  {  // a trial renamed
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines(test);
    for (std::string& line : lines)
      if (line.rfind("35_18,", 0) == 0) line.replace(0, 5, "35_27");
    dir.write(test, lines);
    expectLoadFails(dir, {test, "35_27 (44)", "35_18 (44)"});
  }
  {  // rows of two trials interleaved
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines(train);
    std::swap(lines[50], lines[150]);  // a 35_02 row inside 35_01 and vice versa
    dir.write(train, lines);
    expectLoadFails(dir, {train + ":52:", "'35_01' resume after trial '35_02'"});
  }
  {  // a channel column renamed
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines(train);
    lines[0].replace(lines[0].find("root.RY"), 7, "root.QQ");
    dir.write(train, lines);
    expectLoadFails(dir, {train + ":1:", "'root.QQ'", "'root.RY'"});
  }
  {  // a number damaged
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines(test);
    lines[7] += "x";
    dir.write(test, lines);
    expectLoadFails(dir, {test + ":8:", "not a number"});
  }
  {  // Taylor's file without its bias row
    Cmu35TempDir dir;
    std::vector<std::string> lines = dir.lines("cmu35TaylorScaleBias.csv");
    lines.pop_back();
    dir.write("cmu35TaylorScaleBias.csv", lines);
    expectLoadFails(dir, {"cmu35TaylorScaleBias.csv", "'scale' and 'bias'"});
  }
  {  // a file missing
    Cmu35TempDir dir;
    fs::remove(fs::path(dir.path()) / test);
    expectLoadFails(dir, {test, "cannot open"});
  }
}

TEST(Cmu35, Gplvm59SplitHasTheBenchmarkSizesAndSequenceEnds) {
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark().train, benchmark().test);
  EXPECT_EQ(split.train.values.rows(), 2613);
  EXPECT_EQ(split.train.values.cols(), 59);
  EXPECT_EQ(split.test.values.rows(), 124);
  EXPECT_EQ(split.test.values.cols(), 59);
  ASSERT_EQ(split.train.ranges.size(), 31u);
  ASSERT_EQ(split.train.sequenceNames.size(), 31u);
  int cumulative = 0;
  for (size_t k = 0; k < kTrainTrials.size(); ++k) {
    cumulative += kTrainTrials[k].second;
    // VGPDS bookkeeping: the end of sequence k (1-based ordinal) is cumsum(lengths) - ordinal.
    EXPECT_EQ(split.train.ranges[k].end, cumulative - static_cast<int>(k + 1))
        << kTrainTrials[k].first;
    EXPECT_EQ(split.train.ranges[k].size(), kTrainTrials[k].second - 1);
    EXPECT_EQ(split.train.sequenceNames[k], kTrainTrials[k].first);
    EXPECT_EQ(split.train.times(split.train.ranges[k].start), 0.0);
    EXPECT_NEAR(split.train.times(split.train.ranges[k].end - 1),
                (kTrainTrials[k].second - 2) * 0.05, 1e-12);
  }
  EXPECT_EQ(split.train.ranges.front().start, 0);
  ASSERT_EQ(split.test.sequenceNames, (std::vector<std::string>{"35_29"}));
  EXPECT_EQ(split.test.ranges[0].start, 0);
  EXPECT_EQ(split.test.ranges[0].end, 124);
  for (int t = 0; t < 124; ++t) EXPECT_NEAR(split.test.times(t), t * 0.05, 1e-12);

  // Column names as shipped in cmu35gplvm_columns_59.txt.
  std::ifstream columns(cmu35Directory() + "/cmu35gplvm_columns_59.txt");
  std::vector<std::string> expected;
  int index = 0;
  std::string name;
  while (columns >> index >> name) expected.push_back(name);
  EXPECT_EQ(split.train.columnNames, expected);
  EXPECT_EQ(cmu35Gplvm59ColumnNames(), expected);

  // The restoration values: the training means of the constant channels.
  ASSERT_EQ(split.train.constantChannelValues.size(), 6);
  EXPECT_EQ(split.test.constantChannelValues, split.train.constantChannelValues);
  for (const int k : {0, 1, 3, 4}) EXPECT_LT(std::abs(split.train.constantChannelValues(k)), 1e-12);
  EXPECT_NEAR(split.train.constantChannelValues(2), 7.12502, 1e-12);
  EXPECT_NEAR(split.train.constantChannelValues(5), 7.12502, 1e-12);

  // Leg and body blocks.
  EXPECT_EQ(legIndices(), (std::vector<int>{7, 8, 9, 10, 11, 12, 13}));
  const std::vector<int> body = bodyIndices();
  ASSERT_EQ(body.size(), 30u);
  EXPECT_EQ(body.front(), 20);
  EXPECT_EQ(body.back(), 49);
  EXPECT_EQ(expected[7], "ang:rfemur.rx");
  EXPECT_EQ(expected[13], "ang:rtoes.rx");
  EXPECT_EQ(expected[20], "ang:thorax.rx");
  EXPECT_EQ(expected[49], "ang:rthumb.rz");
}

// The 22 walks of the training split as rows of their own (a walk model's training data):
// every row, time and range is the split's own, in the order asked for.
TEST(Cmu35, RowsOfSequencesKeepsEachSequencesRowsAndTimes) {
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark().train, benchmark().test);
  std::vector<std::string> walks;
  for (const Sequence& walk : sequencesLabelled(split.train, benchmark().train, "walk"))
    walks.push_back(walk.name);
  ASSERT_EQ(walks.size(), 22u);
  EXPECT_EQ(std::find(walks.begin(), walks.end(), "35_17"), walks.end());  // a jog
  const Cmu35Gplvm59 rows = rowsOfSequences(split.train, walks);
  ASSERT_EQ(rows.sequenceNames, walks);
  ASSERT_EQ(rows.ranges.size(), 22u);
  int expectedRows = 0;
  for (size_t s = 0; s < walks.size(); ++s) {
    const size_t k = static_cast<size_t>(
        std::find(split.train.sequenceNames.begin(), split.train.sequenceNames.end(), walks[s]) -
        split.train.sequenceNames.begin());
    const RowRange& from = split.train.ranges[k];
    const RowRange& to = rows.ranges[s];
    EXPECT_EQ(to.start, expectedRows) << walks[s];
    ASSERT_EQ(to.size(), from.size()) << walks[s];
    EXPECT_EQ(rows.values.middleRows(to.start, to.size()),
              split.train.values.middleRows(from.start, from.size()))
        << walks[s];
    EXPECT_EQ(rows.times.segment(to.start, to.size()),
              split.train.times.segment(from.start, from.size()))
        << walks[s];
    expectedRows += to.size();
  }
  EXPECT_EQ(rows.values.rows(), expectedRows);
  EXPECT_EQ(rows.columnNames, split.train.columnNames);
  EXPECT_EQ(rows.constantChannelValues, split.train.constantChannelValues);
  // Another order gives the rows in that order.
  const Cmu35Gplvm59 two = rowsOfSequences(split.train, {"35_02", "35_01"});
  EXPECT_EQ(
      two.values.topRows(two.ranges[0].size()),
      split.train.values.middleRows(split.train.ranges[1].start, split.train.ranges[1].size()));
  EXPECT_THROW(rowsOfSequences(split.train, {"35_01", "35_99"}), std::invalid_argument);
  EXPECT_THROW(rowsOfSequences(split.train, {}), std::invalid_argument);
}

TEST(Cmu35, Gplvm59RowsMatchHandComputedEntries) {
  const RawCsv train = readRawIndependently("cmu35WalkJog_train_raw62.csv");
  const RawCsv test = readRawIndependently("cmu35WalkJog_test_raw62.csv");
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark().train, benchmark().test);
  const Eigen::MatrixXd& y = split.train.values;
  constexpr double tol = 1e-14;

  // Row 0 = frame 2 of 35_01 (raw rows 0 and 1).
  const std::vector<double>& p = train.values[0];
  const std::vector<double>& c = train.values[1];
  EXPECT_NEAR(y(0, 0), radians(c[6]), tol);    // lfemur.rx (well inside +-90)
  EXPECT_NEAR(y(0, 31), radians(c[37]), tol);  // head.rz, channel 38
  EXPECT_NEAR(y(0, 32), radians(c[40]), tol);  // lhumerus.rx, channel 41 (after the clavicle)
  EXPECT_NEAR(y(0, 39), radians(c[48]), tol);  // lthumb.rx, channel 49 (after lfingers)
  EXPECT_NEAR(y(0, 49), radians(c[61]), tol);  // rthumb.rz, channel 62
  EXPECT_NEAR(y(0, 50), p[0] - c[0], tol);     // dX: previous minus current
  EXPECT_NEAR(y(0, 51), p[2] - c[2], tol);     // dZ
  EXPECT_EQ(y(0, 52), c[1]);                   // Y
  EXPECT_NEAR(y(0, 53), std::sin(radians(c[3])), tol);
  EXPECT_NEAR(y(0, 54), std::sin(radians(c[5])), tol);
  EXPECT_NEAR(y(0, 55), std::sin(radians(p[4])) - std::sin(radians(c[4])), tol);
  EXPECT_NEAR(y(0, 56), std::cos(radians(c[3])), tol);
  EXPECT_NEAR(y(0, 57), std::cos(radians(c[5])), tol);
  EXPECT_NEAR(y(0, 58), std::cos(radians(p[4])) - std::cos(radians(c[4])), tol);

  // Row 89 is the first row of 35_02 (raw rows 90, 91): no differencing across sequences.
  EXPECT_NEAR(y(89, 50), train.values[90][0] - train.values[91][0], tol);
  EXPECT_NEAR(y(88, 50), train.values[88][0] - train.values[89][0], tol);

  // A folded angle: the largest ltibia.rx (channel 10, column 3) beyond 90 degrees.
  size_t worst = 0;
  for (size_t r = 0; r < train.values.size(); ++r)
    if (train.values[r][9] > train.values[worst][9]) worst = r;
  ASSERT_GT(train.values[worst][9], 100.0);
  ASSERT_EQ(train.trial[worst], train.trial[worst - 1]);  // not a sequence's first frame
  // Row index of raw row `worst`: raw row minus the ordinal of its sequence (1-based).
  int ordinal = 0;
  for (size_t r = 0; r <= worst; ++r)
    if (r == 0 || train.trial[r] != train.trial[r - 1]) ++ordinal;
  const int row = static_cast<int>(worst) - ordinal;
  EXPECT_NEAR(y(row, 3), radians(180.0 - train.values[worst][9]), 1e-13);

  // rhand.rz (channel 59, column 47) reaches -326.75 degrees: folded to +33.25.
  size_t lowest = 0;
  for (size_t r = 0; r < train.values.size(); ++r)
    if (train.values[r][58] < train.values[lowest][58]) lowest = r;
  ASSERT_LT(train.values[lowest][58], -300.0);
  ordinal = 0;
  for (size_t r = 0; r <= lowest; ++r)
    if (r == 0 || train.trial[r] != train.trial[r - 1]) ++ordinal;
  ASSERT_EQ(train.trial[lowest], train.trial[lowest - 1]);
  EXPECT_NEAR(y(static_cast<int>(lowest) - ordinal, 47), radians(train.values[lowest][58] + 360.0),
              1e-13);

  // Test row 0 = frame 2 of 35_29, i.e. raw test rows 45 and 44 (35_18 fills rows 0..43).
  ASSERT_EQ(test.trial[44], "35_29");
  ASSERT_EQ(test.trial[43], "35_18");
  const Eigen::MatrixXd& t = split.test.values;
  EXPECT_NEAR(t(0, 10), radians(test.values[45][16]), tol);  // rtibia.rx
  EXPECT_NEAR(t(0, 50), test.values[44][0] - test.values[45][0], tol);
  EXPECT_NEAR(t(123, 52), test.values[168][1], tol);
  EXPECT_NEAR(t(123, 58),
              std::cos(radians(test.values[167][4])) - std::cos(radians(test.values[168][4])), tol);
}

TEST(Cmu35, Gplvm59InverseRestoresTheChannelsAndTheRootTrajectory) {
  const Cmu35Benchmark& b = benchmark();
  const Cmu35Gplvm59 rep = toGplvm59(b.train);
  const std::vector<int>& angles = cmu35Gplvm59AngleChannels();
  const std::vector<int>& constants = cmu35Gplvm59ConstantChannels();
  ASSERT_EQ(angles.size(), 50u);
  std::map<int, int> beyond90;  // channel -> frames with |angle| > 90
  double worstRoot = 0.0;
  for (size_t k = 0; k < b.train.size(); ++k) {
    const Eigen::MatrixXd& raw = b.train[k].frames;
    const RowRange range = rep.ranges[k];
    const Cmu35RootState initial{raw(0, 0), raw(0, 2), raw(0, 4)};
    const Eigen::MatrixXd back = fromGplvm59(rep.values.middleRows(range.start, range.size()),
                                             rep.constantChannelValues, initial);
    ASSERT_EQ(back.rows(), raw.rows() - 1);
    ASSERT_EQ(back.cols(), 62);
    for (Eigen::Index t = 0; t < back.rows(); ++t) {
      const auto original = raw.row(t + 1);
      // Root trajectory: integrated positions and heading.
      for (const int ch : {0, 2, 3, 4, 5}) {
        EXPECT_NEAR(back(t, ch), original(ch), 1e-9)
            << b.train[k].name << " frame " << t + 1 << " channel " << ch;
        worstRoot = std::max(worstRoot, std::abs(back(t, ch) - original(ch)));
      }
      EXPECT_EQ(back(t, 1), original(1));
      for (const int ch : angles) {
        const double a = original(ch);
        if (std::abs(a) <= 90.0) {
          // asin(sin x) loses about eps / cos(x) near +-90 degrees.
          const double tolerance = 1e-12 + 1e-13 / std::max(std::cos(radians(a)), 1e-6);
          EXPECT_NEAR(back(t, ch), a, tolerance) << b.train[k].name << " channel " << ch;
        } else {
          ++beyond90[ch];
          const double folded = foldDegrees(a);
          EXPECT_NEAR(back(t, ch), folded,
                      1e-12 + 1e-13 / std::max(std::cos(radians(folded)), 1e-6));
          EXPECT_GT(std::abs(back(t, ch) - a), 1e-6);  // information the representation loses
        }
      }
      for (size_t j = 0; j < constants.size(); ++j)
        EXPECT_NEAR(back(t, constants[j]), original(constants[j]), 1e-12);
    }
  }
  // The CMU-35 data do exceed 90 degrees: knees, elbows, shoulder twist, one hand, one thumb.
  for (const char* name : {"ltibia.rx", "rtibia.rx", "lhumerus.rz", "lradius.rx", "lthumb.rz",
                           "rhumerus.rz", "rradius.rx", "rhand.rz"}) {
    const auto it = std::find(cmu35RawChannelNames().begin(), cmu35RawChannelNames().end(), name);
    const int channel = static_cast<int>(it - cmu35RawChannelNames().begin());
    ASSERT_LT(channel, 62) << name;
    EXPECT_EQ(beyond90.count(channel), 1u) << name;
  }
  EXPECT_EQ(beyond90.size(), 8u);
  EXPECT_LT(worstRoot, 1e-9);

  // Default initial state: everything relative to X = Z = RY = 0.
  const Eigen::MatrixXd zeroRows = Eigen::MatrixXd::Zero(3, 59);
  Eigen::MatrixXd rows = zeroRows;
  rows.col(56).setOnes();  // cos RX
  rows.col(57).setOnes();  // cos RZ
  rows(0, 50) = -1.0;      // X goes 0 -> 1
  rows(1, 50) = -2.0;      // -> 3
  rows(2, 51) = 0.5;       // Z -> -0.5
  const double ry = radians(30.0);
  rows(2, 55) = 0.0 - std::sin(ry);
  rows(2, 58) = 1.0 - std::cos(ry);
  const Eigen::MatrixXd back = fromGplvm59(rows, Eigen::VectorXd::Zero(6));
  EXPECT_EQ(back(0, 0), 1.0);
  EXPECT_EQ(back(1, 0), 3.0);
  EXPECT_EQ(back(2, 0), 3.0);
  EXPECT_EQ(back(2, 2), -0.5);
  EXPECT_NEAR(back(1, 4), 0.0, 1e-14);
  EXPECT_NEAR(back(2, 4), 30.0, 1e-12);
}

TEST(Cmu35, RepresentationRejectsBadInput) {
  EXPECT_THROW(toGplvm59({}), std::invalid_argument);
  Sequence narrow{"narrow", Eigen::MatrixXd::Zero(5, 61), {}};
  EXPECT_THROW(toGplvm59({narrow}), std::invalid_argument);
  Sequence single{"single", Eigen::MatrixXd::Zero(1, 62), {}};
  EXPECT_THROW(toGplvm59({single}), std::invalid_argument);
  Sequence nan{"nan", Eigen::MatrixXd::Zero(3, 62), {}};
  nan.frames(1, 7) = std::nan("");
  EXPECT_THROW(toGplvm59({nan}), std::invalid_argument);
  EXPECT_THROW(fromGplvm59(Eigen::MatrixXd::Zero(2, 58), Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
  EXPECT_THROW(fromGplvm59(Eigen::MatrixXd::Zero(2, 59), Eigen::VectorXd::Zero(5)),
               std::invalid_argument);
  const std::vector<Sequence> thirty(benchmark().train.begin(), benchmark().train.begin() + 30);
  EXPECT_THROW(cmu35Gplvm59Split(thirty, benchmark().test), std::invalid_argument);
  EXPECT_THROW(cmu35Gplvm59Split(benchmark().train, {benchmark().test[0]}), std::invalid_argument);
}

TEST(Cmu35, ColumnNormalisationUsesMeanAndSampleStandardDeviation) {
  Eigen::MatrixXd y(4, 3);
  y << 1, 5, 2,  //
      2, 5, 4,   //
      3, 5, 6,   //
      6, 5, 8;
  const ColumnNormalisation n = columnNormalisation(y);
  EXPECT_DOUBLE_EQ(n.bias(0), 3.0);
  EXPECT_DOUBLE_EQ(n.bias(1), 5.0);
  EXPECT_DOUBLE_EQ(n.bias(2), 5.0);
  // Column 0: deviations -2 -1 0 3 -> sum of squares 14, /(N-1) = 14/3.
  EXPECT_DOUBLE_EQ(n.scale(0), 1.0 / std::sqrt(14.0 / 3.0));
  EXPECT_EQ(n.scale(1), 1.0);  // constant column
  EXPECT_DOUBLE_EQ(n.scale(2), 1.0 / std::sqrt(20.0 / 3.0));
  const Eigen::MatrixXd z = n.normalise(y);
  EXPECT_DOUBLE_EQ(z(3, 0), 3.0 * n.scale(0));
  EXPECT_LT((n.denormalise(z) - y).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THROW(columnNormalisation(Eigen::MatrixXd::Zero(1, 3)), std::invalid_argument);
  EXPECT_THROW(n.normalise(Eigen::MatrixXd::Zero(2, 2)), std::invalid_argument);
}

TEST(Cmu35, AmcFilesReproduceTheCsvRowsExactly) {
  const Cmu35Benchmark& b = benchmark();
  std::map<std::string, const Sequence*> byName;
  for (const Sequence& s : b.train) byName[s.name] = &s;
  for (const Sequence& s : b.test) byName[s.name] = &s;
  int checked = 0;
  for (const char* trial : {"35_01", "35_02", "35_03", "35_04", "35_05", "35_06", "35_07", "35_08",
                            "35_09", "35_10", "35_17", "35_18", "35_20", "35_21", "35_22"}) {
    const std::string path = cmu35Directory() + "/" + trial + ".amc";
    ASSERT_TRUE(fs::exists(path)) << path;
    const AmcMotion motion = readAmc(path, b.skeleton);
    ASSERT_EQ(motion.frames.cols(), 62);
    const Sequence& csv = *byName.at(trial);
    const Eigen::Index kept = (motion.frames.rows() + 3) / 4;  // frames 1, 5, 9, ...
    ASSERT_EQ(kept, csv.frames.rows()) << trial;
    Eigen::MatrixXd subsampled(kept, 62);
    for (Eigen::Index r = 0; r < kept; ++r) subsampled.row(r) = motion.frames.row(4 * r);
    EXPECT_EQ((subsampled - csv.frames).cwiseAbs().maxCoeff(), 0.0) << trial;
    const Cmu35Gplvm59 fromAmc = toGplvm59({Sequence{trial, subsampled, {}}});
    const Cmu35Gplvm59 fromCsv = toGplvm59({csv});
    EXPECT_EQ(fromAmc.values, fromCsv.values) << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}
