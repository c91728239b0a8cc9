// Damaged and hostile input found by fuzzing and by hand (issue 19), each kept as a
// regression case: model files that claim more than they hold, values that overflow in a
// conversion, checksums, CSV names the reader would change, writers that would produce what
// the readers refuse, and implausible channel values in the benchmark data.
#include <gtest/gtest.h>

#include "test_support.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/rbm/crbm.h"
#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/checksum.h"
#include "io/cmu35.h"
#include "io/crbm_file.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/gp_model_file.h"
#include "io/parse_error.h"

using namespace motionlab;
namespace fs = std::filesystem;

namespace {

const std::string kData = MOTIONLAB_TEST_DATA_DIR;

using DamageTempDir = motionlab::test_support::TempDir;

std::string contentOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string messageOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const ParseError& error) {
    return error.what();
  }
  return "(no ParseError)";
}

// The text with its checksum line recomputed, as if the damage had been written by MotionLab.
std::string withFreshChecksum(std::string text) {
  const size_t line = text.rfind("checksum crc32 ");
  if (line != std::string::npos) text.erase(line);
  return text + checksumLine(text) + "\n";
}

void replaceOnce(std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

GpLatentModel smallVgpds() {
  std::mt19937 generator(3);
  std::normal_distribution<double> normal;
  const int n = 16, d = 3;
  Eigen::MatrixXd Y(n, d);
  Eigen::VectorXd times(n);
  for (int i = 0; i < n; ++i) {
    times(i) = 0.1 * (i % 8);
    for (int c = 0; c < d; ++c) Y(i, c) = std::sin(0.4 * i + c) + 0.05 * normal(generator);
  }
  GpTrainingOptions options;
  options.kind = LatentModelKind::Vgpds;
  options.latentDim = 2;
  options.inducing = 5;
  options.iterations = 5;
  options.fixedBetaIterations = 2;
  GpLatentModel model(Y, {RowRange{0, 8}, RowRange{8, 16}}, times, options);
  model.fit();
  return model;
}

Crbm smallCrbm() {
  CdTrainingOptions options;
  options.seed = 5;
  return initCrbmModelSpace(VisibleUnits::Gaussian, 3, 2, 4, options);
}

}  // namespace

// ---- GP model files ------------------------------------------------------------------------

