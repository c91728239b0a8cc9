#pragma once
// The Video dock's widget: one frame of a clip in five panels (video_panels.h) with the k of
// the nearest-neighbour panel, which reconstruction the error map shows, and the missing-pixel
// errors of the whole test set. A test frame shows its missing pixels masked and reconstructed
// (by the GP model once there is one, and by k-NN); a training frame is fully observed and
// shows what the model decodes its latent point to. Whoever plays the clip calls
// showClipFrame (the window: its playback controls and the latent view's picks).
#include <QWidget>
#include <memory>

#include "widgets/video_data.h"
#include "widgets/video_panels.h"

class QComboBox;
class QPushButton;
class QSpinBox;

namespace motionlab {

class ElidedLabel;

class VideoDock : public QWidget {
  Q_OBJECT

 public:
  explicit VideoDock(QWidget* parent = nullptr);

  // A new clip (null: none); the model output is cleared and the first test frame shown.
  void setClip(std::shared_ptr<const VideoClipData> clip);
  const std::shared_ptr<const VideoClipData>& clip() const { return clip_; }
  // What a GP model trained on the clip gives (null: no model). Shown at once.
  void setModelOutput(std::shared_ptr<const VideoModelOutput> output);
  const std::shared_ptr<const VideoModelOutput>& modelOutput() const { return output_; }
  // Whether the Sample button may draw from a model (the window knows whether a VGPDS model
  // trained on this clip exists).
  void setSamplingAvailable(bool available);
  int sampleFrameCount() const;
  // What the model panel says while it has no image ("Reconstructing…").
  void setModelStatus(const QString& text);

  // Shows clip frame `clipFrame` (0-based, clamped to the clip).
  void showClipFrame(int clipFrame);
  int currentClipFrame() const { return frame_; }
  // The nearest-neighbour panel's k (1..the clip's largest).
  void setNearestK(int k);
  int nearestK() const;
  enum class ErrorOf { Model, Nearest };
  // Which reconstruction the heat map compares with the truth (the model's when it has one).
  void setErrorOf(ErrorOf which);
  ErrorOf errorOf() const;
  // The heat map's top value (grey levels) for the current clip and reconstruction.
  double errorScale() const { return scale_; }
  VideoPanels* panels() const { return panels_; }
  QString summary() const;

  // The five panels as one PNG (atomically); false with the reason in `error`.
  bool exportPanelsPng(const QString& path, QString* error = nullptr);
  // The clip with every test frame's missing pixels from the model's reconstruction (empty
  // values when there is none yet), for writing as MP4 / AVI / PNG frames; a sampled clip as
  // it is.
  VideoFrames reconstructedClip() const;
  bool hasReconstruction() const;

 signals:
  void clipChanged();
  void modelOutputChanged();
  void frameShown(int clipFrame);
  // The Sample button: draw a new video of `frames` frames from the model.
  void sampleRequested(int frames);

 private:
  void refresh();
  void updateScale();
  void updateSummary();

  std::shared_ptr<const VideoClipData> clip_;
  std::shared_ptr<const VideoModelOutput> output_;
  QString modelStatus_;
  int frame_ = 0;
  double scale_ = 1.0;
  ElidedLabel* info_ = nullptr;
  ElidedLabel* summary_ = nullptr;
  QComboBox* nearestK_ = nullptr;
  QComboBox* errorOf_ = nullptr;
  QSpinBox* sampleFrames_ = nullptr;
  QPushButton* sample_ = nullptr;
  VideoPanels* panels_ = nullptr;
};

}  // namespace motionlab
