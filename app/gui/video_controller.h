#pragma once
// The window's video side (the Video dock and what feeds it). A clip opened off the GUI
// thread (io/video.h, resized so that a frame has at most kMaxPixels pixels) becomes a data
// set of two sequences, its Table 2 training frames and its test frames (core/experiments/
// video_table2.h; one column per pixel), so that the browser, the playback controls, the
// training dashboard and the latent view work on it as on motion: the dashboard trains on the
// training frames (with video defaults: VGPDS, small Q, few iterations, the protocol's time
// kernel), each live snapshot decodes the training frames, and the final model (or a model
// file trained on them) reconstructs the test frames' missing pixels, all on the thread pool,
// one job at a time (a request while one runs replaces the waiting one). Playing or picking
// a frame anywhere shows it in the dock. Export: the panels as PNG, the clip with its
// reconstruction as MP4 / AVI / PNG frames (io/video.h, off the GUI thread).
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

class QDockWidget;
class QMenu;

namespace motionlab {

class GpLatentModel;
class MainWindow;
class VideoDock;
struct Dataset;
struct GpSnapshot;
struct Sequence;
struct VideoClipData;
struct VideoModelOutput;

class VideoController : public QObject {
  Q_OBJECT

 public:
  explicit VideoController(MainWindow& window);
  ~VideoController() override;

  // .avi .mp4 .mkv .mov .webm .gray .yuv, a printf pattern of frames, or a folder of images.
  static bool isVideoPath(const QString& path);
  // Reads the clip on the pool; emits the window's datasetLoadFinished. width / height > 0
  // resize every frame to that (cv::INTER_AREA), else a large clip is made smaller.
  void open(const QString& path, int width = 0, int height = 0);
  static constexpr int kMaxPixels = 128 * 128;
  // Test-time iterations of the fixed-mask reconstruction.
  static constexpr int kTestIterations = 50;

  VideoDock* dock() const { return dock_; }
  QDockWidget* dockWidget() const { return dockWidget_; }
  // The clip behind an open data set, or null when it is not a video.
  std::shared_ptr<const VideoClipData> clipOf(int datasetIndex) const;
  // For the window: shows frame `frame` of the current sequence when it is a video's (the
  // dock, the channel plot's mark, the latent mark, the status bar); false otherwise.
  bool showFrame(int frame);
  // For the window: a video sequence's channel plot is its mean grey level per frame.
  bool plotChannels(int datasetIndex, const Sequence& sequence);
  // The File menu's video entries: Open Video Frames Folder; Export Video Panels (PNG) and
  // Export Video Reconstruction.
  void addOpenActions(QMenu* file);
  void addExportActions(QMenu* file);
  // Writes the clip with the model's reconstruction of the test frames (.mp4 / .avi, or a
  // pattern with one integer field for PNG frames) on the pool; false when there is none.
  // exportFinished tells when it is done.
  bool exportReconstruction(const QString& path);
  // Draws a new video of `frames` frames from the window's VGPDS model, when it was trained
  // on a video's training frames, on the pool (a new seed each time); it opens as a new data
  // set and plays. false (with the reason on the status bar) when there is no such model or
  // a job runs; sampleFinished tells when it is done.
  bool sampleVideo(int frames);
  // The Analysis menu's Sample New Video.
  void addAnalysisActions(QMenu* analysis);
  bool isBusy() const { return busy_; }

 signals:
  // A model's output for a clip is ready (error empty) or failed.
  void modelOutputReady(const QString& error);
  void exportFinished(const QString& path, const QString& error);
  void sampleFinished(const QString& error);

 private:
  // Clips are known by their data set, not its index: closing a data set renumbers the rest.
  struct Entry {
    std::weak_ptr<const Dataset> dataset;
    std::shared_ptr<const VideoClipData> clip;
    std::shared_ptr<const VideoModelOutput> output;
  };
  struct Job {
    std::weak_ptr<const Dataset> dataset;
    std::shared_ptr<const GpLatentModel> model;
    int testIterations = 0;
  };
  Entry* entryOf(int datasetIndex);
  const Entry* entryOf(int datasetIndex) const;
  Entry* entryOf(const std::shared_ptr<const Dataset>& dataset);

  void onSnapshot(const GpSnapshot& snapshot);
  void onModelLoaded(bool succeeded);
  void request(Job job);
  void startJob(Job job);
  void showClipOf(int datasetIndex);
  void applyVideoDefaults(const VideoClipData& clip);
  // The clip the window's GP model can sample from: a VGPDS model trained on a video data set
  // that is not itself a sample (null otherwise).
  const Entry* samplingSource() const;
  void updateSampling();

  MainWindow& window_;
  VideoDock* dock_ = nullptr;
  QDockWidget* dockWidget_ = nullptr;
  std::vector<Entry> entries_;
  std::weak_ptr<const Dataset> shown_;  // whose clip the dock shows
  bool busy_ = false;
  std::unique_ptr<Job> waiting_;
  bool sampling_ = false;
  unsigned nextSampleSeed_ = 1;
};

}  // namespace motionlab
