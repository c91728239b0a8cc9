// The text form of a CRBM (or conditional DBN layer): saveCrbm writes the model as named
// matrices, loadCrbm reads it back and checks every size and value (the file format around it,
// with its header, is io/crbm_file.cpp).
#include <Eigen/Core>
#include <cmath>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/rbm/crbm.h"

namespace motionlab {

namespace {

std::string sizeText(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + " x " + std::to_string(cols);
}

void writeMatrix(std::ostream& out, const char* name, const Eigen::MatrixXd& m) {
  out << "matrix " << name << ' ' << m.rows() << ' ' << m.cols() << '\n';
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << (j ? " " : "") << m(i, j);
    out << '\n';
  }
}

class Reader {
 public:
  explicit Reader(std::istream& in) : in_(in) {}
  [[noreturn]] void fail(const std::string& message) const {
    throw std::runtime_error("CRBM file: " + message);
  }
  std::string word(const std::string& context) {
    std::string w;
    if (!(in_ >> w)) fail("truncated while reading " + context);
    return w;
  }
  void expect(const std::string& keyword) {
    const std::string w = word("'" + keyword + "'");
    if (w != keyword) fail("expected '" + keyword + "', found '" + w + "'");
  }
  template <typename T>
  T number(const std::string& context) {
    T value{};
    if (!(in_ >> value)) fail("bad or missing number in " + context);
    return value;
  }
  double real(const std::string& context) {
    const double x = number<double>(context);
    if (!std::isfinite(x)) fail("non-finite value in " + context);
    return x;
  }
  template <typename T>
  T keyValue(const std::string& key) {
    expect(key);
    return number<T>(key);
  }
  Eigen::MatrixXd matrix(const std::string& name, Eigen::Index rows, Eigen::Index cols) {
    expect("matrix");
    expect(name);
    const auto r = number<long long>("matrix " + name), c = number<long long>("matrix " + name);
    if (r != rows || c != cols)
      fail("matrix " + name + " is " + std::to_string(r) + " x " + std::to_string(c) +
           ", expected " + sizeText(rows, cols));
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i)
      for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = real("matrix " + name);
    return m;
  }

 private:
  std::istream& in_;
};

}  // namespace

void saveCrbm(const Crbm& crbm, std::ostream& out) {
  crbm.validate();
  const CdTrainingOptions& o = crbm.training;
  out << std::setprecision(17);
  out << "motionlab-crbm " << kCrbmFormatVersion << '\n';
  out << "visible " << toString(crbm.visible) << '\n';
  out << "order " << crbm.order << '\n';
  out << "visible-count " << crbm.visibleCount() << '\n';
  out << "hidden-count " << crbm.hiddenCount() << '\n';
  out << "input-dimension " << crbm.inputDimension() << '\n';
  out << "trained-epochs " << crbm.trainedEpochs << '\n';
  out << "training.method " << toString(o.method) << '\n'
      << "training.cd-steps " << o.cdSteps << '\n'
      << "training.sample-visibles " << (o.sampleVisibles ? 1 : 0) << '\n'
      << "training.epochs " << o.epochs << '\n'
      << "training.batch-size " << o.batchSize << '\n'
      << "training.learning-rate " << o.learningRate << '\n'
      << "training.autoregressive-scale " << o.autoregressiveLearningRateScale << '\n'
      << "training.schedule " << toString(o.schedule) << '\n'
      << "training.learning-rate-decay " << o.learningRateDecay << '\n'
      << "training.initial-momentum " << o.initialMomentum << '\n'
      << "training.final-momentum " << o.finalMomentum << '\n'
      << "training.momentum-switch-epoch " << o.momentumSwitchEpoch << '\n'
      << "training.weight-decay " << o.weightDecay << '\n'
      << "training.initial-weight-std " << o.initialWeightStd << '\n'
      << "training.fast-learning-rate " << o.fastLearningRate << '\n'
      << "training.fast-weight-decay " << o.fastWeightDecay << '\n'
      << "training.seed " << o.seed << '\n'
      << "training.monitor-frames " << o.monitorFrames << '\n';
  writeMatrix(out, "mean", crbm.normalisation.mean.transpose());
  writeMatrix(out, "scale", crbm.normalisation.scale.transpose());
  out << "kept " << crbm.normalisation.kept.size();
  for (int k : crbm.normalisation.kept) out << ' ' << k;
  out << '\n';
  writeMatrix(out, "W", crbm.W);
  writeMatrix(out, "A", crbm.A);
  writeMatrix(out, "B", crbm.B);
  writeMatrix(out, "b", crbm.b.transpose());
  writeMatrix(out, "c", crbm.c.transpose());
  out << "end\n";
  if (!out) throw std::runtime_error("CRBM file: write failed");
}

