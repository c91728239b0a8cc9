#pragma once
// The training dock: pick a model and its settings, start / pause / resume / cancel, and watch
// live plots (bound or reconstruction error and free energies, ARD weights, speed, the CRBM's
// AIS held-out log-likelihood with its band). Training runs on a worker thread
// (training_worker.h); only value types come back.
#include <QColor>
#include <QVector>
#include <QWidget>
#include <deque>
#include <memory>
#include <vector>

#include "widgets/training_types.h"

class QCheckBox;
class QComboBox;
class QCPBars;
class QCPGraph;
class QCustomPlot;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QResizeEvent;
class QScrollArea;
class QSpinBox;
class QStackedWidget;
class QThread;

namespace motionlab {

struct Dataset;
class CancellableObserver;
class TrainingWorker;

class TrainingDashboard : public QWidget {
  Q_OBJECT

 public:
  explicit TrainingDashboard(QWidget* parent = nullptr);
  // Cancels a run that is under way and waits for its worker thread to end.
  ~TrainingDashboard() override;

  // The data set the next run trains on (null: Start is disabled).
  void setDataset(std::shared_ptr<const Dataset> dataset);
  // The form's values; setSettings fills the form (the model picks its page; a time kernel
  // outside vgpdsTimeKernelChoices() throws std::invalid_argument).
  TrainingSettings settings() const;
  void setSettings(const TrainingSettings& settings);

  bool isRunning() const { return worker_ != nullptr; }
  bool isPaused() const { return paused_; }
  // Paused and the worker is held (it has reached its pause point): Step is possible.
  bool isHeld() const { return held_; }
  // An AIS estimate of the latest run is under way (those of earlier runs are cancelled and
  // dropped when a run starts).
  bool isAisRunning() const;

  // A short name of a run's settings for the previous-run legend: "PCD-1" / "CD-3" (CRBM,
  // with the hidden units and learning rate when they are not the defaults), "VGPDS Q 9 M 100".
  static QString runLabel(const TrainingSettings& settings);
  // The previous run's curves are kept (grey, dashed) in the plots of the next run of the
  // same kind (GP or CRBM); hidden while showPrevious is off.
  QString previousRunLabel() const { return previousLabel_; }
  void setShowPrevious(bool show);

  // The plots as one PNG; the curves as CSV (series,x,y), the shown previous run's curves
  // included under their legend names ("previous PCD-1: reconstruction error").
  // False when writing fails.
  bool exportPng(const QString& path);
  // The plots as a figure (widgets/figure_export.h): "*.svg" and "*.pdf" as vectors, "*.png"
  // at `scale` times the screen's pixels (2 or 3 for print). False, with the reason in
  // `error`, when the format is unknown or writing fails.
  bool exportFigure(const QString& path, double scale = 2.0, QString* error = nullptr);
  bool exportCsv(const QString& path) const;

  // The model of the latest run, once it has finished or was cancelled (GP: the model at the
  // best point found; CRBM: after its last complete epoch). None while a run is under way.
  bool hasSavableModel() const;
  ModelFamily savableFamily() const { return lastFamily_; }
  // Writes that model on the thread pool (GP: io/gp_model_file.h, CRBM: io/crbm_file.h, both
  // atomic) and emits modelSaved. False when there is nothing to save or a save is under way.
  bool saveModel(const QString& path);
  // The optimiser's accepted iterations (GP) or the epochs of the run shown: the objective
  // plot's last point, as the progress, the status and a saved model's description say.
  int lastIteration() const { return lastIteration_; }
  // The objective plot on its last kRecentSpan iterations / epochs only (the "Last N" box).
  void setRecentOnly(bool recent);
  static constexpr int kRecentSpan = 50;

 public slots:
  void start();
  void pause();
  void resume();
  // While held paused: one more iteration (GP) or epoch (CRBM), then paused again.
  void step();
  void cancel();

