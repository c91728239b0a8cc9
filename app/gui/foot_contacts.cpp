// FootContacts (foot_contacts.h): the shown sequence's contacts, computed on the pool, turned
// into the skeleton view's marks frame by frame.
#include "app/gui/foot_contacts.h"

#include <QAction>
#include <QFutureWatcher>
#include <QStringList>
#include <QtConcurrent/QtConcurrentRun>

#include <exception>

#include "core/motion/dataset.h"
#include "widgets/background_pool.h"
#include "widgets/physics_display.h"

namespace motionlab {

namespace {
struct ContactResult {
  std::shared_ptr<const FootContactDisplay> display;
  QString problem;
};
}  // namespace

FootContacts::FootContacts(QObject* parent) : QObject(parent) {
  action_ = new QAction(tr("&Foot Contacts"), this);
  action_->setObjectName("footContactsAction");
  action_->setCheckable(true);
  action_->setChecked(true);
  action_->setToolTip(
      tr("Colour the feet while they are planted and draw the floor where they stand "
         "(the contacts motionlab-cli physics report measures)"));
  connect(action_, &QAction::toggled, this, [this] {
    if (redraw_) redraw_();
  });
}

FootContacts::~FootContacts() = default;

void FootContacts::setSequence(std::shared_ptr<const Dataset> dataset, int sequence,
                               std::function<void()> redraw) {
  const int generation = ++generation_;
  display_.reset();
  problem_.clear();
  redraw_ = std::move(redraw);
  if (!dataset || sequence < 0 || sequence >= static_cast<int>(dataset->sequences.size())) return;
  auto* watcher = new QFutureWatcher<ContactResult>(this);
  connect(watcher, &QFutureWatcher<ContactResult>::finished, this, [this, watcher, generation] {
    const ContactResult result = watcher->result();
    watcher->deleteLater();
    if (generation != generation_) return;  // another sequence is shown now
    display_ = result.display;
    problem_ = result.problem;
    if (display_ && redraw_) redraw_();
    emit contactsReady();
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [dataset, sequence]() -> ContactResult {
    try {
      return {std::make_shared<const FootContactDisplay>(footContactDisplay(
                  *dataset, dataset->sequences[static_cast<std::size_t>(sequence)])),
              {}};
    } catch (const std::exception& error) {
      return {nullptr, QString::fromUtf8(error.what())};
    }
  }));
}

void FootContacts::clear() {
  ++generation_;
  display_.reset();
  problem_.clear();
  redraw_ = nullptr;
}

SkeletonView::PhysicsMarks FootContacts::marksFor(int frame) const {
  if (!display_ || !action_->isChecked() || frame < 0 || frame >= display_->frameCount()) return {};
  return {display_->plantedSegments(frame), display_->floorUnits};
}

QString FootContacts::describe(int frame) const {
  if (!display_ || !action_->isChecked() || frame < 0 || frame >= display_->frameCount()) return {};
  const auto f = static_cast<std::size_t>(frame);
  QStringList planted;
  for (std::size_t side = 0; side < 2; ++side)
    if (f < display_->planted[side].size() && display_->planted[side][f])
      planted << QString::fromStdString(display_->feet[side].side);
  if (planted.size() == 2) return tr("both feet planted");
  return planted.isEmpty() ? tr("no foot planted") : tr("%1 foot planted").arg(planted.front());
}

}  // namespace motionlab
