// Unit tests of the CSV reader and writer (io/csv.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "io/csv.h"
#include "io/parse_error.h"

using namespace motionlab;

namespace {

namespace fs = std::filesystem;

// A fresh folder under the system temporary directory, removed with everything in it.
class CsvTempDir {
 public:
  CsvTempDir() {
    std::random_device device;
    path_ = fs::temp_directory_path() /
            ("motionlab_csv_test_" + std::to_string(device()) + std::to_string(device()));
    fs::create_directories(path_);
  }
  ~CsvTempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  CsvTempDir(const CsvTempDir&) = delete;
  CsvTempDir& operator=(const CsvTempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream out(file(name), std::ios::binary);
    out << content;
    return file(name);
  }
  size_t entryCount() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
  }

 private:
  fs::path path_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

TEST(Csv, ReadsHeaderTextColumnsQuotesAndNumbers) {
  CsvTempDir dir;
  const std::string path = dir.write("table.csv",
                                     "\xEF\xBB\xBF"
                                     "trial, \"odd, name\" ,x\r\n"
                                     "35_01 , 1.5, -2e-3\r\n"
                                     "\"say \"\"hi\"\"\",+3,4\r\n"
                                     "\r\n");
  const CsvTable table = readCsv(path, 1);
  EXPECT_EQ(table.columns, (std::vector<std::string>{"trial", "odd, name", "x"}));
  EXPECT_EQ(table.textColumnNames, (std::vector<std::string>{"trial"}));
  EXPECT_EQ(table.numericColumns(), (std::vector<std::string>{"odd, name", "x"}));
  ASSERT_EQ(table.values.rows(), 2);
  ASSERT_EQ(table.values.cols(), 2);
  ASSERT_EQ(table.text.size(), 2u);
  EXPECT_EQ(table.text[0][0], "35_01");
  EXPECT_EQ(table.text[1][0], "say \"hi\"");
  EXPECT_EQ(table.values(0, 0), 1.5);
  EXPECT_EQ(table.values(0, 1), -2e-3);
  EXPECT_EQ(table.values(1, 0), 3.0);
  EXPECT_EQ(table.values(1, 1), 4.0);

  // The same file read as all-numeric fails on the trial column, naming it and the line.
  try {
    readCsv(path, 0);
    FAIL() << "expected ParseError";
  } catch (const ParseError& error) {
    EXPECT_EQ(error.line(), 2);
    EXPECT_NE(std::string(error.what()).find("'trial'"), std::string::npos) << error.what();
  }
}

// Documented choice: a header line without rows is a valid, empty table.
TEST(Csv, HeaderOnlyIsAnEmptyTable) {
  CsvTempDir dir;
  const CsvTable table = readCsv(dir.write("header.csv", "name,a,b\n"), 1);
  EXPECT_EQ(table.columns.size(), 3u);
  EXPECT_EQ(table.values.rows(), 0);
  EXPECT_EQ(table.values.cols(), 2);
  EXPECT_TRUE(table.text.empty());
}

TEST(Csv, MoreTextColumnsThanTheHeaderHasIsAnError) {
  CsvTempDir dir;
  const std::string path = dir.write("narrow.csv", "a,b\n1,2\n");
  EXPECT_THROW(readCsv(path, 3), ParseError);
  EXPECT_THROW(readCsv(path, -1), std::invalid_argument);
  EXPECT_THROW(readCsv(dir.file("absent.csv")), ParseError);
}

TEST(Csv, WriterUses17SignificantDigitsAndRoundTripsExactly) {
  std::ostringstream small;
  writeCsv(small, {"v"}, Eigen::MatrixXd::Constant(1, 1, 0.1));
  EXPECT_EQ(small.str(), "v\n0.10000000000000001\n");

  std::mt19937_64 generator(35);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  Eigen::MatrixXd values(40, 5);
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (Eigen::Index c = 0; c < values.cols(); ++c)
      values(r, c) = std::ldexp(uniform(generator), exponent(generator));
  values(0, 0) = std::numeric_limits<double>::denorm_min();
  values(0, 1) = std::numeric_limits<double>::max();
  values(0, 2) = -0.0;
  values(0, 3) = 1.0 / 3.0;
  values(0, 4) = -std::numeric_limits<double>::min();

  CsvTempDir dir;
  const std::string path = dir.file("round.csv");
  const std::vector<std::string> names = {"a", "b,c", "quote\"d", " spaced ", "e"};
  writeCsvFile(path, names, values);
  const CsvTable table = readCsv(path);
  EXPECT_EQ(table.columns, names);
  ASSERT_EQ(table.values.rows(), values.rows());
  ASSERT_EQ(table.values.cols(), values.cols());
  for (Eigen::Index r = 0; r < values.rows(); ++r)
    for (Eigen::Index c = 0; c < values.cols(); ++c)
      EXPECT_EQ(table.values(r, c), values(r, c)) << r << "," << c;
  EXPECT_TRUE(std::signbit(table.values(0, 2)));
  EXPECT_EQ(dir.entryCount(), 1u);  // no temporary left behind
}

TEST(Csv, WriterRejectsBadInputAndLeavesTheOldFileUntouched) {
  std::ostringstream sink;
  EXPECT_THROW(writeCsv(sink, {"a"}, Eigen::MatrixXd::Zero(2, 2)), std::invalid_argument);
  EXPECT_THROW(writeCsv(sink, {}, Eigen::MatrixXd::Zero(2, 0)), std::invalid_argument);
  EXPECT_THROW(writeCsv(sink, {"a", "a"}, Eigen::MatrixXd::Zero(1, 2)), std::invalid_argument);
  EXPECT_THROW(writeCsv(sink, {""}, Eigen::MatrixXd::Zero(1, 1)), std::invalid_argument);
  EXPECT_THROW(writeCsv(sink, {"line\nbreak"}, Eigen::MatrixXd::Zero(1, 1)), std::invalid_argument);

  CsvTempDir dir;
  const std::string path = dir.write("keep.csv", "a\n1\n");
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(3, 1);
  bad(2, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(writeCsvFile(path, {"a"}, bad), std::invalid_argument);
  bad(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(writeCsvFile(path, {"a"}, bad), std::invalid_argument);
  EXPECT_EQ(slurp(path), "a\n1\n");
  EXPECT_EQ(dir.entryCount(), 1u);
  EXPECT_THROW(writeCsvFile(dir.file("no/such/folder/x.csv"), {"a"}, Eigen::MatrixXd::Zero(1, 1)),
               ParseError);
}

TEST(Csv, BadInputCorpusThrowsParseErrorWithFileAndLine) {
  struct Case {
    const char* file;
    int line;
    const char* messagePart;
  };
  const Case cases[] = {
      {"csv_ragged_row.csv", 3, "2 cell(s), the header has 3"},
      {"csv_non_numeric.csv", 3, "'abc' is not a number"},
      {"csv_nan.csv", 2, "not a finite number"},
      {"csv_inf.csv", 3, "not a finite number"},
      {"csv_overflow.csv", 2, "not a finite number"},
      {"csv_hex.csv", 2, "'0x10' is not a number"},
      {"csv_empty.csv", 1, "empty CSV file"},
      {"csv_empty_cell.csv", 2, "missing value in column 'b'"},
      {"csv_trailing_comma.csv", 2, "3 cell(s), the header has 2"},
      {"csv_duplicate_column.csv", 1, "'a' twice"},
      {"csv_blank_line_inside.csv", 3, "blank line"},
      {"csv_unterminated_quote.csv", 1, "unterminated"},
      {"csv_binary.csv", 2, "binary"},
  };
  for (const Case& c : cases) {
    const std::string path = std::string(MOTIONLAB_TEST_DATA_DIR) + "/bad/" + c.file;
    ASSERT_TRUE(fs::exists(path)) << path;
    try {
      readCsv(path);
      ADD_FAILURE() << c.file << ": expected ParseError";
    } catch (const ParseError& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(c.file), std::string::npos) << what;
      EXPECT_NE(what.find(":" + std::to_string(c.line) + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(c.messagePart), std::string::npos) << what;
      EXPECT_EQ(error.line(), c.line) << what;
    }
  }
}

TEST(Csv, ReadsTheBundledCmu35Exports) {
  const std::string directory = std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35/";
  const CsvTable train = readCsv(directory + "cmu35WalkJog_train_raw62.csv", 1);
  EXPECT_EQ(train.values.rows(), 2644);
  EXPECT_EQ(train.values.cols(), 62);
  EXPECT_EQ(train.text.front()[0], "35_01");
  EXPECT_EQ(train.text.back()[0], "35_34");
  const CsvTable taylor = readCsv(directory + "cmu35TaylorScaleBias.csv", 1);
  EXPECT_EQ(taylor.values.rows(), 2);
  EXPECT_EQ(taylor.values.cols(), 59);
  EXPECT_EQ(taylor.values(0, 0), 0.6705538217127629);
}

TEST(Csv, WritesALeadingTextColumnThatReadsBack) {
  Eigen::MatrixXd values(3, 2);
  values << 1.0 / 3.0, -2.5,  //
      1e-300, 7.0,            //
      0.0, 123456789.125;
  const std::vector<std::string> columns = {"sequence", "x", "y"};
  const std::vector<std::string> names = {"35_01", "35_01", "odd, \"name\""};
  CsvTempDir dir;
  const std::string path = dir.file("named.csv");
  writeCsvFile(path, columns, values, names);
  const CsvTable table = readCsv(path, 1);
  EXPECT_EQ(table.columns, columns);
  ASSERT_EQ(table.text.size(), 3u);
  for (size_t r = 0; r < 3; ++r) EXPECT_EQ(table.text[r][0], names[r]);
  EXPECT_EQ(table.values, values);

  std::ostringstream sink;
  EXPECT_THROW(writeCsv(sink, {"x", "y"}, values, names),
               std::invalid_argument);  // text column unnamed
  EXPECT_THROW(writeCsv(sink, columns, values, {"a", "b"}), std::invalid_argument);
  EXPECT_THROW(writeCsv(sink, columns, values, {"a", "b", "line\nbreak"}), std::invalid_argument);
  Eigen::MatrixXd bad = values;
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(writeCsvFile(path, columns, bad, names), std::invalid_argument);
  EXPECT_EQ(readCsv(path, 1).values, values);  // the old file survives
  EXPECT_EQ(dir.entryCount(), 1u);
}
