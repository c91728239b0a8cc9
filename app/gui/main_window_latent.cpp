// The main window (main_window.h), its latent views: the frame shown marked in both, and a
// point picked in either shown on the skeleton (the first view follows the latest GP model,
// the second the model chosen in it). The docks and their wiring are in main_window.cpp.
#include <QComboBox>
#include <QStatusBar>

#include "app/gui/main_window.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/training_data.h"

namespace motionlab {

void MainWindow::markFrameInLatentViews(int datasetIndex, int sequenceIndex, int frame) {
  // The first view follows the latest GP model; the second shows the model chosen in it.
  const TrainingData* trained = gp_.data.get();
  int t = trainingSequenceOf(trained, gpDataset_, datasetIndex, sequenceIndex);
  if (t >= 0)
    latentPanel_->view()->setSelected(t, frame - trained->rawFrameOffset);
  else
    latentPanel_->view()->setSelected(-1, -1);
  if (!secondLatentPanel_->isVisible()) return;
  const std::shared_ptr<const TrainingData> second = secondLatentPanel_->shownData();
  t = second ? trainingSequenceOf(second.get(),
                                  datasetIndexNamed(QString::fromStdString(second->datasetName)),
                                  datasetIndex, sequenceIndex)
             : -1;
  if (t >= 0)
    secondLatentPanel_->view()->setSelected(t, frame - second->rawFrameOffset);
  else
    secondLatentPanel_->view()->setSelected(-1, -1);
}

int MainWindow::trainingSequenceOf(const TrainingData* data, int modelDataset, int datasetIndex,
                                   int sequenceIndex) const {
  if (!data || modelDataset < 0 || datasetIndex != modelDataset) return -1;
  for (std::size_t t = 0; t < data->datasetSequence.size(); ++t)
    if (data->datasetSequence[t] == sequenceIndex) return static_cast<int>(t);
  return -1;
}

void MainWindow::onLatentPicked(int trainingSequence, int row) {
  const TrainingData* data = gp_.data.get();
  if (!data || trainingSequence < 0 || trainingSequence >= data->sequenceCount()) return;
  // The overlay then shows the pose the picked latent point decodes to.
  const int gpChoice = playback_->overlayBox()->findText(tr("GP reconstruction"));
  if (gpChoice > 0) playback_->overlayBox()->setCurrentIndex(gpChoice);
  const int sequence = data->datasetSequence[static_cast<std::size_t>(trainingSequence)];
  if (gpDataset_ < 0 || sequence < 0) return;  // a model whose data are not open
  selectFrame(gpDataset_, sequence, rawFrameOfRow(*data, row));
}

void MainWindow::onSecondLatentPicked(int trainingSequence, int row) {
  const std::shared_ptr<const TrainingData> data = secondLatentPanel_->shownData();
  if (!data || trainingSequence < 0 || trainingSequence >= data->sequenceCount()) return;
  const int dataset = datasetIndexNamed(QString::fromStdString(data->datasetName));
  const int sequence = data->datasetSequence[static_cast<std::size_t>(trainingSequence)];
  if (dataset < 0 || sequence < 0) {
    statusBar()->showMessage(tr("The data set this model was trained on (%1) is not open")
                                 .arg(QString::fromStdString(data->datasetName)),
                             4000);
    return;
  }
  selectFrame(dataset, sequence, rawFrameOfRow(*data, row));
}

}  // namespace motionlab
