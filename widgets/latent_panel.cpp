// The latent view's panel: the model picker and caption, the dimension pickers, "Colour by"
// with its channel box, the colour bar or legend, and the coalescing of live snapshots.
#include <QCheckBox>
#include <QComboBox>
#include <QFutureWatcher>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/motion/dataset.h"
#include "widgets/background_pool.h"
#include "widgets/colour_bar.h"
#include "widgets/confidence_image.h"
#include "widgets/control_strip.h"
#include "widgets/elided_label.h"
#include "widgets/latent_colouring.h"
#include "widgets/latent_models.h"
#include "widgets/latent_view.h"
#include "widgets/training_types.h"

namespace motionlab {

namespace {

constexpr qint64 kVarianceIntervalMs = 2000;

struct ColourChoice {
  const char* text;
  const char* toolTip;
};
// In LatentPanel::ColourBy's order.
const ColourChoice kColourChoices[] = {
    {"sequence", "Each training sequence its own colour (Okabe-Ito hues)"},
    {"label", "Walk, jog or other, from the data set's labels"},
    {"time",
     "Each frame's place in its sequence, from the first (dark purple) to the last "
     "(yellow)"},
    {"channel",
     "The value of one channel of the data set at each frame (pick the channel in "
     "the box beside); the colour bar spans the data's range"},
    {"speed",
     "How fast the root moves over the floor (m/s), or how fast all channels change "
     "for data without a root"},
    {"gait phase",
     "Where in the gait cycle each frame falls: 0 at a left foot strike, 1 at the "
     "next (from the foot contacts)"},
    {"support", "Which feet are planted: left stance, right stance, double support or flight"},
    {"predictive variance",
     "The model's uncertainty at each point: its predictive variance (low: confident)"}};

}  // namespace

LatentPanel::LatentPanel(QWidget* parent)
    : QWidget(parent), quantity_(std::make_unique<PointQuantity>()) {
  view_ = new LatentView;
  // The model picker (only with a model list) and the caption.
  modelBox_ = new QComboBox;
  modelBox_->setObjectName("latentModelCombo");
  modelBox_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  modelBox_->setMinimumContentsLength(12);
  modelBox_->setToolTip(
      tr("The model this view shows: the latest one (live while it trains) or "
         "one kept from an earlier run or an opened file"));
  modelRow_ = new QWidget;
  auto* modelLayout = new QHBoxLayout(modelRow_);
  modelLayout->setContentsMargins(0, 0, 0, 0);
  modelLayout->addWidget(new QLabel(tr("model")));
  modelLayout->addWidget(modelBox_, 1);
  modelRow_->hide();
  connect(modelBox_, &QComboBox::activated, this, [this] { showChosenModel(); });

  auto* controls = new QHBoxLayout;
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    axes_[a] = new QComboBox;
    axes_[a]->setObjectName(QStringLiteral("latentAxis") + names[a]);
    // A fixed width that holds "9·0.123": the items change with every snapshot and must
    // neither be cut nor widen the dock.
    axes_[a]->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    axes_[a]->setMinimumContentsLength(7);
    axes_[a]->setToolTip(tr("The latent dimension on the %1 axis · its ARD weight (the larger, "
                            "the more the model uses the dimension)")
                             .arg(QString::fromLatin1(names[a])));
    controls->addWidget(new QLabel(QString::fromLatin1(names[a])));
    controls->addWidget(axes_[a]);
    connect(axes_[a], &QComboBox::activated, this, [this] {
      followArd_->setChecked(false);
      applyDimensions();
    });
  }
  followArd_ = new QCheckBox(tr("largest ARD"));
  followArd_->setObjectName("followArdCheck");
  followArd_->setChecked(true);
  followArd_->setToolTip(tr("Show the three dimensions with the largest ARD weights"));
  connect(followArd_, &QCheckBox::toggled, this, [this](bool on) {
    if (!on) return;
    updateDimensionBoxes(view_->latentDimensions(), weights_);
    applyDimensions();
  });
  colouring_ = new QComboBox;
  colouring_->setObjectName("colouringCombo");
  for (const ColourChoice& choice : kColourChoices) {
    colouring_->addItem(tr(choice.text));
    colouring_->setItemData(colouring_->count() - 1, tr(choice.toolTip), Qt::ToolTipRole);
  }
  colouring_->setToolTip(
      tr("Colour by: what the colour of each latent point shows (each "
         "choice explains itself in its tool tip)"));
  channel_ = new QComboBox;
  channel_->setObjectName("latentChannelCombo");
  channel_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  channel_->setMinimumContentsLength(8);
  channel_->setToolTip(tr("The data set's channel the points are coloured by"));
  channel_->hide();
  connect(colouring_, &QComboBox::currentIndexChanged, this, [this] { applyColouring(); });
  connect(channel_, &QComboBox::currentIndexChanged, this, [this] {
    if (colourBy() == ColourBy::Channel) applyColouring();
  });
  slice_ = new QCheckBox(tr("confidence"));
  slice_->setObjectName("confidenceSliceCheck");
  slice_->setToolTip(
      tr("Show the model's confidence on the plane of the x and y axes through the points' "
         "centre: light where it is as sure as at its training frames, dark where it guesses"));
  connect(slice_, &QCheckBox::toggled, this, [this] { updateConfidenceSlice(); });
  auto* frame = new QPushButton(tr("Frame"));
  frame->setObjectName("latentFrameButton");
  frame->setToolTip(tr("Frame all latent points again, looking down the third axis"));
  connect(frame, &QPushButton::clicked, view_, &LatentView::resetCamera);
  controls->addStretch(1);
  // The colouring on a second row: one row of everything is wider than a small screen's
  // centre.
  auto* colours = new QHBoxLayout;
  colours->addWidget(followArd_);
  colours->addWidget(new QLabel(tr("colour by")));
  colours->addWidget(colouring_);
  colours->addWidget(slice_);
  colours->addWidget(frame);
  colours->addStretch(1);
  // Under the view: the colour bar (ramps) or the legend (categories), then the fit's state.
  legend_ = new QLabel;
  legend_->setObjectName("latentLegend");
  legend_->setTextFormat(Qt::RichText);
  legend_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  colourBar_ = new ColourBar;
  colourBar_->setObjectName("latentColourBar");
  colourBar_->hide();
  info_ = new ElidedLabel;
  info_->setObjectName("latentInfo");
  // The channel box sits here rather than beside "colour by": that row is as wide as two
  // panels side by side on a laptop allow.
  auto* bottom = new QHBoxLayout;
  bottom->addWidget(channel_);
  bottom->addWidget(legend_, 3);
  bottom->addWidget(colourBar_, 3);
  bottom->addWidget(info_, 1);
  pendingTimer_ = new QTimer(this);
  pendingTimer_->setSingleShot(true);
  connect(pendingTimer_, &QTimer::timeout, this, &LatentPanel::flushPendingSnapshot);
  // The model, axis and colouring rows scroll sideways rather than widen the panel: two
  // panels side by side must fit a 910-pixel-wide screen (1366x768 at 150%).
  auto* rows = new QWidget;
  auto* rowsLayout = new QVBoxLayout(rows);
  rowsLayout->setContentsMargins(0, 0, 0, 0);
  // The model picker (the second view's) leads the axes' row: one row less of height on a
  // short screen, where the strip scrolls sideways anyway.
  controls->insertWidget(0, modelRow_, 2);
  rowsLayout->addLayout(controls);
  rowsLayout->addLayout(colours);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addWidget(new ControlStrip(rows));
  layout->addWidget(view_, 1);
  layout->addLayout(bottom);
  updateLegend();
}

