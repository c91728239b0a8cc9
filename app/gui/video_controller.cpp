// The window's video side (video_controller.h): opening clips as data sets, the dashboard's
// video defaults, feeding the Video dock from the playback, the latent view and the models,
// and exporting the reconstruction.
#include "app/gui/video_controller.h"

#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QMenu>
#include <QStatusBar>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>
#include <exception>

#include "app/gui/main_window.h"
#include "app/gui/reactions/file_reactions.h"
#include "app/gui/reactions/video_reactions.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "io/video.h"
#include "widgets/background_pool.h"
#include "widgets/background_priority.h"
#include "widgets/channel_plot.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"
#include "widgets/video_dock.h"

namespace motionlab {
namespace {

struct LoadedVideo {
  std::shared_ptr<const VideoClipData> clip;
  std::shared_ptr<const Dataset> dataset;
  QString resized;  // "resized from 352x288" when it was
  QString error;
};

struct JobResult {
  std::shared_ptr<const VideoModelOutput> output;
  QString error;
};

QString kindName(LatentModelKind kind) {
  switch (kind) {
    case LatentModelKind::Vgpds:
      return QStringLiteral("VGPDS");
    case LatentModelKind::BayesianGplvm:
      return QStringLiteral("Bayesian GP-LVM");
    default:
      return QStringLiteral("GP-LVM");
  }
}

// The clip as a data set: its training frames and its test frames, one column per pixel.
std::shared_ptr<const Dataset> videoDataset(const VideoClipData& clip) {
  auto data = std::make_shared<Dataset>();
  data->name = clip.name.toStdString();
  data->frameRate = clip.clip.fps > 0 ? clip.clip.fps : 25.0;
  data->description = clip.source.toStdString() + "\nTable 2 protocol '" + clip.protocol.name +
                      "': " + std::to_string(clip.trainingFrames()) + " training and " +
                      std::to_string(clip.testFrames()) + " test frames, " +
                      clip.protocol.missingRule + " missing on the test frames";
  data->channelNames.reserve(static_cast<std::size_t>(clip.clip.pixelValues()));
  for (int r = 0; r < clip.clip.height; ++r)
    for (int c = 0; c < clip.clip.width; ++c)
      data->channelNames.push_back("pixel " + std::to_string(r) + "," + std::to_string(c));
  const auto rows = [&clip](const std::vector<int>& frames) {
    Eigen::MatrixXd out(static_cast<Eigen::Index>(frames.size()), clip.clip.values.cols());
    for (std::size_t f = 0; f < frames.size(); ++f)
      out.row(static_cast<Eigen::Index>(f)) = clip.clip.values.row(frames[f]);
    return out;
  };
  if (clip.isSample()) {
    data->description = "sampled from " + clip.sampledFrom.toStdString();
    data->sequences.push_back({"sampled frames", clip.clip.values, {"sample"}});
    return data;
  }
  data->sequences.push_back({"training frames", rows(clip.protocol.train), {"train"}});
  data->sequences.push_back({"test frames", rows(clip.protocol.test), {"test"}});
  return data;
}

LoadedVideo loadVideo(const QString& path, int width, int height) {
  LoadedVideo loaded;
  try {
    const std::string file = path.toStdString();
    VideoReadOptions options;
    const VideoInfo info = probeVideo(file);
    if (width > 0 && height > 0) {
      options.width = width, options.height = height;
    } else if (static_cast<long long>(info.width) * info.height > VideoController::kMaxPixels) {
      const double shrink =
          std::sqrt(static_cast<double>(VideoController::kMaxPixels) / info.width / info.height);
      options.width = std::max(2, static_cast<int>(info.width * shrink));
      options.height = std::max(2, static_cast<int>(info.height * shrink));
    }
    if (options.width > 0 && (options.width != info.width || options.height != info.height))
      loaded.resized = QStringLiteral("resized from %1x%2").arg(info.width).arg(info.height);
    if (videoProtocolNameFor(path) == "ocean") options.lastFrame = 149;  // what Table 2 uses
    VideoFrames frames = readVideo(file, options);
    const QFileInfo where(path);
    QString base = where.isDir() ? QDir(path).dirName() : where.completeBaseName();
    if (base.startsWith(QStringLiteral("derived_"))) base.remove(0, 8);  // the bundled Missa
    const QString name = QStringLiteral("%1 %2x%3")
                             .arg(base.section(QLatin1Char('_'), 0, 0).left(24))
                             .arg(frames.width)
                             .arg(frames.height);
    loaded.clip = makeVideoClipData(name, path, std::move(frames));
    loaded.dataset = videoDataset(*loaded.clip);
  } catch (const std::exception& error) {
    loaded.error = QString::fromUtf8(error.what());
  }
  return loaded;
}

}  // namespace

VideoController::VideoController(MainWindow& window) : QObject(&window), window_(window) {
  dock_ = new VideoDock;
  dockWidget_ = new QDockWidget(tr("Video"), &window);
  dockWidget_->setObjectName("videoDock");
  dockWidget_->setWidget(dock_);
  window.addDockWidget(Qt::TopDockWidgetArea, dockWidget_);
  dockWidget_->hide();  // until a video is opened
  // After the window's own connection, which records the snapshot and its data set.
  connect(window.dashboard(), &TrainingDashboard::gpSnapshot, this, &VideoController::onSnapshot);
  connect(&window, &MainWindow::modelLoadFinished, this, &VideoController::onModelLoaded);
  connect(dock_, &VideoDock::sampleRequested, this, [this](int frames) { sampleVideo(frames); });
}

VideoController::~VideoController() = default;

bool VideoController::isVideoPath(const QString& path) {
  const QFileInfo info(path);
  if (info.isDir())  // a folder of frames
    return !QDir(path)
                .entryList({"*.png", "*.jpg", "*.jpeg", "*.bmp", "*.tif", "*.tiff"}, QDir::Files)
                .isEmpty();
  if (path.contains(QLatin1Char('%'))) return true;
  static const QStringList suffixes = {"avi", "mp4", "mkv", "mov", "webm", "gray", "yuv"};
  return suffixes.contains(info.suffix().toLower());
}

void VideoController::open(const QString& path, int width, int height) {
  window_.statusBar()->showMessage(tr("Opening the video %1…").arg(path));
  auto* watcher = new QFutureWatcher<LoadedVideo>(this);
  connect(watcher, &QFutureWatcher<LoadedVideo>::finished, this, [this, watcher, path] {
    const LoadedVideo loaded = watcher->result();
    watcher->deleteLater();
    if (!loaded.clip) {
      window_.statusBar()->showMessage(tr("Could not open %1").arg(path));
      window_.reportError(tr("Could not open %1").arg(path), loaded.error);
      emit window_.datasetLoadFinished(false);
      return;
    }
    window_.recent_->remember(path, {});
    entries_.push_back({loaded.dataset, loaded.clip, nullptr});
    window_.addDataset(loaded.dataset);  // shows its training frames, and so the dock
    dockWidget_->show();
    dockWidget_->raise();
    applyVideoDefaults(*loaded.clip);
    const VideoClipData& clip = *loaded.clip;
    window_.statusBar()->showMessage(
        tr("Opened %1 (%2%3): %4 training and %5 test frames; best k-NN k=%6, MAE %7")
            .arg(clip.name, QString::fromStdString(clip.clip.codec),
                 loaded.resized.isEmpty() ? QString() : QStringLiteral(", ") + loaded.resized)
            .arg(clip.trainingFrames())
            .arg(clip.testFrames())
            .arg(clip.bestK())
            .arg(clip.nearestErrors[static_cast<std::size_t>(clip.bestK() - 1)].mae, 0, 'f', 2));
    emit window_.datasetLoadFinished(true);
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [path, width, height]() -> LoadedVideo {
    return loadVideo(path, width, height);
  }));
}

void VideoController::applyVideoDefaults(const VideoClipData& clip) {
  TrainingDashboard* dashboard = window_.dashboard();
  if (dashboard->isRunning()) return;
  // Video defaults: a small VGPDS that trains in seconds, with the protocol's time kernel.
  TrainingSettings settings = dashboard->settings();
  settings.family = ModelFamily::Vgpds;
  settings.maxSequences = 0;
  settings.latentDim = 6;
  settings.inducing = clip.trainingFrames();
  settings.iterations = 60;
  settings.fixedBetaIterations = 20;
  settings.snapshotEvery = 5;
  settings.sequenceOffsets = false;
  std::string timeKernel = clip.protocol.timeKernel;
  const std::string suffix = "+bias+white";
  if (timeKernel.size() > suffix.size() &&
      timeKernel.compare(timeKernel.size() - suffix.size(), suffix.size(), suffix) == 0)
    timeKernel.resize(timeKernel.size() - suffix.size());
  settings.timeKernel = timeKernel;
  try {
    dashboard->setSettings(settings);
  } catch (const std::exception&) {
    settings.timeKernel = "rbf";  // a kernel the form does not offer: its default
    dashboard->setSettings(settings);
  }
}

VideoController::Entry* VideoController::entryOf(const std::shared_ptr<const Dataset>& dataset) {
  if (!dataset) return nullptr;
  for (Entry& entry : entries_)
    if (entry.dataset.lock() == dataset) return &entry;
  return nullptr;
}

VideoController::Entry* VideoController::entryOf(int datasetIndex) {
  if (datasetIndex < 0 || datasetIndex >= static_cast<int>(window_.datasets_.size()))
    return nullptr;
  // Clips of closed data sets go.
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [](const Entry& e) { return e.dataset.expired(); }),
                 entries_.end());
  return entryOf(window_.datasets_[static_cast<std::size_t>(datasetIndex)]);
}

