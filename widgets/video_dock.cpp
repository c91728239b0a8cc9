// The Video dock's widget (video_dock.h): which images go into the five panels for a clip
// frame, the error scale, the summary of the test set's errors, PNG export of the panels.
#include "widgets/video_dock.h"

#include <QBuffer>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>
#include <exception>

#include "io/atomic_file.h"
#include "widgets/elided_label.h"
#include "widgets/video_image.h"

namespace motionlab {
namespace {

// The largest |prediction - truth| over the missing pixels of every test frame.
double largestMissingError(const Eigen::MatrixXd& prediction, const Eigen::MatrixXd& truth,
                           const std::vector<bool>& missing) {
  double largest = 0.0;
  for (Eigen::Index c = 0; c < truth.cols(); ++c)
    if (missing[static_cast<std::size_t>(c)])
      largest = std::max(largest, (prediction.col(c) - truth.col(c)).cwiseAbs().maxCoeff());
  return largest;
}

}  // namespace

VideoDock::VideoDock(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(4);
  auto* controls = new QHBoxLayout;
  info_ = new ElidedLabel;
  info_->setFullText(tr("Open a video (File > Open: AVI, MP4, raw .gray; or a folder of frames)"));
  controls->addWidget(info_, 1);
  controls->addWidget(new QLabel(tr("NN")));
  nearestK_ = new QComboBox;
  nearestK_->setToolTip(
      tr("k of the nearest-neighbour panel: the missing pixels are the mean of "
         "the k training frames nearest on the present pixels"));
  controls->addWidget(nearestK_);
  controls->addWidget(new QLabel(tr("Error of")));
  errorOf_ = new QComboBox;
  errorOf_->addItems({tr("model"), tr("NN")});
  errorOf_->setToolTip(tr("The reconstruction the heat map compares with the original"));
  controls->addWidget(errorOf_);
  sampleFrames_ = new QSpinBox;
  sampleFrames_->setRange(2, 2000);
  sampleFrames_->setValue(100);
  sampleFrames_->setSuffix(tr(" frames"));
  sampleFrames_->setToolTip(tr("How many frames Sample draws"));
  controls->addWidget(sampleFrames_);
  sample_ = new QPushButton(tr("Sample"));
  sample_->setObjectName("sampleVideoButton");
  sample_->setToolTip(
      tr("Draw a new video from the VGPDS model trained on this clip: latent paths from its "
         "temporal prior after the last training frame, each frame from its mapping. The "
         "video opens as a new data set and plays."));
  sample_->setEnabled(false);
  controls->addWidget(sample_);
  layout->addLayout(controls);
  panels_ = new VideoPanels;
  layout->addWidget(panels_, 1);
  summary_ = new ElidedLabel;
  layout->addWidget(summary_);
  connect(nearestK_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    updateScale();
    refresh();
  });
  connect(sample_, &QPushButton::clicked, this,
          [this] { emit sampleRequested(sampleFrames_->value()); });
  connect(errorOf_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    updateScale();
    refresh();
  });
  setEnabled(false);
  refresh();
}

void VideoDock::setClip(std::shared_ptr<const VideoClipData> clip) {
  clip_ = std::move(clip);
  output_.reset();
  modelStatus_.clear();
  {
    const QSignalBlocker block(nearestK_);
    nearestK_->clear();
    if (clip_) {
      for (std::size_t k = 0; k < clip_->nearest.size(); ++k)
        nearestK_->addItem(QStringLiteral("k=%1").arg(k + 1));
      nearestK_->setCurrentIndex(clip_->bestK() - 1);  // the table's comparator
    }
  }
  setEnabled(clip_ != nullptr);
  const bool sample = clip_ && clip_->isSample();
  nearestK_->setEnabled(!sample);
  errorOf_->setEnabled(!sample);
  panels_->scaleBar()->setVisible(!sample);  // no error to scale
  frame_ = clip_ && !clip_->protocol.test.empty() ? clip_->protocol.test.front() : 0;
  updateScale();
  updateSummary();
  refresh();
  emit clipChanged();
}

void VideoDock::setSamplingAvailable(bool available) { sample_->setEnabled(available); }

int VideoDock::sampleFrameCount() const { return sampleFrames_->value(); }