LatentPanel::~LatentPanel() = default;

void LatentPanel::setDatasetLookup(DatasetLookup lookup) {
  datasetLookup_ = std::move(lookup);
  updateChannelChoices();
  applyColouring();
}

void LatentPanel::setModelList(LatentModelList* models) {
  models_ = models;
  modelRow_->setVisible(models != nullptr);
  if (!models) return;
  connect(models, &LatentModelList::entriesChanged, this, &LatentPanel::updateModelChoices);
  connect(models, &LatentModelList::latestChanged, this, [this] {
    if (modelBox_->currentIndex() <= 0 && models_->latest()) queueSnapshot(*models_->latest());
  });
  updateModelChoices();
  showChosenModel();
}

void LatentPanel::updateModelChoices() {
  // The choice stays on the same model when the list changes.
  const int current = modelBox_->currentIndex();
  const QVariant chosen = current > 0 ? modelBox_->itemData(current) : QVariant();
  modelBox_->clear();
  modelBox_->addItem(tr("the latest model (as in the first view)"));
  modelBox_->setItemData(0, tr("Follows the latest model, live while it trains"), Qt::ToolTipRole);
  for (int e = 0; e < models_->count(); ++e) {
    const auto& entry = models_->entry(e);
    modelBox_->addItem(entry.label,
                       QVariant::fromValue(reinterpret_cast<quintptr>(entry.snapshot.get())));
    modelBox_->setItemData(e + 1, entry.label, Qt::ToolTipRole);
  }
  const int again = chosen.isValid() ? modelBox_->findData(chosen) : 0;
  modelBox_->setCurrentIndex(std::max(0, again));
  if (chosen.isValid() && again < 0) showChosenModel();  // the model shown left the list
}

