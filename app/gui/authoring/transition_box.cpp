// TransitionBox (transition_box.h): the from / to frame pickers and the Make button.
#include "app/gui/authoring/transition_box.h"

#include <QComboBox>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>

namespace motionlab {

TransitionBox::TransitionBox(QWidget* parent) : QGroupBox(tr("Transition"), parent) {
  from_ = new QComboBox;
  from_->setObjectName("transitionFromCombo");
  to_ = new QComboBox;
  to_->setObjectName("transitionToCombo");
  fromRow_ = new QSpinBox;
  fromRow_->setObjectName("transitionFromRow");
  toRow_ = new QSpinBox;
  toRow_->setObjectName("transitionToRow");
  for (QComboBox* box : {from_, to_}) {
    box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    box->setMinimumContentsLength(5);
    connect(box, &QComboBox::currentIndexChanged, this, [this] { updateRanges(); });
  }
  from_->setToolTip(tr("The training sequence the transition starts in"));
  to_->setToolTip(tr("The training sequence the transition ends in"));
  fromRow_->setToolTip(tr("The frame it starts from (0 to the sequence's last row)"));
  toRow_->setToolTip(tr("The frame it arrives at (0 to the sequence's last row)"));
  make_ = new QPushButton(tr("Make transition"));
  make_->setObjectName("makeTransitionButton");
  make_->setToolTip(
      tr("Make the path a transition between the two frames through the region where the "
         "model is confident (an undoable edit; Decode path then makes the motion)"));
  connect(make_, &QPushButton::clicked, this, [this] {
    emit transitionRequested(from_->currentIndex(), fromRow_->value(), to_->currentIndex(),
                             toRow_->value());
  });
  auto* layout = new QGridLayout(this);
  layout->addWidget(new QLabel(tr("from")), 0, 0);
  layout->addWidget(from_, 0, 1);
  layout->addWidget(fromRow_, 0, 2);
  layout->addWidget(new QLabel(tr("to")), 1, 0);
  layout->addWidget(to_, 1, 1);
  layout->addWidget(toRow_, 1, 2);
  layout->addWidget(make_, 2, 0, 1, 3);
  setSequences({}, {});
}

void TransitionBox::setSequences(const std::vector<std::string>& names,
                                 const std::vector<int>& rows) {
  rows_ = rows;
  for (QComboBox* box : {from_, to_}) {
    const QSignalBlocker blocker(box);
    box->clear();
    for (const std::string& name : names) box->addItem(QString::fromStdString(name));
  }
  if (to_->count() > 1) to_->setCurrentIndex(1);  // two different sequences to start with
  updateRanges();
  setEnabled(!names.empty() && names.size() == rows.size());
}

void TransitionBox::updateRanges() {
  auto last = [this](const QComboBox* box) {
    const int index = box->currentIndex();
    return index >= 0 && index < static_cast<int>(rows_.size())
               ? std::max(0, rows_[static_cast<std::size_t>(index)] - 1)
               : 0;
  };
  fromRow_->setRange(0, last(from_));
  toRow_->setRange(0, last(to_));
}

bool TransitionBox::choose(int fromSequence, int fromRow, int toSequence, int toRow) {
  if (fromSequence < 0 || fromSequence >= from_->count() || toSequence < 0 ||
      toSequence >= to_->count())
    return false;
  from_->setCurrentIndex(fromSequence);
  to_->setCurrentIndex(toSequence);
  if (fromRow < fromRow_->minimum() || fromRow > fromRow_->maximum() || toRow < toRow_->minimum() ||
      toRow > toRow_->maximum())
    return false;
  fromRow_->setValue(fromRow);
  toRow_->setValue(toRow);
  return true;
}

void TransitionBox::setBusy(bool busy) { make_->setEnabled(!busy); }

}  // namespace motionlab
