// Saved GP models: the versioned text file, its checks and checksum (see gp_model_file.h).
#include "io/gp_model_file.h"

#include <cmath>
#include <map>
#include <ostream>
#include <sstream>

#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "io/text_reader.h"

namespace motionlab {
namespace {

constexpr const char* kMagic = "motionlab-gp-model";

void writeMatrix(std::ostream& out, const std::string& name, const Eigen::MatrixXd& m) {
  out << "matrix " << name << " " << m.rows() << " " << m.cols() << "\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out << (c ? " " : "") << formatShortest(m(r, c));
    out << "\n";
  }
}

// Reads the line-based format back; every error names the file and line.
class Reader {
 public:
  explicit Reader(const std::string& path) : text_(path) {
    // bytesAfter_[i]: how many bytes lines i.. hold (with terminators), so that a matrix
    // header can be checked against the data that follows before anything is allocated.
    const auto& lines = text_.lines();
    bytesAfter_.assign(lines.size() + 1, 0);
    for (size_t i = lines.size(); i-- > 0;)
      bytesAfter_[i] = bytesAfter_[i + 1] + lines[i].size() + 1;
  }
  const TextReader& text() const { return text_; }
  int line() const { return static_cast<int>(next_); }
  bool atEnd() const { return next_ >= text_.lines().size(); }
  std::vector<std::string_view> tokens() {
    if (atEnd()) text_.fail(static_cast<int>(next_), "file ends early (truncated?)");
    return TextReader::tokens(text_.lines()[next_++]);
  }
  // "key value..." with the expected key.
  std::vector<std::string_view> keyed(const std::string& key, size_t values) {
    auto t = tokens();
    if (t.empty() || t[0] != key) text_.fail(line(), "expected '" + key + "'");
    if (t.size() != values + 1)
      text_.fail(line(), "'" + key + "' needs " + std::to_string(values) + " value(s)");
    return t;
  }
  std::string string(const std::string& key) {
    auto t = tokens();
    if (t.empty() || t[0] != key) text_.fail(line(), "expected '" + key + "'");
    const std::string& raw = text_.lines()[next_ - 1];
    const size_t start = raw.find(key) + key.size();
    const size_t first = raw.find_first_not_of(" \t", start);
    return first == std::string::npos ? "" : raw.substr(first);
  }
  double number(const std::string& key) { return text_.toDouble(keyed(key, 1)[1], line(), key); }
  long long integer(const std::string& key, long long low, long long high) {
    const long long value = text_.toInteger(keyed(key, 1)[1], line(), key);
    if (value < low || value > high)
      text_.fail(line(), key + " " + std::to_string(value) + " is out of range [" +
                             std::to_string(low) + ", " + std::to_string(high) + "]");
    return value;
  }
  Eigen::MatrixXd matrix(const std::string& name) {
    auto t = tokens();
    if (t.size() != 4 || t[0] != "matrix" || t[1] != name)
      text_.fail(line(), "expected 'matrix " + name + " ROWS COLS'");
    const long long rows = text_.toInteger(t[2], line(), "row count"),
                    cols = text_.toInteger(t[3], line(), "column count");
    if (rows < 0 || cols < 0 || rows > 10000000 || cols > 10000000 || rows * cols > 200000000)
      text_.fail(line(), "matrix " + name + " has an impossible size");
    // Each row is a line and each value at least one digit and a separator: a header that
    // claims more than the file holds is refused before the matrix is allocated.
    const size_t linesLeft = text_.lines().size() - next_;
    if (static_cast<unsigned long long>(rows) > linesLeft ||
        static_cast<unsigned long long>(rows * cols) > bytesAfter_[next_] / 2)
      text_.fail(line(), "matrix " + name + " claims " + std::to_string(rows) + " x " +
                             std::to_string(cols) + " values, more than the rest of the file " +
                             "holds (truncated or damaged file)");
    Eigen::MatrixXd m(rows, cols);
    for (long long r = 0; r < rows; ++r) {
      auto values = tokens();
      if (static_cast<long long>(values.size()) != cols)
        text_.fail(line(), "matrix " + name + " row " + std::to_string(r + 1) + " has " +
                               std::to_string(values.size()) + " values, expected " +
                               std::to_string(cols));
      for (long long c = 0; c < cols; ++c)
        m(r, c) = text_.toDouble(values[static_cast<size_t>(c)], line(), name + " entry");
    }
    return m;
  }

