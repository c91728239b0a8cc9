// The main window (main_window.h), its files: opening data sets and saved models off the GUI
// thread (a model is linked to the open data set it was trained on), telling a model file from
// other files, closing a data set, and exporting the shown motion. The docks and their wiring
// are in main_window.cpp.
#include "app/gui/main_window.h"

#include <QCloseEvent>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QMimeData>
#include <QSettings>
#include <QUrl>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QHeaderView>
#include <QKeySequence>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QSignalBlocker>
#include <QSplitter>
#include <QStatusBar>
#include <QStringList>
#include <QTimer>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <exception>
#include <fstream>
#include <limits>
#include <type_traits>
#include <utility>
#include <variant>

#include "app/gui/authoring/authoring_controller.h"
#include "app/gui/foot_contacts.h"
#include "app/gui/reactions/demo_tour.h"
#include "app/gui/reactions/file_reactions.h"
#include "app/gui/reactions/help_reactions.h"
#include "app/gui/reactions/view_reactions.h"
#include "app/gui/video_controller.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/motion/skeleton_conversion.h"
#include "core/rbm/crbm.h"
#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/crbm_file.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/gp_model_file.h"
#include "io/project_file.h"
#include "widgets/background_pool.h"
#include "widgets/background_priority.h"
#include "widgets/channel_plot.h"
#include "widgets/latent_models.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"