const VideoController::Entry* VideoController::entryOf(int datasetIndex) const {
  if (datasetIndex < 0 || datasetIndex >= static_cast<int>(window_.datasets_.size()))
    return nullptr;
  const auto& dataset = window_.datasets_[static_cast<std::size_t>(datasetIndex)];
  for (const Entry& entry : entries_)
    if (entry.dataset.lock() == dataset) return &entry;
  return nullptr;
}

std::shared_ptr<const VideoClipData> VideoController::clipOf(int datasetIndex) const {
  const Entry* entry = entryOf(datasetIndex);
  return entry ? entry->clip : nullptr;
}

void VideoController::showClipOf(int datasetIndex) {
  Entry* entry = entryOf(datasetIndex);
  const std::shared_ptr<const Dataset> dataset = entry ? entry->dataset.lock() : nullptr;
  if (!dataset || dataset == shown_.lock()) return;
  shown_ = dataset;
  dock_->setClip(entry->clip);
  if (entry->output) dock_->setModelOutput(entry->output);
  window_.view_->setSegments({});  // a video has no skeleton
  updateSampling();
}

bool VideoController::plotChannels(int datasetIndex, const Sequence& sequence) {
  const std::shared_ptr<const VideoClipData> clip = clipOf(datasetIndex);
  if (!clip) return false;
  // One pixel per column would be thousands of curves: the frame's mean grey level instead.
  const Eigen::MatrixXd mean = sequence.frames.rowwise().mean();
  window_.channelPlot_->setSequence(QString::fromStdString(sequence.name), mean,
                                    {tr("mean grey level")}, clip->clip.fps);
  return true;
}