  // A vector is written as a one-column matrix (an empty one as 0 x 0 or 0 x 1).
  Eigen::VectorXd column(const std::string& name) {
    const int headerLine = line() + 1;
    const Eigen::MatrixXd m = matrix(name);
    if (m.size() == 0) return Eigen::VectorXd();
    if (m.cols() != 1)
      text_.fail(headerLine,
                 "matrix " + name + " must have one column, it has " + std::to_string(m.cols()));
    return m.col(0);
  }

 private:
  TextReader text_;
  size_t next_ = 0;
  std::vector<size_t> bytesAfter_;
};

// Version 4 files end in a checksum line over everything before it.
void verifyChecksum(const TextReader& text) {
  const auto& lines = text.lines();
  size_t last = lines.size();
  while (last > 0 && TextReader::tokens(lines[last - 1]).empty()) --last;
  std::uint32_t stored = 0;
  bool valid = false;
  if (last == 0 || !parseChecksumLine(lines[last - 1], &stored, &valid))
    text.fail(static_cast<int>(last), "no checksum line at the end (truncated file?)");
  if (!valid) text.fail(static_cast<int>(last), "malformed checksum line");
  if (linesChecksum(lines, last - 1) != stored)
    text.fail(0, "damaged file: its content does not match its checksum (edited or corrupted)");
}

// The row ranges of the training sequences, stored as doubles: whole numbers in [0, rows].
std::vector<RowRange> sequenceRanges(const TextReader& text, const Eigen::MatrixXd& ranges,
                                     Eigen::Index rows) {
  std::vector<RowRange> sequences;
  for (Eigen::Index s = 0; s < ranges.rows(); ++s) {
    for (Eigen::Index k = 0; k < 2; ++k) {
      const double value = ranges(s, k);
      if (!(value >= 0 && value <= static_cast<double>(rows)) || value != std::floor(value))
        text.fail(0, "sequence " + std::to_string(s + 1) + (k ? " end " : " start ") +
                         formatShortest(value) + " is not a row number in [0, " +
                         std::to_string(rows) + "]");
    }
    sequences.push_back(RowRange{static_cast<int>(ranges(s, 0)), static_cast<int>(ranges(s, 1))});
  }
  return sequences;
}

}  // namespace

void saveGpModelFile(const std::string& path, const GpLatentModel& model,
                     const std::string& description) {
  const GpTrainingOptions& o = model.options();
  const GpLatentModelState state = model.state();
  std::ostringstream out;
  {
    out << kMagic << " " << kGpModelFileVersion << "\n";
    std::string oneLine = description;
    for (char& c : oneLine)
      if (c == '\n' || c == '\r') c = ' ';
    out << "description " << oneLine << "\n";
    out << "kind " << latentModelName(o.kind) << "\n";
    out << "latent " << o.latentDim << "\ninducing " << o.inducing << "\n";
    out << "kernel " << o.kernel << "\ntime-kernel " << o.timeKernel << "\nlearn-time-kernel "
        << (o.learnTimeKernel ? 1 : 0) << "\n";
    out << "iterations " << o.iterations << "\nfixed-beta-iterations " << o.fixedBetaIterations
        << "\nseed " << o.seed << "\n";
    out << "signal-to-noise " << formatShortest(o.signalToNoise) << "\ninitial-variance "
        << formatShortest(o.initialVariance) << "\nmedian-s " << formatShortest(o.medianS)
        << "\nwhite-variance " << formatShortest(o.whiteVariance) << "\ntime-bias-variance "
        << formatShortest(o.timeBiasVariance) << "\ntime-white-variance "
        << formatShortest(o.timeWhiteVariance) << "\ntime-inverse-width "
        << formatShortest(o.timeInverseWidth) << "\nsequence-offsets "
        << (o.sequenceOffsets ? 1 : 0) << "\noptimiser " << optimiserMethodName(o.optimiser)
        << "\n";
    writeMatrix(out, "data", model.trainingData());
    Eigen::MatrixXd ranges(static_cast<Eigen::Index>(model.sequences().size()), 2);
    for (size_t s = 0; s < model.sequences().size(); ++s)
      ranges.row(static_cast<Eigen::Index>(s)) << model.sequences()[s].start,
          model.sequences()[s].end;
    writeMatrix(out, "sequences", ranges);
    writeMatrix(out, "times", model.times());
    writeMatrix(out, "variational-a", state.variationalA);
    writeMatrix(out, "variational-b", state.variationalB);
    writeMatrix(out, "inducing", state.inducing);
    writeMatrix(out, "kernel-values", state.kernelValues);
    writeMatrix(out, "time-kernel-values", state.timeKernelValues);
    writeMatrix(out, "sequence-offsets", state.sequenceOffsets);
    out << "beta " << formatShortest(state.beta) << "\ntrained-iterations "
        << state.trainedIterations << "\nend\n";
  }
  const std::string content = out.str();
  writeFileAtomically(
      path, [&](std::ostream& file) { file << content << checksumLine(content) << "\n"; });
}