void LatentPanel::showChosenModel() {
  if (!models_) return;
  const int index = modelBox_->currentIndex();
  if (index <= 0) {
    if (models_->latest()) showSnapshot(*models_->latest());
    return;
  }
  const QVariant chosen = modelBox_->itemData(index);
  for (int e = 0; e < models_->count(); ++e)
    if (QVariant::fromValue(reinterpret_cast<quintptr>(models_->entry(e).snapshot.get())) == chosen)
      showSnapshot(*models_->entry(e).snapshot);
}

std::shared_ptr<const TrainingData> LatentPanel::shownData() const {
  return shown_ ? shown_->data : nullptr;
}

std::shared_ptr<const Dataset> LatentPanel::currentDataset() const {
  if (!datasetLookup_ || !shown_ || !shown_->data) return nullptr;
  return datasetLookup_(*shown_->data);
}

void LatentPanel::showSnapshot(const GpSnapshot& snapshot) {
  if (pendingTimer_->isActive() && pending_ && pending_.get() != &snapshot) {
    pendingTimer_->stop();  // this one is newer than what waited
    pending_.reset();
  }
  sinceShown_.start();
  shown_ = std::make_shared<const GpSnapshot>(snapshot);
  weights_ = snapshot.ardWeights;
  std::vector<RowRange> ranges;
  std::vector<std::string> labels;
  if (snapshot.data) {
    ranges = snapshot.data->ranges;
    labels = snapshot.data->labels;
  }
  const std::array<int, 3> dims =
      updateDimensionBoxes(static_cast<int>(snapshot.means.cols()), weights_);
  view_->setLatent(snapshot.means, snapshot.variances, std::move(ranges), std::move(labels), &dims);
  updateChannelChoices();
  applyColouring();
  view_->setTitle(LatentModelList::describe(snapshot));
  if (snapshot.final) updateConfidenceSlice();  // not for every live snapshot of a run
  info_->setFullText(snapshot.final || snapshot.iteration >= snapshot.totalIterations
                         ? tr("%1 iterations, noise precision %2")
                               .arg(snapshot.iteration)
                               .arg(snapshot.noisePrecision, 0, 'g', 4)
                         : tr("Iteration %1 of %2, noise precision %3")
                               .arg(snapshot.iteration)
                               .arg(snapshot.totalIterations)
                               .arg(snapshot.noisePrecision, 0, 'g', 4));
}

QString LatentPanel::caption() const { return view_->title(); }

QString LatentPanel::fitState() const { return info_->fullText(); }

void LatentPanel::setColourBy(ColourBy colourBy) {
  colouring_->setCurrentIndex(static_cast<int>(colourBy));
}

LatentPanel::ColourBy LatentPanel::colourBy() const {
  return static_cast<ColourBy>(std::max(0, colouring_->currentIndex()));
}

bool LatentPanel::setColourByName(const QString& name) {
  const int index = static_cast<int>(colourByNames().indexOf(name));
  if (index < 0) return false;
  setColourBy(static_cast<ColourBy>(index));
  return true;
}

QStringList LatentPanel::colourByNames() {
  QStringList names;
  for (const ColourChoice& choice : kColourChoices) names << QString::fromLatin1(choice.text);
  return names;
}