 signals:
  void trainingStarted(motionlab::ModelFamily family);
  void gpSnapshot(const motionlab::GpSnapshot& snapshot);
  void crbmEpoch(const motionlab::CrbmEpochUpdate& update);
  // The checkpoint a CRBM run kept (its 20 s rollout closest to the data's spread): the
  // model Save model writes and the window generates with from then on.
  void crbmCheckpointChosen(const motionlab::CrbmEpochUpdate& update);
  void aisUpdated(const motionlab::AisUpdate& update);
  void trainingFinished(bool cancelled, const QString& error);
  // error is empty when the file was written.
  void modelSaved(const QString& path, const QString& error);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void buildForm();
  void buildPlots();
  void preparePlots(ModelFamily family);
  void updateButtons();
  // Copies the curves of the run that is about to be replaced, to show beside the next one.
  void keepPreviousRun();
  void addPreviousGraphs(ModelFamily family);
  void onGpSnapshot(const GpSnapshot& snapshot);
  void onCrbmEpoch(const CrbmEpochUpdate& update);
  void onCrbmCheckpointChosen(const CrbmEpochUpdate& update);
  void startAis(const CrbmEpochUpdate& update);
  void startNextAis();
  void rescaleObjective();
  void onFinished(bool cancelled, const QString& error);
  void exportFigureInteractive();
  void exportCsvInteractive();
  void saveModelInteractive();

  std::shared_ptr<const Dataset> dataset_;
  TrainingSettings base_;
  TrainingWorker* worker_ = nullptr;
  QThread* thread_ = nullptr;
  bool paused_ = false;
  bool held_ = false;
  bool cancelling_ = false;
  ModelFamily runningFamily_ = ModelFamily::Vgpds;
  // The latest run's model and what it was trained with (for Save model...).
  ModelFamily lastFamily_ = ModelFamily::Vgpds;
  TrainingSettings lastSettings_;
  std::shared_ptr<const GpLatentModel> lastGpModel_;
  std::shared_ptr<const Crbm> lastCrbmModel_;
  int chosenEpoch_ = 0;  // the checkpoint kept by the last CRBM run (0: none)
  double chosenError_ = 0.0;
  QString lastDatasetName_;
  QString stopReason_;  // why the last GP fit ended
  bool saving_ = false;
  int aisEvery_ = 0;
  std::shared_ptr<CancellableObserver> aisCancel_;
  int aisRunning_ = 0;
  std::deque<CrbmEpochUpdate> aisQueue_;  // epochs due for an estimate, waiting their turn
  int lastIteration_ = 0;                 // the objective plot's last iteration / epoch
  int trainedCount_ = 0;                  // ... of the latest finished or cancelled run

  QComboBox* model_ = nullptr;
  QSpinBox* sequences_ = nullptr;
  QCheckBox* walksOnly_ = nullptr;
  QStackedWidget* pages_ = nullptr;
  QSpinBox* latentDim_ = nullptr;
  QSpinBox* inducing_ = nullptr;
  QSpinBox* iterations_ = nullptr;
  QSpinBox* snapshotEvery_ = nullptr;
  QSpinBox* order_ = nullptr;
  QSpinBox* hidden_ = nullptr;
  QSpinBox* cdSteps_ = nullptr;
  QCheckBox* persistent_ = nullptr;
  QCheckBox* sequenceOffsets_ = nullptr;
  QComboBox* optimiser_ = nullptr;
  QComboBox* timeKernel_ = nullptr;  // VGPDS only
  QSpinBox* epochs_ = nullptr;
  QDoubleSpinBox* learningRate_ = nullptr;
  QSpinBox* aisEveryBox_ = nullptr;
  QSpinBox* selectEvery_ = nullptr;
  QPushButton* startButton_ = nullptr;
  QPushButton* pauseButton_ = nullptr;
  QPushButton* resumeButton_ = nullptr;
  QPushButton* stepButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QCheckBox* showPrevious_ = nullptr;
  QCheckBox* recentOnly_ = nullptr;
  QScrollArea* settingsScroll_ = nullptr;
  QPushButton* exportButton_ = nullptr;
  QPushButton* csvButton_ = nullptr;
  QPushButton* saveButton_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;

  QWidget* plotArea_ = nullptr;
  QCustomPlot* objectivePlot_ = nullptr;  // GP bound; CRBM reconstruction and free energies
  QCustomPlot* detailPlot_ = nullptr;     // GP ARD weights; CRBM AIS estimate
  QCustomPlot* ratePlot_ = nullptr;       // iterations or epochs per second
  QCPBars* ardBars_ = nullptr;

  // The previous run's curves: plot, value axis on the right, series name, points.
  struct PreviousCurve {
    QCustomPlot* plot = nullptr;
    bool rightAxis = false;
    QString series;
    QColor colour;
    QVector<double> keys, values;
  };
  std::vector<PreviousCurve> previous_;
  bool previousGp_ = false;
  QString previousLabel_;
  bool hasRun_ = false;  // a run has started since construction
};

}  // namespace motionlab
