#pragma once
// View > Foot Contacts: the skeleton view colours the feet while they are planted and draws
// the floor where the feet stand (widgets/physics_display.h: the core's contact detection, as
// `motionlab-cli physics report` uses it), for the sequence shown. The contacts of a sequence
// are computed on the thread pool when it is shown; until they arrive (or where they cannot
// be had: no skeleton, no feet) the pose is drawn without them.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>

#include "widgets/skeleton_view.h"

class QAction;

namespace motionlab {

struct Dataset;
struct FootContactDisplay;

class FootContacts : public QObject {
  Q_OBJECT

 public:
  explicit FootContacts(QObject* parent = nullptr);
  ~FootContacts() override;
  // Checkable, on by default; toggling it calls the redraw given to setSequence.
  QAction* action() const { return action_; }
  // Sequence `sequence` of `dataset` is shown from now on: its contacts are computed in the
  // background and `redraw` is called on the GUI thread when they are ready.
  void setSequence(std::shared_ptr<const Dataset> dataset, int sequence,
                   std::function<void()> redraw);
  // Nothing with contacts is shown (a video, a closed data set).
  void clear();
  // The marks for frame `frame` of the shown sequence: none when off, not ready or unknown.
  SkeletonView::PhysicsMarks marksFor(int frame) const;
  bool ready() const { return display_ != nullptr; }
  // Why the shown sequence has no contacts (empty while computing or when it has them).
  QString problem() const { return problem_; }
  // "left foot planted", "both feet planted", "" for the status bar.
  QString describe(int frame) const;

 signals:
  void contactsReady();

 private:
  QAction* action_ = nullptr;
  std::shared_ptr<const FootContactDisplay> display_;
  QString problem_;
  int generation_ = 0;  // a newer sequence makes an older computation's result stale
  std::function<void()> redraw_;
};

}  // namespace motionlab