bool VideoController::showFrame(int frame) {
  const int datasetIndex = window_.currentDataset_;
  const std::shared_ptr<const VideoClipData> clip = clipOf(datasetIndex);
  if (!clip) return false;
  showClipOf(datasetIndex);
  const int sequence = window_.currentSequence_;
  const std::vector<int>& frames = sequence == 0 ? clip->protocol.train : clip->protocol.test;
  if (frames.empty()) return true;
  frame = std::clamp(frame, 0, static_cast<int>(frames.size()) - 1);
  dock_->showClipFrame(frames[static_cast<std::size_t>(frame)]);
  window_.channelPlot_->setCurrentFrame(frame);
  if (!window_.playback_->isPlaying())
    window_.statusBar()->showMessage(tr("%1, %2: frame %3 of %4 (clip frame %5)")
                                         .arg(clip->name)
                                         .arg(clip->isSample() ? tr("sampled")
                                              : sequence == 0  ? tr("training")
                                                               : tr("test"))
                                         .arg(frame + 1)
                                         .arg(frames.size())
                                         .arg(frames[static_cast<std::size_t>(frame)] + 1));
  window_.markFrameInLatentViews(datasetIndex, sequence, frame);
  return true;
}

void VideoController::onSnapshot(const GpSnapshot& snapshot) {
  Entry* entry = entryOf(window_.gpDataset_);
  if (!snapshot.model || !entry) return;
  if (!snapshot.final && entry->dataset.lock() == shown_.lock() && !dock_->modelOutput())
    dock_->setModelStatus(tr("Training: the test frames are reconstructed when it ends"));
  request({entry->dataset, snapshot.model, snapshot.final ? kTestIterations : 0});
}

