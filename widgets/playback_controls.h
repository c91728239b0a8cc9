#pragma once
// Play / pause, a scrub slider, speed and loop for a sequence of frames, driven by a QTimer
// on the GUI thread. It only counts frames: whoever listens to frameChanged shows them.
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

 signals:
  void frameChanged(int frame);
  void playingChanged(bool playing);
  void overlayChoiceChanged(int index);

 private:
  void tick();
  void updateInterval();
  void updateLabel();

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
};

}  // namespace motionlab
