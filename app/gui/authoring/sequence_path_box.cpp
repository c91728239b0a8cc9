// SequencePathBox (sequence_path_box.h): the stretch, the spacing and the Edit button.
#include "app/gui/authoring/sequence_path_box.h"

#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>

#include "app/gui/authoring/stretch_picker.h"

namespace motionlab {

SequencePathBox::SequencePathBox(QWidget* parent) : QGroupBox(tr("Sequence path"), parent) {
  stretch_ = new StretchPicker(QStringLiteral("sequencePath"));
  stretch_->setToolTips(tr("The training sequence whose own latent path is edited"),
                        tr("The first frame of the stretch (0 to the sequence's last row)"),
                        tr("The stretch's length in frames"));
  every_ = new QSpinBox;
  every_->setObjectName("sequencePathEvery");
  every_->setRange(1, 30);
  // Every frame keeps the sequence exactly; sparser points are easier to move, and the
  // Catmull-Rom path between them smooths the stretch a little (a dynamical model's latent
  // path is smooth; a GP-LVM's jumps from frame to frame).
  every_->setValue(1);
  every_->setPrefix(tr("a point every "));
  every_->setSuffix(tr(" frames"));
  every_->setSpecialValueText(tr("a point every frame"));  // shown for 1
  every_->setToolTip(
      tr("How densely the stretch's latent points become control points (1: every frame, "
         "the sequence exactly; more: fewer points to move, the path between them smoothed)"));
  auto* edit = new QPushButton(tr("Edit its path"));
  edit->setObjectName("editSequencePathButton");
  edit->setToolTip(
      tr("Make the stretch's own latent path the edited path (an undoable edit); "
         "move its control points and Decode path makes the edited motion"));
  connect(edit, &QPushButton::clicked, this, [this] {
    emit sequencePathRequested(stretch_->sequence(), stretch_->first(), stretch_->frames(),
                               every_->value());
  });
  auto* layout = new QGridLayout(this);
  layout->addWidget(stretch_, 0, 0);
  layout->addWidget(every_, 1, 0);
  layout->addWidget(edit, 2, 0);
  setSequences({}, {});
}

void SequencePathBox::setSequences(const std::vector<std::string>& names,
                                   const std::vector<int>& rows) {
  stretch_->setSequences(names, rows, 0);
  setEnabled(!names.empty() && names.size() == rows.size());
}

bool SequencePathBox::choose(int sequence, int first, int frames, int every) {
  if (every < every_->minimum() || every > every_->maximum()) return false;
  if (!stretch_->choose(sequence, first, frames)) return false;
  every_->setValue(every);
  return true;
}

}  // namespace motionlab
