// BlendBox (blend_box.h): the two stretch pickers, the fade window and the Make button.
#include "app/gui/authoring/blend_box.h"

#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>

#include <cmath>

#include "app/gui/authoring/stretch_picker.h"

namespace motionlab {

BlendBox::BlendBox(QWidget* parent) : QGroupBox(tr("Blend"), parent) {
  a_ = new StretchPicker(QStringLiteral("blendA"));
  a_->setToolTips(tr("The training sequence the blend starts as"),
                  tr("Stretch A's first frame (0 to the sequence's last row)"),
                  tr("Stretch A's length in frames (the blend lasts as long as A and B on "
                     "average)"));
  b_ = new StretchPicker(QStringLiteral("blendB"));
  b_->setToolTips(tr("The training sequence the blend becomes"),
                  tr("Stretch B's first frame (0 to the sequence's last row)"),
                  tr("Stretch B's length in frames"));
  fadeFrom_ = new QSpinBox;
  fadeFrom_->setObjectName("blendFadeFrom");
  fadeTo_ = new QSpinBox;
  fadeTo_->setObjectName("blendFadeTo");
  for (QSpinBox* box : {fadeFrom_, fadeTo_}) {
    box->setRange(0, 100);
    box->setSuffix(tr(" %"));
  }
  fadeTo_->setValue(100);
  fadeFrom_->setToolTip(tr("Where A starts to fade into B, in per cent of the blend's length"));
  fadeTo_->setToolTip(tr("Where the blend has become B, in per cent of its length"));
  auto* make = new QPushButton(tr("Make blend"));
  make->setObjectName("makeBlendButton");
  make->setToolTip(
      tr("Make the path stretch A fading into stretch B (an undoable edit; Decode path then "
         "makes the motion)"));
  connect(make, &QPushButton::clicked, this, [this] { emit blendRequested(blend()); });

  auto* layout = new QGridLayout(this);
  layout->addWidget(new QLabel(QStringLiteral("A")), 0, 0);
  layout->addWidget(a_, 0, 1, 1, 2);
  layout->addWidget(new QLabel(QStringLiteral("B")), 1, 0);
  layout->addWidget(b_, 1, 1, 1, 2);
  layout->addWidget(new QLabel(tr("fade")), 2, 0);
  layout->addWidget(fadeFrom_, 2, 1);
  layout->addWidget(fadeTo_, 2, 2);
  layout->addWidget(make, 3, 0, 1, 3);
  setSequences({}, {});
}

void BlendBox::setSequences(const std::vector<std::string>& names, const std::vector<int>& rows) {
  a_->setSequences(names, rows, 0);
  b_->setSequences(names, rows, names.size() > 1 ? 1 : 0);  // two different ones to start with
  setEnabled(!names.empty() && names.size() == rows.size());
}

bool BlendBox::choose(const PathBlend& blend) {
  if (!(blend.from >= 0.0 && blend.from < blend.to && blend.to <= 1.0)) return false;
  const PathBlend before = this->blend();
  if (!a_->choose(blend.sequenceA, blend.firstA, blend.framesA)) return false;
  if (!b_->choose(blend.sequenceB, blend.firstB, blend.framesB)) {
    a_->choose(before.sequenceA, before.firstA, before.framesA);
    return false;
  }
  fadeFrom_->setValue(static_cast<int>(std::lround(100.0 * blend.from)));
  fadeTo_->setValue(static_cast<int>(std::lround(100.0 * blend.to)));
  return true;
}

PathBlend BlendBox::blend() const {
  PathBlend blend;
  blend.sequenceA = a_->sequence();
  blend.firstA = a_->first();
  blend.framesA = a_->frames();
  blend.sequenceB = b_->sequence();
  blend.firstB = b_->first();
  blend.framesB = b_->frames();
  blend.from = fadeFrom_->value() / 100.0;
  blend.to = fadeTo_->value() / 100.0;
  return blend;
}

}  // namespace motionlab