TEST(DamagedGpModelFile, ChecksumNamesEditedAndTruncatedFiles) {
  const DamageTempDir dir;
  const std::string path = dir.file("m.model");
  saveGpModelFile(path, smallVgpds());
  const std::string text = contentOf(path);
  EXPECT_NE(text.find("\nchecksum crc32 "), std::string::npos);
  EXPECT_NO_THROW(loadGpModelFile(path));

  std::string edited = text;
  replaceOnce(edited, "\nbeta ", "\nbeta 1");  // a plausible number, but not what was saved
  const std::string damaged =
      messageOf([&] { loadGpModelFile(dir.write("edited.model", edited)); });
  EXPECT_NE(damaged.find("edited.model: damaged file"), std::string::npos) << damaged;

  const std::string cut = text.substr(0, text.rfind("end\n"));
  const std::string truncated = messageOf([&] { loadGpModelFile(dir.write("cut.model", cut)); });
  EXPECT_NE(truncated.find("cut.model"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("no checksum line at the end (truncated file?)"), std::string::npos)
      << truncated;
}

TEST(DamagedGpModelFile, SequenceBoundsBeyondIntAreRefusedNotCast) {
  const DamageTempDir dir;
  const std::string path = dir.file("m.model");
  saveGpModelFile(path, smallVgpds());
  std::string text = contentOf(path);
  replaceOnce(text, "matrix sequences 2 2\n0 8\n", "matrix sequences 2 2\n0 1e300\n");
  const std::string message =
      messageOf([&] { loadGpModelFile(dir.write("seq.model", withFreshChecksum(text))); });
  EXPECT_NE(message.find("sequence 1 end 1e+300 is not a row number in [0, 16]"), std::string::npos)
      << message;
  // The corpus file is the same damage in a version 3 file (no checksum to trip first).
  const std::string corpus = kData + "/bad/gpmodel_sequence_end_1e300.model";
  const std::string fromCorpus = messageOf([&] { loadGpModelFile(corpus); });
  EXPECT_NE(fromCorpus.find("gpmodel_sequence_end_1e300.model"), std::string::npos) << fromCorpus;
  EXPECT_NE(fromCorpus.find("is not a row number"), std::string::npos) << fromCorpus;
}

// Found by fuzz_gp_model: kernel values written as a row, assigned to a vector (an Eigen size
// assertion in debug builds, a silent wrong resize in release ones).
TEST(DamagedGpModelFile, KernelValuesMustBeAColumn) {
  const std::string corpus = kData + "/bad/gpmodel_kernel_values_row.model";
  const std::string message = messageOf([&] { loadGpModelFile(corpus); });
  EXPECT_NE(message.find("gpmodel_kernel_values_row.model:36: matrix kernel-values must have one "
                         "column, it has 3"),
            std::string::npos)
      << message;
}

TEST(DamagedGpModelFile, AHugeFiniteLogLambdaIsRefusedOnLoad) {
  const DamageTempDir dir;
  const std::string path = dir.file("m.model");
  saveGpModelFile(path, smallVgpds());
  std::string text = contentOf(path);
  const size_t header = text.find("matrix variational-b ");
  ASSERT_NE(header, std::string::npos);
  const size_t first = text.find('\n', header) + 1;
  text.replace(first, text.find_first_of(" \n", first) - first, "1e300");
  const std::string message =
      messageOf([&] { loadGpModelFile(dir.write("lambda.model", withFreshChecksum(text))); });
  EXPECT_NE(message.find("lambda.model: inconsistent model"), std::string::npos) << message;
}

TEST(DamagedGpModelFile, MatrixSizesBeyondTheFileAreRefusedBeforeAllocating) {
  const DamageTempDir dir;
  const std::string path = dir.file("m.model");
  saveGpModelFile(path, smallVgpds());
  std::string text = contentOf(path);
  replaceOnce(text, "matrix data 16 3\n", "matrix data 10000000 20\n");
  const std::string message =
      messageOf([&] { loadGpModelFile(dir.write("huge.model", withFreshChecksum(text))); });
  EXPECT_NE(message.find("claims 10000000 x 20 values, more than the rest of the file holds"),
            std::string::npos)
      << message;
}

TEST(DamagedGpModelFile, VersionThreeFilesWithoutChecksumStillLoad) {
  const DamageTempDir dir;
  const GpLatentModel model = smallVgpds();
  const std::string path = dir.file("m.model");
  saveGpModelFile(path, model);
  std::string text = contentOf(path);
  replaceOnce(text, "motionlab-gp-model 4\n", "motionlab-gp-model 3\n");
  text.erase(text.rfind("checksum crc32 "));
  const GpLatentModel loaded = loadGpModelFile(dir.write("v3.model", text));
  EXPECT_EQ(loaded.bound(), model.bound());
}

// ---- CRBM model files ----------------------------------------------------------------------

TEST(DamagedCrbmFile, RoundTripCarriesAChecksumAndOldFilesStillLoad) {
  const DamageTempDir dir;
  const Crbm crbm = smallCrbm();
  const std::string path = dir.file("m.crbm");
  saveCrbmFile(path, crbm);
  const std::string text = contentOf(path);
  ASSERT_NE(text.find("\nend\nchecksum crc32 "), std::string::npos);
  EXPECT_EQ(loadCrbmFile(path).W, crbm.W);
  const std::string old = text.substr(0, text.rfind("checksum crc32 "));
  EXPECT_EQ(loadCrbmFile(dir.write("old.crbm", old)).W, crbm.W);

  std::string edited = text;
  replaceOnce(edited, "training.seed 5", "training.seed 6");
  const std::string message = messageOf([&] { loadCrbmFile(dir.write("edited.crbm", edited)); });
  EXPECT_NE(message.find("edited.crbm: damaged file"), std::string::npos) << message;
}

TEST(DamagedCrbmFile, HeaderSizesBeyondTheFileAreAParseErrorNotBadAlloc) {
  const std::string corpus = kData + "/bad/crbm_huge_header.crbm";
  ASSERT_LT(fs::file_size(corpus), 20000u);
  const std::string message = messageOf([&] { loadCrbmFile(corpus); });
  EXPECT_NE(message.find("crbm_huge_header.crbm"), std::string::npos) << message;
  EXPECT_NE(message.find("more than the rest of the file holds"), std::string::npos) << message;
}

// ---- text formats --------------------------------------------------------------------------

TEST(CsvWriter, QuotesNamesTheReaderWouldOtherwiseChange) {
  const DamageTempDir dir;
  const std::vector<std::string> names = {
      "\xEF\xBB\xBF"
      "bom",
      "\f", "\v", "\f\v", "a\fb"};
  const Eigen::MatrixXd values = Eigen::MatrixXd::Constant(2, 5, 1.5);
  writeCsvFile(dir.file("names.csv"), names, values);
  const CsvTable table = readCsv(dir.file("names.csv"));
  EXPECT_EQ(table.columns, names);
  // The same names as a row's text cell (a one-column table of sequence names).
  writeCsvFile(dir.file("text.csv"), {"trial", "x"}, Eigen::MatrixXd::Zero(2, 1), {"\f", "\v"});
  const CsvTable text = readCsv(dir.file("text.csv"), 1);
  ASSERT_EQ(text.text.size(), 2u);
  EXPECT_EQ(text.text[0][0], "\f");
  EXPECT_EQ(text.text[1][0], "\v");
}

TEST(CsvDataset, ATableWithoutNumericColumnsIsRefused) {
  const std::string message =
      messageOf([] { openDataset(kData + "/bad/csv_no_numeric_column.csv"); });
  EXPECT_NE(message.find("csv_no_numeric_column.csv:1: no numeric column"), std::string::npos)
      << message;
}

TEST(AsfReader, AHugeDirectionIsNormalisedWithoutOverflow) {
  const DamageTempDir dir;
  std::string text = contentOf(kData + "/asf/tiny.asf");
  replaceOnce(text, "direction 0 -1 0", "direction 1e308 1e308 1e308");
  const AsfSkeleton skeleton = readAsf(dir.write("big.asf", text));
  const Eigen::Vector3d expected = Eigen::Vector3d::Ones().normalized();
  EXPECT_NEAR((skeleton.bones[0].direction - expected).norm(), 0.0, 1e-15);
  EXPECT_EQ(skeleton.bones[0].length, 2.0);
}

TEST(AsfReader, ABareRootOrderIsARootWithoutChannelsAndReadsBack) {
  const DamageTempDir dir;
  AsfSkeleton skeleton = readAsf(kData + "/asf/tiny.asf");
  skeleton.rootOrder.clear();
  writeAsfFile(dir.file("fixed.asf"), skeleton);
  const AsfSkeleton back = readAsf(dir.file("fixed.asf"));
  EXPECT_TRUE(back.rootOrder.empty());
  EXPECT_EQ(back.channelCount(), skeleton.channelCount());
}

TEST(AmcWriter, RefusesWhatTheReaderWouldRefuse) {
  const DamageTempDir dir;
  const AsfSkeleton skeleton = readAsf(kData + "/asf/tiny.asf");
  EXPECT_THROW(writeAmcFile(dir.file("none.amc"), skeleton,
                            Eigen::MatrixXd::Zero(0, skeleton.channelCount())),
               std::invalid_argument);
  AsfSkeleton still = skeleton;
  still.rootOrder.clear();
  for (AsfBone& bone : still.bones) bone.dofs.clear(), bone.limits.clear();
  EXPECT_THROW(
      writeAsfAmcFiles(dir.file("s.asf"), dir.file("s.amc"), still, Eigen::MatrixXd::Zero(10, 0)),
      std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.file("none.amc")));
  EXPECT_FALSE(fs::exists(dir.file("s.asf")));
}