void LatentPanel::setColourChannel(int channel) { channel_->setCurrentIndex(channel); }

void LatentPanel::updateChannelChoices() {
  const std::shared_ptr<const Dataset> dataset = currentDataset();
  if (dataset.get() == channelsOf_) return;
  channelsOf_ = dataset.get();
  const QSignalBlocker blocker(channel_);
  const QString before = channel_->currentText();
  channel_->clear();
  if (dataset)
    for (const std::string& name : dataset->channelNames)
      channel_->addItem(QString::fromStdString(name));
  const int again = channel_->findText(before);
  channel_->setCurrentIndex(again >= 0 ? again : (channel_->count() > 0 ? 0 : -1));
}

void LatentPanel::applyColouring() {
  const ColourBy by = colourBy();
  channel_->setVisible(by == ColourBy::Channel);
  if (by == ColourBy::Sequence || by == ColourBy::Label || by == ColourBy::Time) {
    view_->setColouring(by == ColourBy::Label  ? LatentView::Colouring::ByLabel
                        : by == ColourBy::Time ? LatentView::Colouring::ByTime
                                               : LatentView::Colouring::BySequence);
    updateLegend();
    return;
  }
  const std::shared_ptr<const Dataset> dataset = currentDataset();
  QuantityKey key;
  key.colourBy = static_cast<int>(by);
  key.channel = by == ColourBy::Channel ? channel_->currentIndex() : -1;
  key.data = shown_ ? shown_->data.get() : nullptr;
  key.dataset = dataset.get();
  key.model = by == ColourBy::PredictiveVariance && shown_ ? shown_->model.get() : nullptr;
  // The variance changes with every snapshot of a live model, and costs O(N M^2) to compute
  // (about a second for CMU-35 on a busy machine): while the model trains it is recomputed
  // at most every kVarianceIntervalMs, the final model's always.
  bool stale = !(key == quantityKey_);
  if (stale && by == ColourBy::PredictiveVariance && quantityKey_.colourBy == key.colourBy &&
      shown_ && !shown_->final && quantity_->available() &&
      quantity_->values.size() == view_->pointCount() && quantity_->age.isValid() &&
      quantity_->age.elapsed() < kVarianceIntervalMs)
    stale = false;
  if (stale) {
    quantityKey_ = key;
    PointQuantity q;
    q.name = tr(kColourChoices[static_cast<int>(by)].text);
    if (!shown_ || view_->pointCount() == 0) {
      q.problem = tr("no model yet");
    } else if (by == ColourBy::PredictiveVariance) {
      if (shown_->model)
        q = predictiveVarianceQuantity(*shown_->model, shown_->means);
      else
        q.problem = tr("the model is not available");
    } else if (!shown_->data || !dataset) {
      q.problem = tr("the model's training data are not open");
    } else if (by == ColourBy::Channel) {
      q = channelQuantity(*shown_->data, *dataset, key.channel);
    } else if (by == ColourBy::Speed) {
      q = speedQuantity(*shown_->data, *dataset);
    } else if (by == ColourBy::GaitPhase) {
      q = gaitPhaseQuantity(*shown_->data, *dataset);
    } else {
      q = supportQuantity(*shown_->data, *dataset);
    }
    if (q.available() && !q.categorical() && q.values.size() != view_->pointCount())
      q.problem = tr("%1 values for %2 points").arg(q.values.size()).arg(view_->pointCount());
    q.age.start();
    *quantity_ = std::move(q);
  }
  const PointQuantity& q = *quantity_;
  if (q.available() && q.categorical()) {
    view_->setPointCategories(q.categories, q.categoryNames);
  } else if (q.available()) {
    view_->setPointValues(q.values, q.low, q.high);
    colourBar_->setQuantity(q.name, q.unit, q.low, q.high);
  } else {
    view_->setPointValues(Eigen::VectorXd(), 0.0, 1.0);  // every point grey
  }
  updateLegend();
}