namespace motionlab {

namespace {

// What a background load hands back to the GUI thread: a data set or the reason there is none.
struct LoadResult {
  std::shared_ptr<const Dataset> dataset;
  QString error;
};

// What a background model load hands back: a GP snapshot or a CRBM update (with the data of
// the open data set it was trained on, when one matches), or the reason there is none.
struct ModelLoadResult {
  bool gp = false;
  GpSnapshot snapshot;
  CrbmEpochUpdate crbm;
  int datasetIndex = -1;
  QString description;
  QString error;
};

bool sameRanges(const std::vector<RowRange>& a, const std::vector<RowRange>& b) {
  return std::equal(
      a.begin(), a.end(), b.begin(), b.end(),
      [](const RowRange& x, const RowRange& y) { return x.start == y.start && x.end == y.end; });
}

// Data set indices to try for a loaded model: the preferred one (if any) first, then the rest.
std::vector<int> searchOrder(int preferred, int count) {
  std::vector<int> order;
  if (preferred >= 0) order.push_back(preferred);
  for (int d = 0; d < count; ++d)
    if (d != preferred) order.push_back(d);
  return order;
}

// The open data set (dashboard's first) whose training rows are exactly the model's: the
// first N training sequences of it, N the model's sequence count. -1 when none is.
int matchGpData(const GpLatentModel& model,
                const std::vector<std::shared_ptr<const Dataset>>& datasets, int preferred,
                TrainingData& matched) {
  const Eigen::MatrixXd rows = model.trainingData();
  for (int d : searchOrder(preferred, static_cast<int>(datasets.size()))) {
    try {
      TrainingData data = prepareTrainingData(*datasets[static_cast<std::size_t>(d)],
                                              static_cast<int>(model.sequences().size()));
      if (data.rows.rows() != rows.rows() || data.rows.cols() != rows.cols() ||
          !sameRanges(data.ranges, model.sequences()))
        continue;
      const double scale = 1.0 + rows.cwiseAbs().maxCoeff();
      if ((data.rows - rows).cwiseAbs().maxCoeff() > 1e-9 * scale) continue;
      matched = std::move(data);
      return d;
    } catch (const std::exception&) {
      continue;  // nothing to train on in that data set
    }
  }
  return -1;
}

// The open data set (dashboard's first) in the CRBM's input representation.
int matchCrbmData(const Crbm& crbm, const std::vector<std::shared_ptr<const Dataset>>& datasets,
                  int preferred, TrainingData& matched) {
  for (int d : searchOrder(preferred, static_cast<int>(datasets.size()))) {
    try {
      TrainingData data = prepareTrainingData(*datasets[static_cast<std::size_t>(d)]);
      if (data.rows.cols() != crbm.inputDimension()) continue;
      matched = std::move(data);
      return d;
    } catch (const std::exception&) {
      continue;
    }
  }
  return -1;
}

ModelLoadResult loadModel(const std::string& path,
                          const std::vector<std::shared_ptr<const Dataset>>& datasets,
                          int preferred) {
  ModelLoadResult result;
  std::ifstream in(path);
  std::string magic;
  in >> magic;
  in.close();
  if (magic == "motionlab-crbm") {
    auto crbm = std::make_shared<const Crbm>(loadCrbmFile(path));
    TrainingData data;
    result.datasetIndex = matchCrbmData(*crbm, datasets, preferred, data);
    if (result.datasetIndex >= 0) result.crbm.data = std::make_shared<const TrainingData>(data);
    result.crbm.epoch = result.crbm.totalEpochs = crbm->trainedEpochs;
    result.crbm.reconstructionError = std::numeric_limits<double>::quiet_NaN();
    result.crbm.trainFreeEnergy = result.crbm.heldOutFreeEnergy = result.crbm.reconstructionError;
    result.crbm.model = crbm;
    return result;
  }
  std::string description;
  auto model = std::make_shared<const GpLatentModel>(loadGpModelFile(path, &description));
  result.gp = true;
  result.description = QString::fromStdString(description);
  TrainingData data;
  result.datasetIndex = matchGpData(*model, datasets, preferred, data);
  if (result.datasetIndex < 0) {
    // Not trained on an open data set: the model's own rows, with no skeleton to show them on.
    data = TrainingData();
    data.rows = model->trainingData();
    data.ranges = model->sequences();
    data.times = model->times();
    for (std::size_t q = 0; q < data.ranges.size(); ++q) {
      data.names.push_back("sequence " + std::to_string(q + 1));
      data.labels.emplace_back();
      data.datasetSequence.push_back(-1);
    }
  }
  GpSnapshot& s = result.snapshot;
  s.iteration = model->trainedIterations();
  s.totalIterations = model->options().iterations;
  s.final = true;
  s.means = model->latentMeans();
  s.variances = model->latentVariances();
  s.ardWeights = model->ardWeights();
  s.noisePrecision = model->noisePrecision();
  s.model = model;
  s.data = std::make_shared<const TrainingData>(std::move(data));
  return result;
}

}  // namespace

void MainWindow::openDatasetInBackground(const QString& nameOrPath, const QString& skeletonPath) {
  statusBar()->showMessage(tr("Opening %1…").arg(nameOrPath));
  const std::string source = nameOrPath.toStdString();
  const std::string skeleton = skeletonPath.toStdString();
  // Parsing 33 motion files takes long enough to freeze the window: do it on the pool.
  auto* watcher = new QFutureWatcher<LoadResult>(this);
  const QString skeletonForRecent = skeletonPath;
  connect(watcher, &QFutureWatcher<LoadResult>::finished, this,
          [this, watcher, nameOrPath, skeletonForRecent] {
            const LoadResult result = watcher->result();
            watcher->deleteLater();
            if (result.dataset) {
              if (nameOrPath != QStringLiteral("cmu35"))
                recent_->remember(nameOrPath, skeletonForRecent);
              addDataset(result.dataset);
              emit datasetLoadFinished(true);
            } else {
              statusBar()->showMessage(tr("Could not open %1").arg(nameOrPath));
              reportError(tr("Could not open %1").arg(nameOrPath), result.error);
              emit datasetLoadFinished(false);
            }
          });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [source, skeleton]() -> LoadResult {
    try {
      return {std::make_shared<const Dataset>(openDataset(source, skeleton)), {}};
    } catch (const std::exception& error) {
      return {nullptr, QString::fromUtf8(error.what())};
    } catch (...) {
      return {nullptr, QStringLiteral("unknown error")};
    }
  }));
}

QString MainWindow::notAModelReason(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly))
    return tr("%1: cannot read the file: %2").arg(path, file.errorString());
  if (isModelFile(path)) return {};
  const QByteArray head = file.readLine(60).trimmed();
  return tr("%1 is not a MotionLab model: a model file starts with 'motionlab-gp-model' or "
            "'motionlab-crbm', this one with '%2'")
      .arg(path, head.isEmpty() ? tr("(nothing: it is empty)") : QString::fromUtf8(head));
}

