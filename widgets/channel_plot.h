#pragma once
// The dataset browser's channel plot: the raw channels of one sequence against the frame
// index (QCustomPlot; seconds on the top axis when the frame rate is known, the channel's
// unit on the value axis), all of them as thin lines or one picked channel (hover names a
// line), with the current playback frame as a vertical line. Shows data; computes nothing.
#include <Eigen/Core>
#include <QStringList>
#include <QWidget>

class QComboBox;
class QCPItemStraightLine;
class QCustomPlot;
class QLabel;

namespace motionlab {

class ElidedLabel;

class ChannelPlot : public QWidget {
  Q_OBJECT

 public:
  explicit ChannelPlot(QWidget* parent = nullptr);

  // frames: one row per frame, one column per channel (names may be empty: "channel k").
  // Keeps the picked channel when the new sequence has it, else shows all channels.
  // framesPerSecond > 0 adds the time in seconds on the top axis.
  void setSequence(const QString& name, const Eigen::MatrixXd& frames,
                   const QStringList& channelNames, double framesPerSecond = 0.0);
  // The title as it reads in full (the label elides it when narrow; its tool tip has it all).
  QString title() const;
  // "degrees" for rotation channels (ASF rx/ry/rz, BVH Xrotation...), "length" for
  // positions, "" when the name does not say.
  static QString channelUnit(const QString& channelName);
  void clear();
  // The playback position: the vertical line moves there (clamped to the sequence).
  void setCurrentFrame(int frame);
  int currentFrame() const { return currentFrame_; }

  // -1: all channels; otherwise the one channel shown.
  void setShownChannel(int channel);
  int shownChannel() const { return shownChannel_; }
  int channelCount() const { return static_cast<int>(frames_.cols()); }
  int frameCount() const { return static_cast<int>(frames_.rows()); }

  QCustomPlot* plot() const { return plot_; }
  QComboBox* channelBox() const { return channels_; }
  // Where the frame line is drawn, in frames (x of the line).
  double frameLinePosition() const;

 private:
  void rebuildGraphs();
  void updateSecondsAxis();
  bool event(QEvent* event) override;  // tool tips: the channel under the pointer

  QCustomPlot* plot_ = nullptr;
  QComboBox* channels_ = nullptr;
  ElidedLabel* title_ = nullptr;
  double framesPerSecond_ = 0.0;
  QCPItemStraightLine* frameLine_ = nullptr;
  Eigen::MatrixXd frames_;
  QStringList names_;
  int shownChannel_ = -1;
  int currentFrame_ = 0;
  bool haveBuffers_ = false;   // replotted once: the line's layer can be redrawn alone
  bool replotQueued_ = false;  // a full replot is on its way
};

}  // namespace motionlab
