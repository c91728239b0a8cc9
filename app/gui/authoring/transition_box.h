#pragma once
// The Authoring dock's "Transition" box: two frames of the model's training sequences (from,
// to) and a button that asks for the transition between them; the panel computes it on the
// pool (AuthoringModel::transitionControls) and makes it the path, one undoable edit.
#include <QGroupBox>
#include <string>
#include <vector>

class QComboBox;
class QPushButton;
class QSpinBox;

namespace motionlab {

class TransitionBox : public QGroupBox {
  Q_OBJECT

 public:
  explicit TransitionBox(QWidget* parent = nullptr);
  // The training sequences to choose from and their row counts (empty: disabled).
  void setSequences(const std::vector<std::string>& names, const std::vector<int>& rows);
  // Picks the two frames (as a user would); false when out of range.
  bool choose(int fromSequence, int fromRow, int toSequence, int toRow);
  // While a transition is computed the button waits.
  void setBusy(bool busy);

 signals:
  void transitionRequested(int fromSequence, int fromRow, int toSequence, int toRow);

 private:
  void updateRanges();
  QComboBox* from_ = nullptr;
  QComboBox* to_ = nullptr;
  QSpinBox* fromRow_ = nullptr;
  QSpinBox* toRow_ = nullptr;
  QPushButton* make_ = nullptr;
  std::vector<int> rows_;
};

}  // namespace motionlab