TEST(BvhReader, RefusesMoreThanTenThousandJoints) {
  const DamageTempDir dir;
  std::string text = "HIERARCHY\nROOT j0\n{\n\tOFFSET 0 0 0\n\tCHANNELS 1 Xrotation\n";
  for (int j = 1; j <= 10000; ++j)
    text += "\tJOINT j" + std::to_string(j) + "\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 0\n\t}\n";
  text += "}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
  const std::string message = messageOf([&] { readBvh(dir.write("many.bvh", text)); });
  EXPECT_NE(message.find("more than 10000 joints"), std::string::npos) << message;
}

// ---- the benchmark data --------------------------------------------------------------------

TEST(Cmu35Data, AnImplausibleChannelValueIsNamedWithFileLineAndColumn) {
  const DamageTempDir dir;
  const fs::path source = fs::path(MOTIONLAB_SOURCE_DATA_DIR) / "cmu35";
  for (const char* name : {"35.asf", "cmu35WalkJog_train_raw62.csv", "cmu35WalkJog_test_raw62.csv",
                           "cmu35TaylorScaleBias.csv"})
    fs::copy_file(source / name, dir.file(name));
  std::string train = contentOf(dir.file("cmu35WalkJog_train_raw62.csv"));
  const size_t row = train.find('\n', train.find('\n') + 1) + 1;      // line 3
  const size_t cell = train.find(',', train.find(',', row) + 1) + 1;  // root.TY
  train.replace(cell, train.find(',', cell) - cell, "1e308");
  dir.write("cmu35WalkJog_train_raw62.csv", train);
  const std::string message = messageOf([&] { loadCmu35(dir.file("")); });
  EXPECT_NE(message.find("cmu35WalkJog_train_raw62.csv:3: column 'root.TY' holds 1e+308"),
            std::string::npos)
      << message;
}
