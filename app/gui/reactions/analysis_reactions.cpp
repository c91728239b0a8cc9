// TaylorReconstructionReaction (analysis_reactions.h).
#include "app/gui/reactions/analysis_reactions.h"

#include <QAction>
#include <QDialog>
#include <QVBoxLayout>

#include "app/gui/main_window.h"
#include "core/gp/gp_latent_model.h"
#include "core/rbm/crbm.h"
#include "widgets/taylor_panel.h"
#include "widgets/training_dashboard.h"

namespace motionlab {

TaylorReconstructionReaction::TaylorReconstructionReaction(QAction* parent, MainWindow& window)
    : Reaction(parent), window_(window) {
  parent->setToolTip(
      tr("Fill in the right leg or the upper body of CMU-35 trial 35_29 (frames 63-124) with a "
         "trained model or a Table 1 method, and see Taylor's SC and RA and the frames"));
  connect(window.dashboard(), &TrainingDashboard::trainingFinished, this,
          [this] { refreshModels(); });
  connect(&window, &MainWindow::modelLoadFinished, this, [this] { refreshModels(); });
}

void TaylorReconstructionReaction::onTriggered() {
  if (!dialog_) {
    // A window of its own beside the main one (not modal: the main window stays usable).
    dialog_ = new QDialog(&window_);
    dialog_->setObjectName("taylorDialog");
    dialog_->setWindowTitle(tr("Taylor reconstruction of 35_29 – MotionLab"));
    panel_ = new TaylorPanel;
    panel_->setObjectName("taylorPanel");
    auto* layout = new QVBoxLayout(dialog_);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(panel_);
    dialog_->resize(880, 480);  // inside a 1366x768 screen at 150% (910 x 512 logical)
  }
  refreshModels();
  dialog_->show();
  dialog_->raise();
  dialog_->activateWindow();
}

void TaylorReconstructionReaction::refreshModels() {
  if (!panel_ || panel_->isRunning()) return;  // a run keeps the models it started with
  const GpSnapshot& gp = window_.latestGpModel();
  const CrbmEpochUpdate& crbm = window_.latestCrbm();
  QString gpName, crbmName;
  if (gp.model) {
    const QString data = gp.data && !gp.data->datasetName.empty()
                             ? QString::fromStdString(gp.data->datasetName)
                             : tr("its own data");
    gpName = tr("%1, Q %2, %3 sequences of %4")
                 .arg(QString::fromStdString(latentModelName(gp.model->options().kind)))
                 .arg(gp.model->latentDim())
                 .arg(gp.model->sequences().size())
                 .arg(data);
  }
  if (crbm.model)
    crbmName = tr("order %1, %2 hidden units, %3 epochs")
                   .arg(crbm.model->order)
                   .arg(crbm.model->hiddenCount())
                   .arg(crbm.epoch);
  panel_->setModels(gp.model, gpName, crbm.model, crbmName);
}

}  // namespace motionlab
