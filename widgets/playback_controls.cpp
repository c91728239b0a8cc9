// PlaybackControls (playback_controls.h): the buttons, the slider and the clock.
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
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace motionlab {

PlaybackControls::PlaybackControls(QWidget* parent) : QWidget(parent) {
  playButton_ = new QToolButton;
  playButton_->setObjectName("playButton");
  playButton_->setCheckable(true);
  playButton_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  playButton_->setToolTip(tr("Play / pause (Space); Left / Right step a frame, Home / End jump"));
  connect(playButton_, &QToolButton::toggled, this, [this](bool on) { on ? play() : pause(); });

  slider_ = new QSlider(Qt::Horizontal);
  slider_->setObjectName("frameSlider");
  slider_->setRange(0, 0);
  slider_->setToolTip(tr("The frame shown; drag to scrub"));
  connect(slider_, &QSlider::valueChanged, this, [this](int frame) {
    setCurrentFrame(frame);
    if (isPlaying()) restartClock();  // playback goes on from the frame picked
  });

  label_ = new QLabel;
  label_->setObjectName("frameLabel");
  label_->setMinimumWidth(label_->fontMetrics().horizontalAdvance(QStringLiteral("0000 / 0000")));

  speed_ = new QComboBox;
  speed_->setObjectName("speedCombo");
  for (double factor : {0.25, 0.5, 1.0, 2.0, 4.0})
    speed_->addItem(QStringLiteral("%1×").arg(factor), factor);
  speed_->setCurrentIndex(2);
  speed_->setToolTip(tr("Playback speed relative to the data's frame rate (1×: real time)"));
  connect(speed_, &QComboBox::currentIndexChanged, this, [this] {
    updateInterval();
    restartClock();
  });

  loop_ = new QCheckBox(tr("loop"));
  loop_->setObjectName("loopCheck");
  loop_->setChecked(true);
  loop_->setToolTip(tr("Start again from the first frame after the last"));

  overlay_ = new QComboBox;
  overlay_->setObjectName("overlayCombo");
  overlay_->setToolTip(tr("A second skeleton over the original"));
  setOverlayChoices({});
  connect(overlay_, &QComboBox::currentIndexChanged, this, &PlaybackControls::overlayChoiceChanged);

  auto* resetView = new QToolButton;
  resetView->setObjectName("resetViewButton");
  resetView->setText(tr("Reset view"));
  resetView->setToolTip(tr("Frame the skeleton and the latent space again (R)"));
  connect(resetView, &QToolButton::clicked, this, &PlaybackControls::resetViewRequested);

  timer_ = new QTimer(this);
  timer_->setTimerType(Qt::PreciseTimer);
  connect(timer_, &QTimer::timeout, this, &PlaybackControls::tick);

  // Two rows: on a small screen the centre is narrower than all of it in one.
  auto* transport = new QHBoxLayout;
  transport->addWidget(playButton_);
  transport->addWidget(slider_, 1);
  transport->addWidget(label_);
  auto* options = new QHBoxLayout;
  options->addWidget(new QLabel(tr("speed")));
  options->addWidget(speed_);
  options->addWidget(loop_);
  options->addSpacing(6);
  options->addWidget(new QLabel(tr("overlay")));
  options->addWidget(overlay_);
  options->addStretch(1);
  options->addWidget(resetView);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  layout->setSpacing(2);
  layout->addLayout(transport);
  layout->addLayout(options);
  // The overlay names may be long: the combo shrinks with the window, the popup shows all.
  overlay_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  overlay_->setMinimumContentsLength(13);  // "GP reconstruction" in full (proportional text)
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
  restartClock();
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
  // Already paused: nothing to redraw. (Authoring pauses on every step of a drag; a new icon
  // each time relaid the controls and repainted half the window per step.)
  if (!was && !playButton_->isChecked()) return;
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

void PlaybackControls::togglePlay() { isPlaying() ? pause() : play(); }

void PlaybackControls::stepFrames(int frames) {
  pause();
  setCurrentFrame(frame_ + frames);
}

void PlaybackControls::firstFrame() { stepFrames(-frameCount_); }

void PlaybackControls::lastFrame() { stepFrames(frameCount_); }

void PlaybackControls::restartClock() {
  clock_.start();
  clockFrame_ = frame_;
}

// The frame the clock says, not the next one: when a draw takes longer than a frame lasts,
// the frames in between are skipped and the motion keeps the data's time.
void PlaybackControls::tick() {
  const double perSecond = framesPerSecond_ * std::max(0.01, speed());
  const auto elapsedFrames = static_cast<long long>(clock_.nsecsElapsed() * 1e-9 * perSecond);
  const long long due = clockFrame_ + elapsedFrames;
  if (due < frameCount_) {
    if (due != frame_) setCurrentFrame(static_cast<int>(due));
  } else if (loops()) {
    setCurrentFrame(static_cast<int>(due % frameCount_));
    restartClock();
  } else {
    setCurrentFrame(frameCount_ - 1);
    pause();
  }
}

// Ticks at the data's rate, at most ~60 per second (a faster timer only redraws more often).
void PlaybackControls::updateInterval() {
  const double perSecond = framesPerSecond_ * std::max(0.01, speed());
  timer_->setInterval(std::max(16, static_cast<int>(std::lround(1000.0 / perSecond))));
}

void PlaybackControls::updateLabel() {
  label_->setText(frameCount_ > 0 ? QStringLiteral("%1 / %2").arg(frame_ + 1).arg(frameCount_)
                                  : QStringLiteral("– / –"));
}

}  // namespace motionlab
