#pragma once
// The Authoring dock's "Blend" box: two stretches of the model's training sequences (A and
// B, each a StretchPicker), the window in which A fades into B (per cent of the blend's
// length) and a button that asks for the blend; the panel makes it the path
// (AuthoringModel::blendControls), one undoable edit.
#include <QGroupBox>
#include <string>
#include <vector>

#include "app/gui/authoring/authoring_model.h"

class QPushButton;
class QSpinBox;

namespace motionlab {

class StretchPicker;

class BlendBox : public QGroupBox {
  Q_OBJECT

 public:
  explicit BlendBox(QWidget* parent = nullptr);
  // The training sequences to choose from and their row counts (empty: disabled).
  void setSequences(const std::vector<std::string>& names, const std::vector<int>& rows);
  // Fills the box as a user would (the fade in whole per cent); false, changing nothing,
  // when a stretch does not fit its sequence or the fade is not 0 <= from < to <= 1.
  bool choose(const PathBlend& blend);
  // What the box holds now.
  PathBlend blend() const;

 signals:
  void blendRequested(const motionlab::PathBlend& blend);

 private:
  StretchPicker* a_ = nullptr;
  StretchPicker* b_ = nullptr;
  QSpinBox* fadeFrom_ = nullptr;
  QSpinBox* fadeTo_ = nullptr;
};

}  // namespace motionlab
