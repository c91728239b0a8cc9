#pragma once
// The Authoring dock's "Sequence path" box: a stretch of one of the model's training
// sequences (a StretchPicker) and how densely its latent path becomes control points (every
// N frames); the button makes that stretch's own path the edited path
// (AuthoringModel::sequenceControls), one undoable edit, to be moved and retimed like any.
#include <QGroupBox>
#include <string>
#include <vector>

class QSpinBox;

namespace motionlab {

class StretchPicker;

class SequencePathBox : public QGroupBox {
  Q_OBJECT

 public:
  explicit SequencePathBox(QWidget* parent = nullptr);
  void setSequences(const std::vector<std::string>& names, const std::vector<int>& rows);
  // Fills the box as a user would; false (changing nothing) when the stretch does not fit or
  // `every` is out of the spin box's range.
  bool choose(int sequence, int first, int frames, int every);

 signals:
  void sequencePathRequested(int sequence, int first, int frames, int every);

 private:
  StretchPicker* stretch_ = nullptr;
  QSpinBox* every_ = nullptr;
};

}  // namespace motionlab
