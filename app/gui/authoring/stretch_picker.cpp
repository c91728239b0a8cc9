// StretchPicker (stretch_picker.h): the sequence, first-row and length pickers.
#include "app/gui/authoring/stretch_picker.h"

#include <QComboBox>
#include <QGridLayout>
#include <QSignalBlocker>
#include <QSpinBox>

#include <algorithm>

namespace motionlab {

StretchPicker::StretchPicker(const QString& name, QWidget* parent) : QWidget(parent) {
  sequence_ = new QComboBox;
  sequence_->setObjectName(name + "Sequence");
  sequence_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  sequence_->setMinimumContentsLength(5);
  first_ = new QSpinBox;
  first_->setObjectName(name + "First");
  first_->setPrefix(tr("from "));
  frames_ = new QSpinBox;
  frames_->setObjectName(name + "Frames");
  frames_->setSuffix(tr(" frames"));
  connect(sequence_, &QComboBox::currentIndexChanged, this, [this] { updateRanges(true); });
  connect(first_, &QSpinBox::valueChanged, this, [this] { updateRanges(false); });
  auto* layout = new QGridLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(sequence_, 0, 0, 1, 2);
  layout->addWidget(first_, 1, 0);
  layout->addWidget(frames_, 1, 1);
}

void StretchPicker::setToolTips(const QString& sequence, const QString& first,
                                const QString& frames) {
  sequence_->setToolTip(sequence);
  first_->setToolTip(first);
  frames_->setToolTip(frames);
}

int StretchPicker::rowsOf(int sequence) const {
  return sequence >= 0 && sequence < static_cast<int>(rows_.size())
             ? rows_[static_cast<std::size_t>(sequence)]
             : 0;
}

void StretchPicker::updateRanges(bool wholeSequence) {
  const int rows = rowsOf(sequence_->currentIndex());
  {
    const QSignalBlocker blocker(first_);
    first_->setRange(0, std::max(0, rows - 2));
  }
  const int left = std::max(0, rows - first_->value());
  frames_->setRange(std::min(2, left), left);
  if (wholeSequence) frames_->setValue(frames_->maximum());
}

void StretchPicker::setSequences(const std::vector<std::string>& names,
                                 const std::vector<int>& rows, int current) {
  rows_ = rows;
  {
    const QSignalBlocker blocker(sequence_);
    sequence_->clear();
    for (const std::string& name : names) sequence_->addItem(QString::fromStdString(name));
    if (current >= 0 && current < sequence_->count()) sequence_->setCurrentIndex(current);
  }
  {
    const QSignalBlocker blocker(first_);
    first_->setValue(0);
  }
  updateRanges(true);
}

bool StretchPicker::choose(int sequence, int first, int frames) {
  const int rows = rowsOf(sequence);
  if (sequence < 0 || sequence >= sequence_->count() || first < 0 || frames < 2 ||
      first + frames > rows)
    return false;
  sequence_->setCurrentIndex(sequence);
  first_->setValue(first);
  frames_->setValue(frames);
  return true;
}

int StretchPicker::sequence() const { return sequence_->currentIndex(); }
int StretchPicker::first() const { return first_->value(); }
int StretchPicker::frames() const { return frames_->value(); }

}  // namespace motionlab