bool MainWindow::isModelFile(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return false;
  const QByteArray head = file.read(32);
  return head.startsWith("motionlab-gp-model") || head.startsWith("motionlab-crbm");
}

void MainWindow::openFileInBackground(const QString& path, const QString& skeletonPath) {
  if (skeletonPath.isEmpty() && VideoController::isVideoPath(path)) {
    video_->open(path);  // a video file or a folder of frames
  } else if (skeletonPath.isEmpty() && isModelFile(path)) {
    openModelInBackground(path);
  } else if (skeletonPath.isEmpty() && looksLikeProjectFile(path.toStdString())) {
    authoring_->openProject(path);  // an authoring project: its model, then its work
  } else if (QFileInfo(path).suffix().compare(QStringLiteral("model"), Qt::CaseInsensitive) == 0) {
    // The Open dialog offers *.model: say what is wrong with it, not "unknown file type".
    statusBar()->showMessage(tr("Could not open %1").arg(path));
    reportError(tr("Could not open %1").arg(path), notAModelReason(path));
    emit modelLoadFinished(false);
  } else {
    openDatasetInBackground(path, skeletonPath);
  }
}

void MainWindow::openStartupFile(const QString& path) {
  if (path.isEmpty() || !isModelFile(path)) {
    openFileInBackground(path.isEmpty() ? QStringLiteral("cmu35") : path);
    return;
  }
  auto once = std::make_shared<QMetaObject::Connection>();
  *once = connect(this, &MainWindow::datasetLoadFinished, this, [this, once, path] {
    disconnect(*once);
    openModelInBackground(path);
  });
  openDatasetInBackground(QStringLiteral("cmu35"));
}

void MainWindow::openModelInBackground(const QString& path) {
  statusBar()->showMessage(tr("Opening the model %1…").arg(path));
  const std::string file = path.toStdString();
  const std::vector<std::shared_ptr<const Dataset>> datasets = datasets_;  // immutable data
  const int preferred = dashboardDataset_;
  auto* watcher = new QFutureWatcher<ModelLoadResult>(this);
  connect(
      watcher, &QFutureWatcher<ModelLoadResult>::finished, this, [this, watcher, path, datasets] {
        ModelLoadResult result = watcher->result();
        watcher->deleteLater();
        // The data set it matched, where it is now (one closed meanwhile shifts the others).
        if (result.datasetIndex >= 0) {
          const auto matched = datasets[static_cast<std::size_t>(result.datasetIndex)];
          const auto now = std::find(datasets_.begin(), datasets_.end(), matched);
          result.datasetIndex =
              now == datasets_.end() ? -1 : static_cast<int>(now - datasets_.begin());
        }
        if (!result.error.isEmpty()) {
          statusBar()->showMessage(tr("Could not open %1").arg(path));
          reportError(tr("Could not open %1").arg(path), result.error);
          emit modelLoadFinished(false);
          return;
        }
        recent_->remember(path, {});
        openedModel_ = path;
        updateTitle();
        const QString name = QFileInfo(path).fileName();
        if (result.gp) {
          gp_ = result.snapshot;
          gpDataset_ = result.datasetIndex;
          latentPanel_->showSnapshot(gp_);
          latentModels_->offer(gp_, name);
          authoring_->onModelOpened(path);
          statusBar()->showMessage(
              result.datasetIndex >= 0
                  ? tr("Opened %1: %2 latent points, trained on %3")
                        .arg(name)
                        .arg(gp_.means.rows())
                        .arg(QString::fromStdString(
                            datasets_[static_cast<std::size_t>(result.datasetIndex)]->name))
                  : tr("Opened %1: %2 latent points (its training data are not open: no overlay)")
                        .arg(name)
                        .arg(gp_.means.rows()));
        } else {
          crbm_ = result.crbm;
          crbmDataset_ = result.datasetIndex;
          statusBar()->showMessage(
              result.datasetIndex >= 0
                  ? tr("Opened %1: CRBM of order %2, %3 hidden units; generation is offered as an "
                       "overlay")
                        .arg(name)
                        .arg(crbm_.model->order)
                        .arg(crbm_.model->hiddenCount())
                  : tr("Opened %1: open a data set of %2 channels to generate from it")
                        .arg(name)
                        .arg(crbm_.model->inputDimension()));
        }
        updateOverlayChoices();
        recomputeOverlay();
        emit modelLoadFinished(true);
      });
  watcher->setFuture(
      QtConcurrent::run(backgroundPool(), [file, datasets, preferred]() -> ModelLoadResult {
        try {
          return loadModel(file, datasets, preferred);
        } catch (const std::exception& error) {
          ModelLoadResult failed;
          failed.error = QString::fromUtf8(error.what());
          return failed;
        } catch (...) {
          ModelLoadResult failed;
          failed.error = QStringLiteral("unknown error");
          return failed;
        }
      }));
}

