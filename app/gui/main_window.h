#pragma once
// The main window: data-set browser on the left, the pose in the middle, training on the right.
#include <QMainWindow>
#include <memory>
#include <vector>

class QDockWidget;
class QTreeWidget;
class QTreeWidgetItem;

namespace motionlab {

struct Dataset;
class SkeletonView;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a data set ("cmu35" or a file) off the GUI thread; it appears in the browser
  // with its first sequence selected. datasetLoadFinished tells when it is done.
  void openDatasetInBackground(const QString& nameOrPath, const QString& skeletonPath = {});
  // Off for scripted runs: errors go to stderr instead of modal message boxes.
  void setInteractive(bool interactive) { interactive_ = interactive; }
  SkeletonView* skeletonView() const { return view_; }

 signals:
  void datasetLoadFinished(bool succeeded);

 private:
  void createMenus();
  void openFile();
  void openBenchmark();
  void showAbout();
  void onCurrentItemChanged(QTreeWidgetItem* current);
  void addDataset(std::shared_ptr<const Dataset> dataset);
  void showFirstFrame(int datasetIndex, int sequenceIndex);
  void showRestPose(const Dataset& data);
  void reportError(const QString& title, const QString& message);

  SkeletonView* view_ = nullptr;
  QTreeWidget* tree_ = nullptr;
  QDockWidget* datasetsDock_ = nullptr;
  QDockWidget* trainingDock_ = nullptr;
  std::vector<std::shared_ptr<const Dataset>> datasets_;
  QString lastDirectory_;
  bool interactive_ = true;
};

}  // namespace motionlab
