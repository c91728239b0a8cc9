// PhysicsPanel (physics_panel.h): the cleanup and detail switches, the report table and its
// status line.
#include "widgets/physics_panel.h"

#include <QCheckBox>
#include <QFontDatabase>
#include <QLabel>
#include <QPlainTextEdit>
#include <QVBoxLayout>

namespace motionlab {

PhysicsPanel::PhysicsPanel(QWidget* parent) : QWidget(parent) {
  cleanup_ = new QCheckBox(tr("Physics cleanup of the overlay"));
  cleanup_->setObjectName("overlayCleanupCheck");
  cleanup_->setToolTip(
      tr("Show the model's reconstruction or generation cleaned up: foot skate removed by leg "
         "IK, no foot below the floor, joints inside their ASF limits (as motionlab-cli "
         "physics fix)"));
  connect(cleanup_, &QCheckBox::toggled, this, &PhysicsPanel::cleanupToggled);
  detail_ = new QCheckBox(tr("Real-walk detail in the overlay"));
  detail_->setObjectName("overlayDetailCheck");
  detail_->setToolTip(
      tr("Give the model's reconstruction or generation the fine detail of the data set's other "
         "walks (heel strikes, hand shake: the high band above about 5 Hz, read where their "
         "slow motion matches), keeping its own gait; before the cleanup when both are on (as "
         "motionlab-cli generate --detail)"));
  connect(detail_, &QCheckBox::toggled, this, &PhysicsPanel::detailToggled);
  report_ = new QPlainTextEdit;
  report_->setObjectName("physicsReport");
  report_->setReadOnly(true);
  report_->setLineWrapMode(QPlainTextEdit::NoWrap);  // a table: scroll, do not wrap
  report_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  report_->setToolTip(
      tr("The physics report of the motion shown: contacts, foot skating, floor penetration and "
         "float, joint limits, jerk and balance (docs/BENCHMARKS.md explains each row)"));
  report_->setMinimumHeight(60);
  status_ = new QLabel(tr("Show a sequence to see its physics report"));
  status_->setObjectName("physicsStatus");
  status_->setWordWrap(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(cleanup_);
  layout->addWidget(detail_);
  layout->addWidget(report_, 1);
  layout->addWidget(status_);
}

bool PhysicsPanel::cleanupOverlay() const { return cleanup_->isChecked(); }
void PhysicsPanel::setCleanupOverlay(bool on) { cleanup_->setChecked(on); }
bool PhysicsPanel::detailOverlay() const { return detail_->isChecked(); }
void PhysicsPanel::setDetailOverlay(bool on) { detail_->setChecked(on); }

void PhysicsPanel::showComputing(const QString& what) {
  status_->setText(tr("Measuring %1…").arg(what));
}

void PhysicsPanel::showReport(const QString& table, const QString& problem) {
  report_->setPlainText(table);
  status_->setText(problem.isEmpty() ? tr("Report up to date") : problem);
}

QString PhysicsPanel::reportText() const { return report_->toPlainText(); }
QString PhysicsPanel::statusText() const { return status_->text(); }

}  // namespace motionlab
