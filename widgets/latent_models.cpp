// The list of GP models the latent views can choose from.
#include "widgets/latent_models.h"

#include "core/gp/gp_latent_model.h"

namespace motionlab {

LatentModelList::LatentModelList(QObject* parent) : QObject(parent) {}

QString LatentModelList::describe(const GpSnapshot& snapshot) {
  QString kind = tr("GP model");
  if (snapshot.model) {
    switch (snapshot.model->kind()) {
      case LatentModelKind::Vgpds:
        kind = modelFamilyName(ModelFamily::Vgpds);
        break;
      case LatentModelKind::BayesianGplvm:
        kind = modelFamilyName(ModelFamily::BayesianGplvm);
        break;
      case LatentModelKind::Gplvm:
        kind = modelFamilyName(ModelFamily::Gplvm);
        break;
    }
  }
  const QString text = tr("%1 Q %2").arg(kind).arg(snapshot.means.cols());
  const QString data =
      snapshot.data ? QString::fromStdString(snapshot.data->datasetName) : QString();
  return data.isEmpty() ? tr("%1 (its data set is not open)").arg(text)
                        : tr("%1 on %2").arg(text, data);
}

void LatentModelList::offer(const GpSnapshot& snapshot, const QString& source) {
  latest_ = std::make_shared<const GpSnapshot>(snapshot);
  emit latestChanged();
  if (!snapshot.final || !snapshot.model) return;
  for (const Entry& e : entries_)
    if (e.snapshot->model == snapshot.model) return;  // kept already
  Entry e;
  e.label = tr("%1, %2 iterations").arg(describe(snapshot)).arg(snapshot.iteration);
  if (!source.isEmpty()) e.label += QStringLiteral(" · ") + source;
  e.snapshot = latest_;
  entries_.push_back(std::move(e));
  if (entries_.size() > static_cast<std::size_t>(kMaxEntries)) entries_.erase(entries_.begin());
  emit entriesChanged();
}

}  // namespace motionlab
