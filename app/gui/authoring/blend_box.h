#pragma once
// The Authoring dock's "Blend" box: two stretches of the model's training sequences (a
// sequence, its first row and its length in frames, for A and for B), the window in which A
// fades into B (per cent of the blend's length) and a button that asks for the blend; the
// panel makes it the path (AuthoringModel::blendControls), one undoable edit.
#include <QGroupBox>
#include <string>
#include <vector>

#include "app/gui/authoring/authoring_model.h"

class QComboBox;
class QPushButton;
class QSpinBox;

namespace motionlab {

class BlendBox : public QGroupBox {
  Q_OBJECT

 public:
  explicit BlendBox(QWidget* parent = nullptr);
  // The training sequences to choose from and their row counts (empty: disabled).
  void setSequences(const std::vector<std::string>& names, const std::vector<int>& rows);
  // Fills the box as a user would; false (changing nothing) when a value is out of range.
  bool choose(const PathBlend& blend);
  // What the box holds now.
  PathBlend blend() const;

 signals:
  void blendRequested(const motionlab::PathBlend& blend);

 private:
  struct Stretch {
    QComboBox* sequence = nullptr;
    QSpinBox* first = nullptr;
    QSpinBox* frames = nullptr;
  };
  void updateRanges(Stretch& stretch, bool wholeSequence);
  int rowsOf(const QComboBox* sequence) const;
  Stretch a_, b_;
  QSpinBox* fadeFrom_ = nullptr;
  QSpinBox* fadeTo_ = nullptr;
  QPushButton* make_ = nullptr;
  std::vector<int> rows_;
};

}  // namespace motionlab