GpLatentModel loadGpModelFile(const std::string& path, std::string* description) {
  Reader in(path);
  auto header = in.tokens();
  if (header.size() != 2 || header[0] != kMagic) in.text().fail(1, "not a MotionLab GP model file");
  const long long version = in.text().toInteger(header[1], 1, "format version");
  if (version > kGpModelFileVersion)
    in.text().fail(1, "format version " + std::to_string(version) +
                          " is newer than this MotionLab reads (" +
                          std::to_string(kGpModelFileVersion) + "); update MotionLab");
  if (version < 1) in.text().fail(1, "unknown format version " + std::to_string(version));
  if (version >= 4) verifyChecksum(in.text());
  const std::string text = in.string("description");
  if (description) *description = text;
  GpTrainingOptions o;
  try {
    o.kind = parseLatentModelKind(std::string(in.keyed("kind", 1)[1]));
  } catch (const std::invalid_argument& error) {
    in.text().fail(in.line(), error.what());
  }
  o.latentDim = static_cast<int>(in.integer("latent", 1, 1000));
  o.inducing = static_cast<int>(in.integer("inducing", 1, 1000000));
  o.kernel = std::string(in.keyed("kernel", 1)[1]);
  o.timeKernel = std::string(in.keyed("time-kernel", 1)[1]);
  o.learnTimeKernel = in.integer("learn-time-kernel", 0, 1) == 1;
  o.iterations = static_cast<int>(in.integer("iterations", 0, 100000000));
  o.fixedBetaIterations = static_cast<int>(in.integer("fixed-beta-iterations", 0, 100000000));
  o.seed = static_cast<unsigned>(in.integer("seed", 0, 4294967295LL));
  o.signalToNoise = in.number("signal-to-noise");
  o.initialVariance = in.number("initial-variance");
  o.medianS = in.number("median-s");
  o.whiteVariance = in.number("white-variance");
  o.timeBiasVariance = in.number("time-bias-variance");
  o.timeWhiteVariance = in.number("time-white-variance");
  o.timeInverseWidth = in.number("time-inverse-width");
  // Version 2 added the training sequences' offsets; version 1 models have none.
  if (version >= 2) o.sequenceOffsets = in.integer("sequence-offsets", 0, 1) == 1;
  if (version >= 3) {
    const std::string optimiser(in.keyed("optimiser", 1)[1]);
    try {
      o.optimiser = parseOptimiserMethod(optimiser);
    } catch (const std::invalid_argument& error) {
      in.text().fail(in.line(), error.what());
    }
  }
  const Eigen::MatrixXd data = in.matrix("data");
  const Eigen::MatrixXd ranges = in.matrix("sequences");
  const Eigen::MatrixXd times = in.matrix("times");
  GpLatentModelState state;
  state.variationalA = in.matrix("variational-a");
  state.variationalB = in.matrix("variational-b");
  state.inducing = in.matrix("inducing");
  state.kernelValues = in.column("kernel-values");
  state.timeKernelValues = in.column("time-kernel-values");
  if (version >= 2) state.sequenceOffsets = in.matrix("sequence-offsets");
  state.beta = in.number("beta");
  state.trainedIterations = static_cast<int>(in.integer("trained-iterations", 0, 1000000000));
  in.keyed("end", 0);
  if (ranges.cols() != 2 || times.cols() != 1) in.text().fail(0, "damaged sequence or time tables");
  const std::vector<RowRange> sequences = sequenceRanges(in.text(), ranges, data.rows());
  try {
    GpLatentModel model(data, sequences, times.col(0), o);
    model.setState(state);
    // Finite numbers can still be absurd (a log variance of 1e300): the model must give a
    // finite bound and finite latent posteriors now, not fail later inside a prediction.
    if (!std::isfinite(model.bound()))
      throw std::invalid_argument("its variational bound is not finite");
    if (!model.latentMeans().allFinite() || !model.latentVariances().allFinite())
      throw std::invalid_argument("its latent posterior holds NaN or infinite values");
    return model;
  } catch (const std::exception& error) {
    throw ParseError(path, 0, std::string("inconsistent model: ") + error.what());
  }
}

}  // namespace motionlab
