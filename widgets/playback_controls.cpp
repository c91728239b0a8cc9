#include "widgets/playback_controls.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QStyle>
#include <QTimer>
#include <QToolButton>

#include <algorithm>
#include <cmath>

namespace motionlab {

PlaybackControls::PlaybackControls(QWidget* parent) : QWidget(parent) {
  playButton_ = new QToolButton;
  playButton_->setObjectName("playButton");
  playButton_->setCheckable(true);
  playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  playButton_->setToolTip(tr("Play / pause"));
  connect(playButton_, &QToolButton::toggled, this, [this](bool on) { on ? play() : pause(); });

  slider_ = new QSlider(Qt::Horizontal);
  slider_->setObjectName("frameSlider");
  slider_->setRange(0, 0);
  connect(slider_, &QSlider::valueChanged, this, &PlaybackControls::setCurrentFrame);

  label_ = new QLabel;
  label_->setObjectName("frameLabel");
  label_->setMinimumWidth(label_->fontMetrics().horizontalAdvance(QStringLiteral("0000 / 0000")));

  speed_ = new QComboBox;
  speed_->setObjectName("speedCombo");
  for (double factor : {0.25, 0.5, 1.0, 2.0, 4.0})
    speed_->addItem(QStringLiteral("%1×").arg(factor), factor);
  speed_->setCurrentIndex(2);
  connect(speed_, &QComboBox::currentIndexChanged, this, [this] { updateInterval(); });

  loop_ = new QCheckBox(tr("loop"));
  loop_->setObjectName("loopCheck");
  loop_->setChecked(true);

  overlay_ = new QComboBox;
  overlay_->setObjectName("overlayCombo");
  overlay_->setToolTip(tr("A second skeleton over the original"));
  setOverlayChoices({});
  connect(overlay_, &QComboBox::currentIndexChanged, this, &PlaybackControls::overlayChoiceChanged);

  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  connect(timer_, &QTimer::timeout, this, &PlaybackControls::tick);

  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->addWidget(playButton_);
  layout->addWidget(slider_, 1);
  layout->addWidget(label_);
  layout->addWidget(new QLabel(tr("speed")));
  layout->addWidget(speed_);
  layout->addWidget(loop_);
  layout->addWidget(new QLabel(tr("overlay")));
  layout->addWidget(overlay_);
  updateInterval();
  updateLabel();
}

void PlaybackControls::setSequence(int frameCount, double framesPerSecond) {
  pause();
  frameCount_ = std::max(0, frameCount);
  framesPerSecond_ = framesPerSecond > 0 ? framesPerSecond : 30.0;
  frame_ = 0;
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, std::max(0, frameCount_ - 1));
    slider_->setValue(0);
  }
  updateInterval();
  updateLabel();
  setEnabled(frameCount_ > 0);
}

bool PlaybackControls::isPlaying() const { return timer_->isActive(); }

double PlaybackControls::speed() const { return speed_->currentData().toDouble(); }

bool PlaybackControls::loops() const { return loop_->isChecked(); }

void PlaybackControls::setLoop(bool loop) { loop_->setChecked(loop); }

void PlaybackControls::setSpeed(double factor) {
  const int index = speed_->findData(factor);
  if (index >= 0) speed_->setCurrentIndex(index);
}

void PlaybackControls::setOverlayChoices(const QStringList& choices) {
  const QString current = overlay_->currentText();
  const QSignalBlocker block(overlay_);
  overlay_->clear();
  overlay_->addItem(tr("none"));
  overlay_->addItems(choices);
  const int keep = overlay_->findText(current);
  overlay_->setCurrentIndex(keep > 0 ? keep : 0);
  if (overlay_->currentIndex() == 0 && !current.isEmpty() && current != tr("none"))
    emit overlayChoiceChanged(0);
}

int PlaybackControls::overlayChoice() const { return overlay_->currentIndex(); }

void PlaybackControls::play() {
  if (frameCount_ < 2 || isPlaying()) return;
  if (frame_ >= frameCount_ - 1) setCurrentFrame(0);
  timer_->start();
  {
    const QSignalBlocker block(playButton_);
    playButton_->setChecked(true);
    playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
  }
  emit playingChanged(true);
}

void PlaybackControls::pause() {
  const bool was = isPlaying();
  timer_->stop();
  {
    const QSignalBlocker block(playButton_);
    playButton_->setChecked(false);
    playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  }
  if (was) emit playingChanged(false);
}

void PlaybackControls::setCurrentFrame(int frame) {
  if (frameCount_ == 0) return;
  frame = std::clamp(frame, 0, frameCount_ - 1);
  if (frame != slider_->value()) {
    const QSignalBlocker block(slider_);
    slider_->setValue(frame);
  }
  if (frame == frame_) return;
  frame_ = frame;
  updateLabel();
  emit frameChanged(frame_);
}

void PlaybackControls::tick() {
  if (frame_ + 1 < frameCount_) {
    setCurrentFrame(frame_ + 1);
  } else if (loops()) {
    setCurrentFrame(0);
  } else {
    pause();
  }
}

void PlaybackControls::updateInterval() {
  const double perSecond = framesPerSecond_ * std::max(0.01, speed());
  timer_->setInterval(std::max(5, static_cast<int>(std::lround(1000.0 / perSecond))));
}

void PlaybackControls::updateLabel() {
  label_->setText(frameCount_ > 0 ? QStringLiteral("%1 / %2").arg(frame_ + 1).arg(frameCount_)
                                  : QStringLiteral("– / –"));
}

}  // namespace motionlab