void VideoDock::setModelOutput(std::shared_ptr<const VideoModelOutput> output) {
  output_ = std::move(output);
  if (output_) modelStatus_.clear();
  updateScale();
  updateSummary();
  refresh();
  emit modelOutputChanged();
}

void VideoDock::setModelStatus(const QString& text) {
  modelStatus_ = text;
  updateSummary();
  refresh();
}

void VideoDock::showClipFrame(int clipFrame) {
  if (!clip_) return;
  frame_ = std::clamp(clipFrame, 0, clip_->clip.frames() - 1);
  refresh();
  emit frameShown(frame_);
}

void VideoDock::setNearestK(int k) {
  if (k >= 1 && k <= nearestK_->count()) nearestK_->setCurrentIndex(k - 1);
}

int VideoDock::nearestK() const { return nearestK_->currentIndex() + 1; }

void VideoDock::setErrorOf(ErrorOf which) {
  errorOf_->setCurrentIndex(which == ErrorOf::Model ? 0 : 1);
}

VideoDock::ErrorOf VideoDock::errorOf() const {
  return errorOf_->currentIndex() == 1 ? ErrorOf::Nearest : ErrorOf::Model;
}

void VideoDock::updateScale() {
  scale_ = 1.0;
  if (!clip_ || clip_->nearest.empty()) return;
  const Eigen::MatrixXd truth = clip_->testTruth();
  const bool model = errorOf() == ErrorOf::Model && output_ && output_->testReconstructed.size();
  const Eigen::MatrixXd& prediction =
      model ? output_->testReconstructed : clip_->nearest[static_cast<std::size_t>(nearestK() - 1)];
  scale_ = niceErrorScale(largestMissingError(prediction, truth, clip_->protocol.missing));
  panels_->scaleBar()->setScale(scale_);
}

void VideoDock::updateSummary() { summary_->setFullText(summary()); }

QString VideoDock::summary() const {
  if (!clip_) return {};
  if (clip_->isSample())
    return tr("Sampled from %1: %2 frames at %3 fps (File > Export Video Reconstruction "
              "writes it)")
        .arg(clip_->sampledFrom)
        .arg(clip_->clip.frames())
        .arg(clip_->clip.fps, 0, 'g', 4);
  QString text = tr("MAE per missing pixel, grey levels, %1 test frames:").arg(clip_->testFrames());
  if (output_ && output_->testReconstructed.size() > 0)
    text += tr(" model %1 (MSE %2);")
                .arg(output_->errors.mae, 0, 'f', 2)
                .arg(output_->errors.mse, 0, 'f', 1);
  else if (!modelStatus_.isEmpty())
    text += QLatin1Char(' ') + modelStatus_ + QLatin1Char(';');
  for (std::size_t k = 0; k < clip_->nearestErrors.size(); ++k)
    text += tr(" NN k=%1 %2").arg(k + 1).arg(clip_->nearestErrors[k].mae, 0, 'f', 2);
  return text;
}

