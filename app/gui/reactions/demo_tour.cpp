// DemoTourPanel and DemoTourReaction (demo_tour.h): the steps of the guided demo.
#include "app/gui/reactions/demo_tour.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>

#include <memory>

#include "app/gui/main_window.h"
#include "widgets/channel_plot.h"
#include "widgets/playback_controls.h"
#include "widgets/training_dashboard.h"

namespace motionlab {

namespace {

// The CMU-35 benchmark on screen and picked for training (opened when it is not open yet).
void showBenchmark(MainWindow& window, const std::function<void()>& then = {}) {
  const int open = window.datasetIndexNamed(QStringLiteral("cmu35"));
  if (open >= 0) {
    window.showDataset(open);
    if (then) then();
    return;
  }
  auto once = std::make_shared<QMetaObject::Connection>();
  *once = QObject::connect(&window, &MainWindow::datasetLoadFinished, &window,
                           [once, then](bool succeeded) {
                             QObject::disconnect(*once);
                             if (succeeded && then) then();
                           });
  window.openDatasetInBackground(QStringLiteral("cmu35"));
}

}  // namespace

DemoTourPanel::DemoTourPanel(MainWindow& window) : QWidget(&window, Qt::Tool), window_(window) {
  setObjectName("demoTour");
  setWindowTitle(tr("MotionLab demo tour"));
  // Large type: readable from the back of a room.
  QFont large = font();
  large.setPointSizeF(large.pointSizeF() * 1.35);
  setFont(large);
  title_ = new QLabel;
  QFont bold = large;
  bold.setBold(true);
  bold.setPointSizeF(large.pointSizeF() * 1.2);
  title_->setFont(bold);
  text_ = new QLabel;
  text_->setObjectName("demoTourText");
  text_->setWordWrap(true);
  text_->setTextFormat(Qt::RichText);
  text_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  counter_ = new QLabel;
  back_ = new QPushButton(tr("Back"));
  back_->setObjectName("demoTourBack");
  next_ = new QPushButton(tr("Next"));
  next_->setObjectName("demoTourNext");
  next_->setDefault(true);
  connect(back_, &QPushButton::clicked, this, [this] { goTo(current_ - 1); });
  connect(next_, &QPushButton::clicked, this, [this] {
    if (current_ + 1 < stepCount())
      goTo(current_ + 1);
    else
      close();
  });
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(counter_);
  buttons->addStretch(1);
  buttons->addWidget(back_);
  buttons->addWidget(next_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(title_);
  layout->addWidget(text_, 1);
  layout->addLayout(buttons);

  TrainingDashboard* dashboard = window.dashboard();
  steps_ = {
      {tr("Motion capture data"),
       tr("This is CMU subject 35: 33 walks and jogs, 62 joint angles per frame at 30 frames per "
          "second. The skeleton plays the first walk (<b>Space</b> pauses, <b>Left</b> / "
          "<b>Right</b> step). Below the list, the channel plot shows every joint angle over "
          "time; the dashed line is the frame on screen."),
       [this] {
         showBenchmark(window_, [this] {
           window_.selectFrame(window_.datasetIndexNamed(QStringLiteral("cmu35")), 0, 0);
           window_.playback()->play();
         });
       }},
      {tr("One joint"),
       tr("The channel plot now shows the left hip's forward swing alone (lfemur.rx, degrees). "
          "A walk is nearly periodic: the models below learn that structure from 31 trials."),
       [this] {
         const int channel =
             window_.channelPlot()->channelBox()->findText(QStringLiteral("lfemur.rx"));
         if (channel > 0) window_.channelPlot()->setShownChannel(channel - 1);
       }},
      {tr("Train a VGPDS"),
       tr("A small VGPDS trains on four trials (the Training dock). Watch the <b>variational "
          "lower bound</b> rise, and the <b>ARD weights</b>: the model switches off the latent "
          "dimensions it does not need."),
       [this, dashboard] {
         showBenchmark(window_, [dashboard] {
           if (dashboard->isRunning()) return;
           TrainingSettings s;
           s.family = ModelFamily::Vgpds;
           s.maxSequences = 4;
           s.latentDim = 5;
           s.inducing = 30;
           s.iterations = 80;
           dashboard->setSettings(s);
           dashboard->start();
         });
       }},
      {tr("The latent space"),
       tr("The <i>Latent space</i> dock shows every frame as a point in the model's three "
          "strongest dimensions, one line per trial: a walk is a loop. Click a point: the "
          "skeleton shows the pose the model decodes from it."),
       {}},
      {tr("Train a CRBM"),
       tr("A conditional RBM learns to generate the next frame from the last six. Watch the "
          "<b>reconstruction error</b> fall and the two <b>free energies</b>: a widening gap "
          "between training and held-out frames would mean overfitting."),
       [this, dashboard] {
         showBenchmark(window_, [dashboard] {
           auto start = [dashboard] {
             TrainingSettings s;
             s.family = ModelFamily::Crbm;
             s.hidden = 100;
             s.epochs = 30;
             s.aisEveryEpochs = 10;
             dashboard->setSettings(s);
             dashboard->start();
           };
           if (!dashboard->isRunning()) {
             start();
             return;
           }
           // The VGPDS run ends first (its model is kept), then the CRBM starts.
           auto once = std::make_shared<QMetaObject::Connection>();
           *once = QObject::connect(dashboard, &TrainingDashboard::trainingFinished, dashboard,
                                    [once, start] {
                                      QObject::disconnect(*once);
                                      QTimer::singleShot(0, start);
                                    });
           dashboard->cancel();
         });
       }},
      {tr("Generated motion"),
       tr("Pick <b>CRBM generation</b> in the overlay box under the skeleton: a second "
          "skeleton walks on from the trial's first frames, generated frame by frame. Press "
          "<b>Space</b> to play."),
       [this] {
         QComboBox* overlay = window_.playback()->overlayBox();
         const int crbm = overlay->findText(tr("CRBM generation"));
         if (crbm > 0) overlay->setCurrentIndex(crbm);
       }},
      {tr("Next steps"),
       tr("<b>Ctrl+S</b> saves the model; File &gt; Export Motion writes a generation as BVH. "
          "Help &gt; User guide (<b>F1</b>) explains every plot and model; "
          "<code>motionlab-cli reproduce cmu35</code> runs the published table."),
       {}},
  };
}

void DemoTourPanel::goTo(int step) {
  if (step < 0 || step >= stepCount()) return;
  current_ = step;
  const Step& s = steps_[static_cast<std::size_t>(step)];
  title_->setText(s.title);
  text_->setText(s.text);
  counter_->setText(tr("Step %1 of %2").arg(step + 1).arg(stepCount()));
  back_->setEnabled(step > 0);
  next_->setText(step + 1 < stepCount() ? tr("Next") : tr("Close"));
  if (s.enter) s.enter();
}

DemoTourReaction::DemoTourReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {}

void DemoTourReaction::onTriggered() {
  auto* panel = window_.findChild<DemoTourPanel*>(QStringLiteral("demoTour"));
  if (!panel) {
    panel = new DemoTourPanel(window_);
    panel->resize(520, 300);
    // Beside the main window's top-right corner, inside the screen.
    panel->move(window_.geometry().topRight() - QPoint(panel->width() + 20, -60));
  }
  panel->show();
  panel->raise();
  if (panel->currentStep() < 0) panel->goTo(0);
}

}  // namespace motionlab