void VideoController::onModelLoaded(bool succeeded) {
  Entry* entry = entryOf(window_.gpDataset_);
  if (succeeded && window_.gp_.model && entry)
    request({entry->dataset, window_.gp_.model, kTestIterations});
}

void VideoController::request(Job job) {
  if (busy_) {
    waiting_ = std::make_unique<Job>(std::move(job));  // the newest request replaces a waiting one
    return;
  }
  startJob(std::move(job));
}

void VideoController::startJob(Job job) {
  const std::shared_ptr<const Dataset> dataset = job.dataset.lock();
  Entry* entry = entryOf(dataset);
  if (!entry) {  // closed meanwhile
    if (waiting_) {
      std::unique_ptr<Job> next = std::move(waiting_);
      startJob(std::move(*next));
    }
    return;
  }
  const std::shared_ptr<const VideoClipData> clip = entry->clip;
  busy_ = true;
  const bool shown = dataset == shown_.lock();
  if (job.testIterations > 0 && shown) dock_->setModelStatus(tr("Reconstructing the test frames…"));
  auto* watcher = new QFutureWatcher<JobResult>(this);
  const std::weak_ptr<const Dataset> weak = dataset;
  connect(watcher, &QFutureWatcher<JobResult>::finished, this, [this, watcher, weak] {
    const JobResult result = watcher->result();
    watcher->deleteLater();
    busy_ = false;
    const std::shared_ptr<const Dataset> dataset = weak.lock();
    Entry* entry = entryOf(dataset);
    const bool shown = entry && dataset == shown_.lock();
    if (result.output && entry) {
      entry->output = result.output;
      if (shown) dock_->setModelOutput(result.output);
    } else if (!result.error.isEmpty()) {
      if (shown) dock_->setModelStatus(tr("Failed: %1").arg(result.error));
      window_.statusBar()->showMessage(tr("Video reconstruction failed: %1").arg(result.error));
    }
    updateSampling();
    emit modelOutputReady(result.error);
    if (waiting_) {
      std::unique_ptr<Job> next = std::move(waiting_);
      startJob(std::move(*next));
    }
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [job, clip]() -> JobResult {
    const BackgroundPriority priority;  // the GUI thread and playback come first
    JobResult result;
    try {
      VideoModelOutput output = reconstructVideoClip(*job.model, *clip, job.testIterations);
      output.label = kindName(job.model->kind()) + QStringLiteral(", ") + output.label;
      result.output = std::make_shared<const VideoModelOutput>(std::move(output));
    } catch (const std::exception& error) {
      result.error = QString::fromUtf8(error.what());
    }
    return result;
  }));
}

void VideoController::addOpenActions(QMenu* file) {
  QAction* folder = file->addAction(tr("Open &Video Frames Folder…"));
  folder->setObjectName("openVideoFolderAction");
  new OpenVideoFolderReaction(folder, window_);
}

void VideoController::addExportActions(QMenu* file) {
  QAction* panels = file->addAction(tr("Export Video &Panels (PNG)…"));
  panels->setObjectName("exportVideoPanelsAction");
  new ExportVideoPanelsReaction(panels, *this);
  QAction* video = file->addAction(tr("Export Video Re&construction…"));
  video->setObjectName("exportVideoReconstructionAction");
  new ExportVideoReconstructionReaction(video, *this);
}

