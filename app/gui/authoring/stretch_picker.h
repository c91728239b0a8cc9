#pragma once
// A stretch of one of the model's training sequences, picked as a user would: the sequence
// (a combo box), its first row and its length in rows (spin boxes that keep the stretch
// inside the sequence). Used by the Authoring dock's Blend and Sequence path boxes.
#include <QWidget>
#include <string>
#include <vector>

class QComboBox;
class QSpinBox;

namespace motionlab {

class StretchPicker : public QWidget {
  Q_OBJECT

 public:
  // `name` prefixes the children's object names ("blendA" -> "blendASequence", ...).
  explicit StretchPicker(const QString& name, QWidget* parent = nullptr);
  // The sequences and their row counts; `current` is selected, the whole of it picked.
  void setSequences(const std::vector<std::string>& names, const std::vector<int>& rows,
                    int current);
  // Picks a stretch; false (changing nothing) when it does not lie inside the sequence.
  bool choose(int sequence, int first, int frames);
  int sequence() const;
  int first() const;
  int frames() const;
  void setToolTips(const QString& sequence, const QString& first, const QString& frames);

 private:
  void updateRanges(bool wholeSequence);
  int rowsOf(int sequence) const;
  QComboBox* sequence_ = nullptr;
  QSpinBox* first_ = nullptr;
  QSpinBox* frames_ = nullptr;
  std::vector<int> rows_;
};

}  // namespace motionlab