void VideoDock::refresh() {
  using P = VideoPanels;
  if (!clip_) {
    for (int p = 0; p < P::PanelCount; ++p)
      panels_->panel(static_cast<P::Panel>(p))->setImage({}, p == 0 ? tr("No video") : QString());
    return;
  }
  const VideoFrames& clip = clip_->clip;
  const int w = clip.width, h = clip.height;
  const Eigen::RowVectorXd truth = clip.values.row(frame_);
  if (clip_->isSample()) {  // nothing was observed: one panel, the drawn frame
    info_->setFullText(
        tr("%1: sampled frame %2 of %3").arg(clip_->name).arg(frame_ + 1).arg(clip.frames()));
    panels_->panel(P::Original)->setImage(videoFrameImage(truth, w, h));
    panels_->setTitle(P::Original, tr("Sampled"));
    const QString none = tr("A sampled frame: nothing observed to compare with");
    for (const P::Panel p : {P::Observed, P::Vgpds, P::Nearest, P::Error}) {
      panels_->panel(p)->setImage({}, p == P::Observed ? none : QString());
      panels_->setTitle(p, QString());
    }
    return;
  }
  const int test = clip_->testIndexOf(frame_);
  const int train = clip_->trainingIndexOf(frame_);
  const QString modelName = output_ ? tr("model (%1)").arg(output_->label) : tr("model");
  info_->setFullText(
      test >= 0 ? tr("%1: test frame %2 of %3 (clip frame %4 of %5), %6 missing")
                      .arg(clip_->name)
                      .arg(test + 1)
                      .arg(clip_->testFrames())
                      .arg(frame_ + 1)
                      .arg(clip.frames())
                      .arg(QString::fromStdString(clip_->protocol.missingRule))
                : tr("%1: training frame %2 of %3 (clip frame %4 of %5), every pixel observed")
                      .arg(clip_->name)
                      .arg(train + 1)
                      .arg(clip_->trainingFrames())
                      .arg(frame_ + 1)
                      .arg(clip.frames()));

  panels_->panel(P::Original)->setImage(videoFrameImage(truth, w, h));
  panels_->setTitle(P::Original, tr("Original"));
  if (test >= 0) {
    panels_->panel(P::Observed)
        ->setImage(maskedVideoFrameImage(truth, w, h, clip_->protocol.missing));
    panels_->setTitle(P::Observed, tr("Observed (missing masked)"));
  } else {
    panels_->panel(P::Observed)->setImage(videoFrameImage(truth, w, h));
    panels_->setTitle(P::Observed, tr("Observed (training frame)"));
  }

  // The model: the test frame's reconstruction, or the training frame's decoded latent point.
  Eigen::RowVectorXd model;
  if (output_ && test >= 0 && output_->testReconstructed.rows() > test)
    model = output_->testReconstructed.row(test);
  else if (output_ && train >= 0 && output_->trainingDecoded.rows() > train)
    model = output_->trainingDecoded.row(train);
  panels_->setTitle(P::Vgpds, train >= 0 ? modelName + tr(": decoded") : modelName);
  if (model.size() > 0)
    panels_->panel(P::Vgpds)->setImage(videoFrameImage(model, w, h));
  else
    panels_->panel(P::Vgpds)->setImage(
        {}, !modelStatus_.isEmpty() ? modelStatus_
                                    : tr("Train a model on this clip in the Training dock"));

  Eigen::RowVectorXd nearest;
  if (test >= 0 && !clip_->nearest.empty())
    nearest = clip_->nearest[static_cast<std::size_t>(nearestK() - 1)].row(test);
  panels_->setTitle(P::Nearest, tr("NN k=%1").arg(nearestK()));
  if (nearest.size() > 0)
    panels_->panel(P::Nearest)->setImage(videoFrameImage(nearest, w, h));
  else
    panels_->panel(P::Nearest)->setImage({}, tr("Training frame: nothing to fill in"));

  const bool useNearest = errorOf() == ErrorOf::Nearest || model.size() == 0;
  const Eigen::RowVectorXd& compared = useNearest ? nearest : model;
  panels_->setTitle(P::Error, tr("|error|, %1").arg(useNearest ? tr("NN") : tr("model")));
  if (compared.size() > 0)
    panels_->panel(P::Error)->setImage(errorHeatMapImage(compared, truth, w, h, scale_));
  else
    panels_->panel(P::Error)->setImage({}, tr("No reconstruction of this frame"));
}

bool VideoDock::exportPanelsPng(const QString& path, QString* error) {
  const QImage image = panels_->grab().toImage();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (image.isNull() || !image.save(&buffer, "PNG")) {
    if (error) *error = tr("the panels could not be encoded as PNG");
    return false;
  }
  try {
    writeFileAtomically(path.toStdString(), [&bytes](std::ostream& out) {
      out.write(bytes.constData(), static_cast<std::streamsize>(bytes.size()));
    });
  } catch (const std::exception& failure) {
    if (error) *error = QString::fromUtf8(failure.what());
    return false;
  }
  return true;
}

bool VideoDock::hasReconstruction() const {
  if (clip_ && clip_->isSample()) return true;  // the sample is what there is to write
  return clip_ && output_ && output_->testReconstructed.rows() == clip_->testFrames();
}

VideoFrames VideoDock::reconstructedClip() const {
  VideoFrames out;
  if (!hasReconstruction()) return out;
  out = clip_->clip;
  if (clip_->isSample()) return out;
  for (int t = 0; t < clip_->testFrames(); ++t)
    out.values.row(clip_->protocol.test[static_cast<std::size_t>(t)]) =
        output_->testReconstructed.row(t);
  out.codec = "reconstruction";
  return out;
}

}  // namespace motionlab