void LatentPanel::updateLegend() {
  const ColourBy by = colourBy();
  const bool ramp = by >= ColourBy::Channel && quantity_->available() && !quantity_->categorical();
  colourBar_->setVisible(ramp && view_->pointCount() > 0);
  legend_->setVisible(!colourBar_->isVisible());
  QString html = view_->legendHtml();
  if (by >= ColourBy::Channel && !quantity_->available() && view_->pointCount() > 0)
    html = tr("No %1: %2").arg(quantity_->name, quantity_->problem).toHtmlEscaped();
  legend_->setText(html);
  legend_->setToolTip(html);  // the whole legend where the row is too narrow for it
}

void LatentPanel::queueSnapshot(const GpSnapshot& snapshot) {
  pending_ = std::make_shared<const GpSnapshot>(snapshot);
  if (pendingTimer_->isActive()) return;  // the newest replaces what waits
  const qint64 since = sinceShown_.isValid() ? sinceShown_.elapsed() : kMinimumIntervalMs;
  pendingTimer_->start(static_cast<int>(std::max<qint64>(kDelayMs, kMinimumIntervalMs - since)));
}

void LatentPanel::flushPendingSnapshot() {
  pendingTimer_->stop();
  if (!pending_) return;
  const std::shared_ptr<const GpSnapshot> snapshot = std::move(pending_);
  pending_.reset();
  showSnapshot(*snapshot);
}

std::array<int, 3> LatentPanel::updateDimensionBoxes(int latentDimensions,
                                                     const Eigen::VectorXd& weights) {
  updating_ = true;
  for (QComboBox* box : axes_) {
    const int current = box->currentIndex();
    if (box->count() != latentDimensions) {
      box->clear();
      for (int q = 0; q < latentDimensions; ++q) box->addItem(QString::number(q + 1));
    }
    for (int q = 0; q < latentDimensions; ++q)
      box->setItemText(q, weights.size() == latentDimensions
                              ? tr("%1·%2").arg(q + 1).arg(weights(q), 0, 'g', 2)
                              : QString::number(q + 1));
    if (current >= 0 && current < latentDimensions) box->setCurrentIndex(current);
  }
  std::array<int, 3> dims = view_->dimensions();
  if (followArd_->isChecked() && weights.size() == latentDimensions && latentDimensions > 0)
    dims = LatentView::largestDimensions(weights);
  for (std::size_t a = 0; a < 3; ++a) {
    dims[a] = std::clamp(dims[a], 0, std::max(0, latentDimensions - 1));
    if (dims[a] < latentDimensions) axes_[a]->setCurrentIndex(dims[a]);
  }
  updating_ = false;
  return dims;
}

void LatentPanel::applyDimensions() {
  if (updating_) return;
  view_->setDimensions({std::max(0, axes_[0]->currentIndex()),
                        std::max(0, axes_[1]->currentIndex()),
                        std::max(0, axes_[2]->currentIndex())});
  updateConfidenceSlice();
}

void LatentPanel::updateConfidenceSlice() {
  const int generation = ++sliceGeneration_;
  if (!slice_->isChecked() || !shown_ || !shown_->model || view_->pointCount() == 0) {
    view_->setConfidenceSlice({}, 0, 0, 0, 0, 0);
    return;
  }
  const std::array<int, 3> dims = view_->dimensions();
  const std::shared_ptr<const GpSnapshot> shown = shown_;
  struct Slice {
    QImage image;
    GridAxis x, y;
    double height = 0.0;
  };
  auto* watcher = new QFutureWatcher<Slice>(this);
  connect(watcher, &QFutureWatcher<Slice>::finished, this, [this, watcher, generation] {
    const Slice slice = watcher->result();
    watcher->deleteLater();
    if (generation != sliceGeneration_) return;  // the model or the axes changed meanwhile
    view_->setConfidenceSlice(slice.image, slice.x.low, slice.x.high, slice.y.low, slice.y.high,
                              slice.height);
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), [shown, dims]() -> Slice {
    Slice slice;
    try {
      const LatentDecoder decoder(*shown->model);
      const Eigen::RowVectorXd centre = shown->means.colwise().mean();
      slice.image = confidenceImage(decoder, dims[0], dims[1], centre, 120, &slice.x, &slice.y);
      slice.height = dims[2] < centre.size() ? centre(dims[2]) : 0.0;
    } catch (const std::exception&) {
      slice.image = QImage();  // a model the decoder cannot take: no slice
    }
    return slice;
  }));
}

}  // namespace motionlab