bool MainWindow::closeDataset(int datasetIndex) {
  if (datasetIndex < 0 || datasetIndex >= datasetCount()) return false;
  const QString name =
      QString::fromStdString(datasets_[static_cast<std::size_t>(datasetIndex)]->name);
  if (dashboard_->isRunning() && trainedDataset_ == datasetIndex) {
    reportError(tr("Cannot close %1").arg(name),
                tr("A model is training on it: cancel the training first."));
    return false;
  }
  if (hasUnsavedModel() && trainedDataset_ == datasetIndex) {
    const QString question = tr("The %1 model trained on %2 is not saved. Save it before "
                                "closing the data set? (The model stays in the Training dock "
                                "either way, without the data to show it on.)")
                                 .arg(modelFamilyName(dashboard_->savableFamily()), name);
    const UnsavedAnswer answer = askAboutUnsaved(question);
    if (answer == UnsavedAnswer::Cancel) return false;
    if (answer == UnsavedAnswer::Save) {
      const QString path = askModelSavePath();
      // The model is the dashboard's own copy: saving goes on while the data set closes.
      if (path.isEmpty() || !saveModelTo(path)) return false;
    }
  }

  // Every index that names the data set is dropped; those after it move down by one.
  const bool wasShown = currentDataset_ == datasetIndex;
  const bool dashboardLost = dashboardDataset_ == datasetIndex;
  for (int* index :
       {&currentDataset_, &dashboardDataset_, &trainedDataset_, &gpDataset_, &crbmDataset_}) {
    if (*index == datasetIndex)
      *index = -1;
    else if (*index > datasetIndex)
      --*index;
  }
  datasets_.erase(datasets_.begin() + datasetIndex);
  {
    const QSignalBlocker quiet(tree_);  // the tree is renumbered before anyone reads it
    delete tree_->takeTopLevelItem(datasetIndex);
    for (int d = datasetIndex; d < tree_->topLevelItemCount(); ++d) {
      QTreeWidgetItem* top = tree_->topLevelItem(d);
      top->setData(0, kDatasetRole, d);
      for (int s = 0; s < top->childCount(); ++s) top->child(s)->setData(0, kDatasetRole, d);
    }
  }
  if (wasShown) {
    currentSequence_ = -1;
    overlayFrames_.resize(0, 0);
    contacts_->clear();
    tree_->setCurrentItem(nullptr);
    if (datasets_.empty()) {
      view_->setSegments({});
      channelPlot_->clear();
      playback_->setSequence(0, 30.0);
      latentPanel_->view()->setSelected(-1, -1);
    } else {
      showDataset(std::min(datasetIndex, datasetCount() - 1));  // picks it for training too
    }
  } else if (currentDataset_ >= 0) {
    // The sequence shown stays shown (and where it was): only the browser's row is put back.
    const QSignalBlocker quiet(tree_);
    tree_->setCurrentItem(tree_->topLevelItem(currentDataset_)->child(currentSequence_));
    if (dashboardDataset_ < 0) dashboardDataset_ = currentDataset_;
  }
  if (dashboardDataset_ < 0 && !datasets_.empty())
    dashboardDataset_ = std::min(datasetIndex, datasetCount() - 1);
  if (dashboardLost && !dashboard_->isRunning())
    dashboard_->setDataset(
        dashboardDataset_ >= 0 ? datasets_[static_cast<std::size_t>(dashboardDataset_)] : nullptr);
  updateOverlayChoices();
  recomputeOverlay();  // the overlay of a model no longer linked is dropped
  updateTitle();
  statusBar()->showMessage(tr("Closed %1").arg(name));
  emit datasetClosed(name);
  return true;
}

