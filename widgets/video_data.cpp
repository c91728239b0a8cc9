// The Video dock's data (video_data.h): the clip's protocol and k-NN, the test frames' time
// stamps on a model's time line, and a GP model's decoding and fixed-mask reconstruction.
#include "widgets/video_data.h"

#include <QFileInfo>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "core/gp/fixed_mask_reconstruction.h"
#include "core/gp/gp_latent_model.h"

namespace motionlab {
namespace {

Eigen::MatrixXd selectRows(const Eigen::MatrixXd& m, const std::vector<int>& rows) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), m.cols());
  for (std::size_t r = 0; r < rows.size(); ++r)
    out.row(static_cast<Eigen::Index>(r)) = m.row(rows[r]);
  return out;
}

int indexIn(const std::vector<int>& frames, int frame) {
  const auto it = std::lower_bound(frames.begin(), frames.end(), frame);
  return it != frames.end() && *it == frame ? static_cast<int>(it - frames.begin()) : -1;
}

}  // namespace

int VideoClipData::testIndexOf(int clipFrame) const { return indexIn(protocol.test, clipFrame); }

int VideoClipData::trainingIndexOf(int clipFrame) const {
  return indexIn(protocol.train, clipFrame);
}

int VideoClipData::bestK() const {
  int best = 1;
  for (std::size_t k = 1; k < nearestErrors.size(); ++k)
    if (nearestErrors[k].mae < nearestErrors[static_cast<std::size_t>(best - 1)].mae)
      best = static_cast<int>(k) + 1;
  return best;
}

Eigen::MatrixXd VideoClipData::testTruth() const { return selectRows(clip.values, protocol.test); }

std::string videoProtocolNameFor(const QString& source) {
  const QString name = QFileInfo(source).fileName().toLower() + QLatin1Char(' ') +
                       QFileInfo(source).absolutePath().toLower();
  if (name.contains(QStringLiteral("seawave")) || name.contains(QStringLiteral("ocean")))
    return "ocean";
  if (name.contains(QStringLiteral("dog"))) return "dog";
  return "missa";
}

std::shared_ptr<const VideoClipData> makeVideoClipData(const QString& name, const QString& source,
                                                       VideoFrames clip) {
  if (clip.channels != 1)
    throw std::invalid_argument(source.toStdString() + ": the video panels show grey clips");
  auto data = std::make_shared<VideoClipData>();
  data->name = name;
  data->source = source;
  data->protocol =
      videoProtocol(videoProtocolNameFor(source), clip.frames(), clip.height, clip.width);
  // Ocean's protocol uses the first 150 frames only: the clip shown is the one modelled.
  const int used = std::max(data->protocol.train.back(), data->protocol.test.back()) + 1;
  if (used < clip.frames()) clip.values.conservativeResize(used, Eigen::NoChange);
  data->clip = std::move(clip);
  const Eigen::MatrixXd train = selectRows(data->clip.values, data->protocol.train);
  const Eigen::MatrixXd truth = data->testTruth();
  data->nearest = nearestNeighbourVideo(train, truth, data->protocol.missing,
                                        std::min<int>(5, static_cast<int>(train.rows())));
  for (const Eigen::MatrixXd& prediction : data->nearest)
    data->nearestErrors.push_back(missingPixelErrors(prediction, truth, data->protocol.missing));
  return data;
}

Eigen::VectorXd videoTestTimes(const VideoProtocol& protocol,
                               const Eigen::VectorXd& trainingTimes) {
  const std::vector<int>& train = protocol.train;
  if (static_cast<std::size_t>(trainingTimes.size()) != train.size() || train.size() < 2)
    throw std::invalid_argument("the model's time stamps do not fit the clip's training frames");
  const double step = (trainingTimes(trainingTimes.size() - 1) - trainingTimes(0)) /
                      std::max(1, train.back() - train.front());
  Eigen::VectorXd times(static_cast<Eigen::Index>(protocol.test.size()));
  for (std::size_t i = 0; i < protocol.test.size(); ++i) {
    const int frame = protocol.test[i];
    const auto after = std::lower_bound(train.begin(), train.end(), frame);
    double t;
    if (after == train.begin()) {
      t = trainingTimes(0) - (train.front() - frame) * step;
    } else if (after == train.end()) {
      t = trainingTimes(trainingTimes.size() - 1) + (frame - train.back()) * step;
    } else {
      const auto b = static_cast<Eigen::Index>(after - train.begin());
      const double fraction =
          static_cast<double>(frame - train[static_cast<std::size_t>(b - 1)]) /
          (train[static_cast<std::size_t>(b)] - train[static_cast<std::size_t>(b - 1)]);
      t = trainingTimes(b - 1) + fraction * (trainingTimes(b) - trainingTimes(b - 1));
    }
    times(static_cast<Eigen::Index>(i)) = t;
  }
  return times;
}

