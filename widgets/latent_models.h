#pragma once
// The GP models a second latent view can show: the latest one (live while it trains, the
// model of the first view) and each model kept along the way (every finished or cancelled
// run, every model file opened), named by what they are and what they were trained on.
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "widgets/training_types.h"

namespace motionlab {

class LatentModelList : public QObject {
  Q_OBJECT

 public:
  struct Entry {
    QString label;  // "VGPDS Q 9 on cmu35, 300 iterations" (+ " · file.model")
    std::shared_ptr<const GpSnapshot> snapshot;
  };

  explicit LatentModelList(QObject* parent = nullptr);
  // The latest model; kept as an entry as well when it is final (a run's end or an opened
  // file: `source` names the file). A model kept already is not kept twice.
  void offer(const GpSnapshot& snapshot, const QString& source = {});
  std::shared_ptr<const GpSnapshot> latest() const { return latest_; }
  int count() const { return static_cast<int>(entries_.size()); }
  const Entry& entry(int index) const { return entries_.at(static_cast<std::size_t>(index)); }
  // "VGPDS Q 9 on cmu35": the model's kind, latent dimensions and data set.
  static QString describe(const GpSnapshot& snapshot);
  static constexpr int kMaxEntries = 12;  // the oldest go first

 signals:
  void latestChanged();
  void entriesChanged();

 private:
  std::shared_ptr<const GpSnapshot> latest_;
  std::vector<Entry> entries_;
};

}  // namespace motionlab
