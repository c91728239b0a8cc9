#pragma once
// Play / pause, a scrub slider, speed and loop for a sequence of frames, driven by a QTimer
// on the GUI thread and kept on the data's clock: a frame is picked from the time elapsed
// since play started, so frames are dropped when drawing is slower than the data's rate. It
// only counts frames: whoever listens to frameChanged shows them.
#include <QElapsedTimer>
#include <QWidget>

class QCheckBox;
class QComboBox;
class QLabel;
class QSlider;
class QTimer;
class QToolButton;

namespace motionlab {

class PlaybackControls : public QWidget {
  Q_OBJECT

 public:
  explicit PlaybackControls(QWidget* parent = nullptr);

  // A new sequence: frames 0..count-1 at `framesPerSecond`; stops playback, shows frame 0.
  void setSequence(int frameCount, double framesPerSecond);
  int frameCount() const { return frameCount_; }
  int currentFrame() const { return frame_; }
  bool isPlaying() const;
  double speed() const;
  bool loops() const;
  void setLoop(bool loop);
  // The overlay choices the owner offers ("none" is always first); index 0 = none.
  void setOverlayChoices(const QStringList& choices);
  int overlayChoice() const;
  QComboBox* overlayBox() const { return overlay_; }

 public slots:
  void play();
  void pause();
  void setCurrentFrame(int frame);
  void setSpeed(double factor);
  void togglePlay();
  // Moves by `frames` (negative: back), pausing playback; clamped to the sequence.
  void stepFrames(int frames);
  void firstFrame();
  void lastFrame();

 signals:
  void frameChanged(int frame);
  void playingChanged(bool playing);
  void overlayChoiceChanged(int index);
  // The reset-view button was pressed (the owner frames its 3-D views again).
  void resetViewRequested();

 private:
  void tick();
  void updateInterval();
  void updateLabel();
  void restartClock();

  QToolButton* playButton_ = nullptr;
  QSlider* slider_ = nullptr;
  QLabel* label_ = nullptr;
  QComboBox* speed_ = nullptr;
  QCheckBox* loop_ = nullptr;
  QComboBox* overlay_ = nullptr;
  QTimer* timer_ = nullptr;
  int frameCount_ = 0;
  int frame_ = 0;
  double framesPerSecond_ = 30.0;
  QElapsedTimer clock_;  // since playback (re)started at clockFrame_
  int clockFrame_ = 0;
};

}  // namespace motionlab