VideoModelOutput reconstructVideoClip(const GpLatentModel& model, const VideoClipData& clip,
                                      int testIterations, ProgressObserver* observer) {
  if (model.rows() != clip.trainingFrames() || model.outputDim() != clip.clip.values.cols())
    throw std::invalid_argument("the model (" + std::to_string(model.rows()) + " x " +
                                std::to_string(model.outputDim()) +
                                ") was not trained on this clip's training frames");
  VideoModelOutput out;
  out.label = QStringLiteral("%1 iterations").arg(model.trainedIterations());
  model.predict(model.latentMeans(), model.latentVariances(), out.trainingDecoded);
  if (testIterations <= 0) return out;

  const Eigen::MatrixXd truth = clip.testTruth();
  const std::vector<bool>& missing = clip.protocol.missing;
  Eigen::MatrixXd observed = truth;
  for (Eigen::Index c = 0; c < observed.cols(); ++c)
    if (missing[static_cast<std::size_t>(c)])
      observed.col(c).setConstant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::VectorXd testTimes = model.kind() == LatentModelKind::Vgpds
                                        ? videoTestTimes(clip.protocol, model.times())
                                        : Eigen::VectorXd::Zero(truth.rows());
  const FixedMaskReconstructor reconstructor(model, observed, testTimes,
                                             ReconstructionVariant::Decoupled);
  const FixedMaskResult filled = reconstructor.run(testIterations, observer);
  out.testReconstructed = truth;  // the present pixels are what the test frames show
  for (Eigen::Index c = 0; c < truth.cols(); ++c)
    if (missing[static_cast<std::size_t>(c)]) out.testReconstructed.col(c) = filled.filled.col(c);
  out.errors = missingPixelErrors(out.testReconstructed, truth, missing);
  out.testIterations = testIterations;
  return out;
}

}  // namespace motionlab

namespace motionlab {

std::shared_ptr<const VideoClipData> sampleVideoClip(const GpLatentModel& model,
                                                     const VideoClipData& clip, int frames,
                                                     std::uint64_t seed) {
  if (model.kind() != LatentModelKind::Vgpds)
    throw std::invalid_argument("sampling a video needs the dynamics of a VGPDS model");
  if (model.outputDim() != clip.clip.values.cols())
    throw std::invalid_argument("the model has " + std::to_string(model.outputDim()) +
                                " outputs, the clip's frames " +
                                std::to_string(clip.clip.values.cols()) + " pixels");
  if (frames < 1) throw std::invalid_argument("a sampled video needs at least one frame");
  const Eigen::VectorXd& trained = model.times();
  const double step = trained.size() > 1 ? trained(1) - trained(0) : 1.0;
  const double first = trained(trained.size() - 1) + step;
  const Eigen::VectorXd times =
      Eigen::VectorXd::LinSpaced(frames, first, first + step * (frames - 1));
  auto sample = std::make_shared<VideoClipData>();
  sample->name = QStringLiteral("%1 sample (seed %2)").arg(clip.name).arg(seed);
  sample->source = clip.source;
  sample->sampledFrom = QStringLiteral("VGPDS trained on %1, %2 iterations, seed %3")
                            .arg(clip.name)
                            .arg(model.trainedIterations())
                            .arg(seed);
  sample->clip.width = clip.clip.width;
  sample->clip.height = clip.clip.height;
  sample->clip.channels = clip.clip.channels;
  sample->clip.fps = clip.clip.fps;
  sample->clip.codec = "sample";
  sample->clip.values = model.sampleSequence(0, times, seed).frames;
  sample->protocol.name = "sample";
  sample->protocol.train.resize(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) sample->protocol.train[static_cast<std::size_t>(f)] = f;
  sample->protocol.missing.assign(static_cast<std::size_t>(clip.clip.values.cols()), false);
  sample->protocol.missingRule = "nothing";
  sample->protocol.timeKernel = clip.protocol.timeKernel;
  return sample;
}

}  // namespace motionlab
