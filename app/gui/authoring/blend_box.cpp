// BlendBox (blend_box.h): the two stretch pickers, the fade window and the Make button.
#include "app/gui/authoring/blend_box.h"

#include <QComboBox>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

namespace motionlab {

BlendBox::BlendBox(QWidget* parent) : QGroupBox(tr("Blend"), parent) {
  auto* layout = new QGridLayout(this);
  int line = 0;
  for (auto [stretch, label] : {std::pair{&a_, QStringLiteral("A")}, {&b_, QStringLiteral("B")}}) {
    const QString suffix = label.toLower();
    stretch->sequence = new QComboBox;
    stretch->sequence->setObjectName("blendSequence" + label);
    stretch->sequence->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    stretch->sequence->setMinimumContentsLength(5);
    stretch->sequence->setToolTip(label == "A" ? tr("The training sequence the blend starts as")
                                               : tr("The training sequence the blend becomes"));
    stretch->first = new QSpinBox;
    stretch->first->setObjectName("blendFirst" + label);
    stretch->first->setToolTip(tr("The stretch's first frame (0 to the sequence's last row)"));
    stretch->first->setPrefix(tr("from "));
    stretch->frames = new QSpinBox;
    stretch->frames->setSuffix(tr(" frames"));
    stretch->frames->setObjectName("blendFrames" + label);
    stretch->frames->setToolTip(
        tr("The stretch's length in frames (the blend lasts as long as the two on average)"));
    Stretch* self = stretch;
    connect(stretch->sequence, &QComboBox::currentIndexChanged, this,
            [this, self] { updateRanges(*self, true); });
    connect(stretch->first, &QSpinBox::valueChanged, this,
            [this, self] { updateRanges(*self, false); });
    layout->addWidget(new QLabel(label), line, 0);
    layout->addWidget(stretch->sequence, line, 1, 1, 2);
    ++line;
    layout->addWidget(stretch->first, line, 1);
    layout->addWidget(stretch->frames, line, 2);
    ++line;
  }
  fadeFrom_ = new QSpinBox;
  fadeFrom_->setObjectName("blendFadeFrom");
  fadeTo_ = new QSpinBox;
  fadeTo_->setObjectName("blendFadeTo");
  for (QSpinBox* box : {fadeFrom_, fadeTo_}) {
    box->setRange(0, 100);
    box->setSuffix(tr(" %"));
  }
  fadeFrom_->setValue(0);
  fadeTo_->setValue(100);
  fadeFrom_->setToolTip(tr("Where A starts to fade into B, in per cent of the blend's length"));
  fadeTo_->setToolTip(tr("Where the blend has become B, in per cent of its length"));
  layout->addWidget(new QLabel(tr("fade")), line, 0);
  layout->addWidget(fadeFrom_, line, 1);
  layout->addWidget(fadeTo_, line, 2);
  ++line;
  make_ = new QPushButton(tr("Make blend"));
  make_->setObjectName("makeBlendButton");
  make_->setToolTip(
      tr("Make the path stretch A fading into stretch B (an undoable edit; Decode path then "
         "makes the motion)"));
  connect(make_, &QPushButton::clicked, this, [this] { emit blendRequested(blend()); });
  layout->addWidget(make_, line, 0, 1, 3);
  setSequences({}, {});
}

int BlendBox::rowsOf(const QComboBox* sequence) const {
  const int index = sequence->currentIndex();
  return index >= 0 && index < static_cast<int>(rows_.size())
             ? rows_[static_cast<std::size_t>(index)]
             : 0;
}

void BlendBox::updateRanges(Stretch& stretch, bool wholeSequence) {
  const int rows = rowsOf(stretch.sequence);
  {
    const QSignalBlocker blocker(stretch.first);
    stretch.first->setRange(0, std::max(0, rows - 2));
  }
  const int left = rows - stretch.first->value();
  stretch.frames->setRange(std::min(2, std::max(0, left)), std::max(0, left));
  if (wholeSequence) stretch.frames->setValue(stretch.frames->maximum());
}

void BlendBox::setSequences(const std::vector<std::string>& names, const std::vector<int>& rows) {
  rows_ = rows;
  for (Stretch* stretch : {&a_, &b_}) {
    const QSignalBlocker blocker(stretch->sequence);
    stretch->sequence->clear();
    for (const std::string& name : names) stretch->sequence->addItem(QString::fromStdString(name));
  }
  if (b_.sequence->count() > 1) {
    const QSignalBlocker blocker(b_.sequence);
    b_.sequence->setCurrentIndex(1);  // two different sequences to start with
  }
  for (Stretch* stretch : {&a_, &b_}) {
    stretch->first->setValue(0);
    updateRanges(*stretch, true);
  }
  setEnabled(!names.empty() && names.size() == rows.size());
}

bool BlendBox::choose(const PathBlend& blend) {
  auto fits = [this](int sequence, int first, int frames) {
    if (sequence < 0 || sequence >= static_cast<int>(rows_.size())) return false;
    const int rows = rows_[static_cast<std::size_t>(sequence)];
    return first >= 0 && frames >= 2 && first + frames <= rows;
  };
  if (!fits(blend.sequenceA, blend.firstA, blend.framesA) ||
      !fits(blend.sequenceB, blend.firstB, blend.framesB) ||
      !(blend.from >= 0.0 && blend.from < blend.to && blend.to <= 1.0))
    return false;
  for (auto [stretch, sequence, first, frames] :
       {std::tuple{&a_, blend.sequenceA, blend.firstA, blend.framesA},
        {&b_, blend.sequenceB, blend.firstB, blend.framesB}}) {
    stretch->sequence->setCurrentIndex(sequence);
    stretch->first->setValue(first);
    stretch->frames->setValue(frames);
  }
  fadeFrom_->setValue(static_cast<int>(std::lround(100.0 * blend.from)));
  fadeTo_->setValue(static_cast<int>(std::lround(100.0 * blend.to)));
  return true;
}

PathBlend BlendBox::blend() const {
  PathBlend blend;
  blend.sequenceA = a_.sequence->currentIndex();
  blend.firstA = a_.first->value();
  blend.framesA = a_.frames->value();
  blend.sequenceB = b_.sequence->currentIndex();
  blend.firstB = b_.first->value();
  blend.framesB = b_.frames->value();
  blend.from = fadeFrom_->value() / 100.0;
  blend.to = fadeTo_->value() / 100.0;
  return blend;
}

}  // namespace motionlab