Crbm loadCrbm(std::istream& in) {
  Reader r(in);
  const std::string magic = r.word("the header");
  if (magic != "motionlab-crbm") r.fail("not a MotionLab CRBM file (header '" + magic + "')");
  const int version = r.number<int>("the format version");
  if (version > kCrbmFormatVersion)
    r.fail("format version " + std::to_string(version) + " is newer than this program supports (" +
           std::to_string(kCrbmFormatVersion) + ")");
  if (version < 1) r.fail("invalid format version " + std::to_string(version));
  Crbm crbm;
  r.expect("visible");
  try {
    crbm.visible = visibleUnitsFromString(r.word("visible"));
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  crbm.order = r.keyValue<int>("order");
  const int D = r.keyValue<int>("visible-count"), H = r.keyValue<int>("hidden-count");
  const int I = r.keyValue<int>("input-dimension");
  if (crbm.order < 1 || D < 1 || H < 1 || I < D || I > 1000000 || D > 1000000 || H > 1000000 ||
      crbm.order > 10000)
    r.fail("implausible sizes (order " + std::to_string(crbm.order) + ", visible " +
           std::to_string(D) + ", hidden " + std::to_string(H) + ", input " + std::to_string(I) +
           ")");
  crbm.trainedEpochs = r.keyValue<int>("trained-epochs");
  CdTrainingOptions& o = crbm.training;
  try {
    r.expect("training.method");
    o.method = cdMethodFromString(r.word("training.method"));
    o.cdSteps = r.keyValue<int>("training.cd-steps");
    o.sampleVisibles = r.keyValue<int>("training.sample-visibles") != 0;
    o.epochs = r.keyValue<int>("training.epochs");
    o.batchSize = r.keyValue<int>("training.batch-size");
    o.learningRate = r.keyValue<double>("training.learning-rate");
    o.autoregressiveLearningRateScale = r.keyValue<double>("training.autoregressive-scale");
    r.expect("training.schedule");
    o.schedule = learningRateScheduleFromString(r.word("training.schedule"));
    o.learningRateDecay = r.keyValue<double>("training.learning-rate-decay");
    o.initialMomentum = r.keyValue<double>("training.initial-momentum");
    o.finalMomentum = r.keyValue<double>("training.final-momentum");
    o.momentumSwitchEpoch = r.keyValue<int>("training.momentum-switch-epoch");
    o.weightDecay = r.keyValue<double>("training.weight-decay");
    o.initialWeightStd = r.keyValue<double>("training.initial-weight-std");
    o.fastLearningRate = r.keyValue<double>("training.fast-learning-rate");
    o.fastWeightDecay = r.keyValue<double>("training.fast-weight-decay");
    o.seed = r.keyValue<std::uint64_t>("training.seed");
    o.monitorFrames = r.keyValue<int>("training.monitor-frames");
    o.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("bad training settings: ") + e.what());
  }
  crbm.normalisation.mean = r.matrix("mean", 1, I).transpose();
  crbm.normalisation.scale = r.matrix("scale", 1, I).transpose();
  r.expect("kept");
  const auto keptCount = r.number<long long>("kept");
  if (keptCount != D)
    r.fail("kept lists " + std::to_string(keptCount) + " dimensions, expected " +
           std::to_string(D));
  for (long long k = 0; k < keptCount; ++k)
    crbm.normalisation.kept.push_back(r.number<int>("kept"));
  const Eigen::Index P = static_cast<Eigen::Index>(crbm.order) * D;
  crbm.W = r.matrix("W", D, H);
  crbm.A = r.matrix("A", P, D);
  crbm.B = r.matrix("B", P, H);
  crbm.b = r.matrix("b", 1, D).transpose();
  crbm.c = r.matrix("c", 1, H).transpose();
  r.expect("end");
  try {
    crbm.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("inconsistent model: ") + e.what());
  }
  return crbm;
}

}  // namespace motionlab