bool VideoController::exportReconstruction(const QString& path) {
  const VideoFrames frames = dock_->reconstructedClip();
  if (frames.values.size() == 0 || path.isEmpty()) return false;
  window_.statusBar()->showMessage(tr("Writing %1…").arg(path));
  auto* watcher = new QFutureWatcher<QString>(this);
  connect(watcher, &QFutureWatcher<QString>::finished, this, [this, watcher, path] {
    const QString error = watcher->result();
    watcher->deleteLater();
    window_.statusBar()->showMessage(error.isEmpty() ? tr("Wrote %1").arg(path)
                                                     : tr("Could not write %1").arg(path));
    if (!error.isEmpty()) window_.reportError(tr("Could not write %1").arg(path), error);
    emit exportFinished(path, error);
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [frames, path]() -> QString {
    try {
      if (path.contains(QLatin1Char('%')))
        writePngFrames(path.toStdString(), frames);
      else
        writeVideoFile(path.toStdString(), frames);
      return {};
    } catch (const std::exception& error) {
      return QString::fromUtf8(error.what());
    }
  }));
  return true;
}

const VideoController::Entry* VideoController::samplingSource() const {
  const Entry* entry = entryOf(window_.gpDataset_);
  const auto& model = window_.gp_.model;
  if (!entry || !model || model->kind() != LatentModelKind::Vgpds || entry->clip->isSample() ||
      model->rows() != entry->clip->trainingFrames() ||
      model->outputDim() != entry->clip->clip.values.cols())
    return nullptr;
  return entry;
}

void VideoController::updateSampling() {
  const Entry* source = samplingSource();
  // Offered on the clip the model was trained on and on the samples drawn from it.
  const Entry* shown = entryOf(shown_.lock());
  dock_->setSamplingAvailable(source && shown && !sampling_ &&
                              (shown == source || shown->clip->isSample()));
}

bool VideoController::sampleVideo(int frames) {
  const Entry* source = samplingSource();
  if (!source) {
    window_.statusBar()->showMessage(
        tr("Sampling a video needs a VGPDS model trained on a video: train one in the "
           "Training dock"));
    return false;
  }
  if (sampling_) return false;
  sampling_ = true;
  updateSampling();
  const std::shared_ptr<const GpLatentModel> model = window_.gp_.model;
  const std::shared_ptr<const VideoClipData> clip = source->clip;
  const unsigned seed = nextSampleSeed_++;
  window_.statusBar()->showMessage(tr("Sampling %1 frames from the model…").arg(frames));
  struct Sampled {
    std::shared_ptr<const VideoClipData> clip;
    std::shared_ptr<const Dataset> dataset;
    QString error;
  };
  auto* watcher = new QFutureWatcher<Sampled>(this);
  connect(watcher, &QFutureWatcher<Sampled>::finished, this, [this, watcher] {
    const Sampled sampled = watcher->result();
    watcher->deleteLater();
    sampling_ = false;
    if (!sampled.clip) {
      window_.statusBar()->showMessage(tr("Sampling failed: %1").arg(sampled.error));
      window_.reportError(tr("Could not sample a video"), sampled.error);
      updateSampling();
      emit sampleFinished(sampled.error);
      return;
    }
    entries_.push_back({sampled.dataset, sampled.clip, nullptr});
    window_.addDataset(sampled.dataset);  // shows it, and so the dock
    window_.statusBar()->showMessage(
        tr("Sampled %1: %2 frames").arg(sampled.clip->name).arg(sampled.clip->clip.frames()));
    updateSampling();
    window_.playback_->play();
    emit sampleFinished({});
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [model, clip, frames, seed]() -> Sampled {
    const BackgroundPriority priority;
    Sampled out;
    try {
      out.clip = sampleVideoClip(*model, *clip, frames, seed);
      out.dataset = videoDataset(*out.clip);
    } catch (const std::exception& error) {
      out.error = QString::fromUtf8(error.what());
    }
    return out;
  }));
  return true;
}

void VideoController::addAnalysisActions(QMenu* analysis) {
  QAction* sample = analysis->addAction(tr("Sample New &Video"));
  sample->setObjectName("sampleVideoAction");
  sample->setToolTip(dock_->findChild<QWidget*>("sampleVideoButton")->toolTip());
  connect(sample, &QAction::triggered, this, [this] {
    dockWidget_->show();
    dockWidget_->raise();
    sampleVideo(dock_->sampleFrameCount());
  });
}

}  // namespace motionlab