std::unique_ptr<QMenu> MainWindow::datasetContextMenu(int datasetIndex) {
  if (datasetIndex < 0 || datasetIndex >= datasetCount()) return nullptr;
  auto menu = std::make_unique<QMenu>();
  const QString name =
      QString::fromStdString(datasets_[static_cast<std::size_t>(datasetIndex)]->name);
  // The index is read again when the entry is chosen: the menu may outlive a close.
  const auto dataset = datasets_[static_cast<std::size_t>(datasetIndex)];
  const auto indexNow = [this, dataset] {
    const auto found = std::find(datasets_.begin(), datasets_.end(), dataset);
    return found == datasets_.end() ? -1 : static_cast<int>(found - datasets_.begin());
  };
  QAction* close = menu->addAction(tr("Close Data Set “%1”").arg(name), this,
                                   [this, indexNow] { closeDataset(indexNow()); });
  close->setObjectName("closeDatasetMenuAction");
  return menu;
}

void MainWindow::showDatasetMenu(const QPoint& position) {
  QTreeWidgetItem* item = tree_->itemAt(position);
  if (!item) return;
  const std::unique_ptr<QMenu> menu = datasetContextMenu(item->data(0, kDatasetRole).toInt());
  if (menu) menu->exec(tree_->viewport()->mapToGlobal(position));
}

QString MainWindow::exportableMotion() const {
  if (currentDataset_ < 0) return {};
  const QString name =
      QString::fromStdString(datasets_[static_cast<std::size_t>(currentDataset_)]
                                 ->sequences[static_cast<std::size_t>(currentSequence_)]
                                 .name);
  if (overlayFrames_.rows() > 0 && playback_->overlayChoice() > 0)
    return tr("the %1 of %2").arg(playback_->overlayBox()->currentText(), name);
  return name;
}

void MainWindow::exportMotion(const QString& path) const {
  if (currentDataset_ < 0) throw std::runtime_error("no sequence is shown: pick one to export");
  const Dataset& data = *datasets_[static_cast<std::size_t>(currentDataset_)];
  const Eigen::MatrixXd& frames =
      overlayFrames_.rows() > 0 && playback_->overlayChoice() > 0
          ? overlayFrames_
          : data.sequences[static_cast<std::size_t>(currentSequence_)].frames;
  const std::string file = path.toStdString();
  const QString suffix = QFileInfo(path).suffix().toLower();
  const double frameTime = 1.0 / (data.frameRate > 0 ? data.frameRate : 30.0);
  if (suffix == QStringLiteral("csv")) {
    writeCsvFile(file, data.channelNames, frames);
    return;
  }
  if (suffix != QStringLiteral("bvh") && suffix != QStringLiteral("amc"))
    throw std::runtime_error(file + ": export as .bvh, .amc or .csv");
  if (!data.skeleton) throw std::runtime_error(data.name + " has no skeleton: export as .csv");
  if (const auto* asf = std::get_if<AsfSkeleton>(&*data.skeleton)) {
    if (suffix == QStringLiteral("amc")) {
      // AMC holds angles only: its skeleton goes beside it (walk.amc, walk.asf).
      const QFileInfo info(path);
      writeAsfFile(
          info.dir().filePath(info.completeBaseName() + QStringLiteral(".asf")).toStdString(),
          *asf);
      writeAmcFile(file, *asf, frames);
    } else {
      BvhConversion converted = asfToBvh(*asf, frames);
      writeBvhFile(
          file, BvhMotion{std::move(converted.skeleton), std::move(converted.frames), frameTime});
    }
    return;
  }
  if (const auto* bvh = std::get_if<BvhSkeleton>(&*data.skeleton)) {
    if (suffix == QStringLiteral("amc"))
      throw std::runtime_error(data.name + " has a BVH skeleton: export as .bvh or .csv");
    writeBvhFile(file, BvhMotion{*bvh, frames, frameTime});
    return;
  }
  throw std::runtime_error(data.name + " has no skeleton: export as .csv");
}

}  // namespace motionlab
