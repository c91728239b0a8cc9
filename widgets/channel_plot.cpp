// ChannelPlot (channel_plot.h).
#include "widgets/channel_plot.h"

#include <qcustomplot.h>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHelpEvent>
#include <QLabel>
#include <QSignalBlocker>
#include <QToolTip>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <limits>

#include "widgets/elided_label.h"
#include "widgets/plot_fitting.h"

namespace motionlab {

namespace {

// The Okabe-Ito palette (colour-vision safe), as the latent view and the dashboard use; with
// 62 channels the colours repeat: hovering a line names it.
const QColor kPalette[8] = {QColor(0, 114, 178),  QColor(230, 159, 0),   QColor(0, 158, 115),
                            QColor(213, 94, 0),   QColor(204, 121, 167), QColor(86, 180, 233),
                            QColor(240, 228, 66), QColor(0, 0, 0)};

}  // namespace

ChannelPlot::ChannelPlot(QWidget* parent) : QWidget(parent) {
  title_ = new ElidedLabel;
  title_->setObjectName("channelPlotTitle");
  channels_ = new QComboBox;
  channels_->setObjectName("channelCombo");
  // A fixed width: the longest channel name would widen the dock and the window.
  channels_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  channels_->setMinimumContentsLength(11);
  channels_->setToolTip(tr("Show every channel of the sequence, or one"));
  connect(channels_, &QComboBox::activated, this,
          [this](int index) { setShownChannel(index - 1); });
  plot_ = new QCustomPlot;
  plot_->setObjectName("channelPlot");
  plot_->setPlottingHint(QCP::phImmediateRefresh, false);  // repaint with the window
  plot_->setMinimumHeight(110);
  // As many ticks as the axes hold at the plot's size; its hover shows the channel names.
  fitPlotToSize(plot_, false);
  plot_->xAxis->setLabel(tr("frame"));
  plot_->yAxis->setLabel(tr("value"));
  plot_->xAxis2->setLabel(tr("time (s)"));
  connect(plot_->xAxis, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
          [this] { updateSecondsAxis(); });
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->axisRect()->setRangeZoom(Qt::Horizontal);
  plot_->axisRect()->setRangeDrag(Qt::Horizontal);
  connect(plot_, &QCustomPlot::afterReplot, this, [this] {
    haveBuffers_ = true;
    replotQueued_ = false;
  });
  frameLine_ = new QCPItemStraightLine(plot_);
  frameLine_->setPen(QPen(QColor(20, 20, 20), 1.2, Qt::DashLine));
  plot_->layer(QStringLiteral("overlay"))->setMode(QCPLayer::lmBuffered);
  frameLine_->setLayer(QStringLiteral("overlay"));
  auto* controls = new QHBoxLayout;
  controls->setContentsMargins(0, 0, 0, 0);
  controls->addWidget(title_, 1);
  controls->addWidget(channels_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addLayout(controls);
  layout->addWidget(plot_, 1);
  clear();
}

void ChannelPlot::clear() {
  frames_.resize(0, 0);
  names_.clear();
  shownChannel_ = -1;
  currentFrame_ = 0;
  {
    const QSignalBlocker blocker(channels_);
    channels_->clear();
    channels_->addItem(tr("all channels"));
  }
  channels_->setEnabled(false);
  title_->setFullText(tr("No sequence selected"));
  rebuildGraphs();
}

void ChannelPlot::setSequence(const QString& name, const Eigen::MatrixXd& frames,
                              const QStringList& channelNames, double framesPerSecond) {
  framesPerSecond_ = framesPerSecond > 0 && std::isfinite(framesPerSecond) ? framesPerSecond : 0.0;
  QStringList names = channelNames;
  for (int c = static_cast<int>(names.size()); c < frames.cols(); ++c)
    names << tr("channel %1").arg(c + 1);
  const bool sameChannels = names == names_;
  frames_ = frames;
  names_ = names;
  if (!sameChannels) {
    const QSignalBlocker blocker(channels_);
    channels_->clear();
    channels_->addItem(tr("all channels"));
    for (const QString& channel : names_) channels_->addItem(channel);
    shownChannel_ = -1;
  }
  shownChannel_ = std::min(shownChannel_, channelCount() - 1);
  channels_->setCurrentIndex(shownChannel_ + 1);
  channels_->setEnabled(channelCount() > 0);
  title_->setFullText(
      framesPerSecond_ > 0
          ? tr("%1: %2 channels, %3 frames at %4 fps")
                .arg(name)
                .arg(channelCount())
                .arg(frameCount())
                .arg(framesPerSecond_, 0, 'g', 4)
          : tr("%1: %2 channels, %3 frames").arg(name).arg(channelCount()).arg(frameCount()));
  currentFrame_ = std::clamp(currentFrame_, 0, std::max(0, frameCount() - 1));
  rebuildGraphs();
}

void ChannelPlot::setShownChannel(int channel) {
  channel = std::clamp(channel, -1, channelCount() - 1);
  if (channel == shownChannel_) return;
  shownChannel_ = channel;
  channels_->setCurrentIndex(shownChannel_ + 1);
  rebuildGraphs();
}

void ChannelPlot::rebuildGraphs() {
  plot_->clearGraphs();
  const int frames = frameCount();
  QVector<double> keys(frames);
  for (int f = 0; f < frames; ++f) keys[f] = f;
  const int first = shownChannel_ >= 0 ? shownChannel_ : 0;
  const int last = shownChannel_ >= 0 ? shownChannel_ + 1 : channelCount();
  for (int c = first; c < last; ++c) {
    QVector<double> values(frames);
    for (int f = 0; f < frames; ++f) values[f] = frames_(f, c);
    QCPGraph* graph = plot_->addGraph();
    graph->setName(names_.value(c));
    QColor colour = kPalette[c % 8];
    if (shownChannel_ < 0) colour.setAlpha(150);
    graph->setPen(QPen(colour, shownChannel_ >= 0 ? 1.6 : 0.8));
    graph->setData(keys, values, true);
  }
  if (shownChannel_ >= 0) {
    const QString unit = channelUnit(names_.value(shownChannel_));
    plot_->yAxis->setLabel(unit.isEmpty() ? names_.value(shownChannel_)
                                          : tr("%1 (%2)").arg(names_.value(shownChannel_), unit));
  } else {
    plot_->yAxis->setLabel(tr("value (°, length)"));
  }
  if (frames > 0) {
    plot_->rescaleAxes();
    plot_->xAxis->setRange(0, std::max(1, frames - 1));
    const QCPRange y = plot_->yAxis->range();
    const double margin = std::max(1e-9, 0.04 * y.size());
    plot_->yAxis->setRange(y.lower - margin, y.upper + margin);
  } else {
    plot_->xAxis->setRange(0, 1);
    plot_->yAxis->setRange(0, 1);
  }
  frameLine_->setVisible(frames > 0);
  replotQueued_ = true;  // draws the line too
  setCurrentFrame(currentFrame_);
  plot_->replot(QCustomPlot::rpQueuedReplot);
}

void ChannelPlot::setCurrentFrame(int frame) {
  currentFrame_ = std::clamp(frame, 0, std::max(0, frameCount() - 1));
  frameLine_->point1->setCoords(currentFrame_, 0.0);
  frameLine_->point2->setCoords(currentFrame_, 1.0);
  // Only the overlay layer (the line) is redrawn: the channels stay in their buffer.
  if (haveBuffers_ && !replotQueued_) plot_->layer(QStringLiteral("overlay"))->replot();
}

double ChannelPlot::frameLinePosition() const { return frameLine_->point1->coords().x(); }

QString ChannelPlot::title() const { return title_->fullText(); }

QString ChannelPlot::channelUnit(const QString& channelName) {
  const QString name = channelName.toLower();
  if (name.contains(QStringLiteral("rotation")) || name.endsWith(QStringLiteral(".rx")) ||
      name.endsWith(QStringLiteral(".ry")) || name.endsWith(QStringLiteral(".rz")))
    return tr("degrees");
  if (name.contains(QStringLiteral("position")) || name.endsWith(QStringLiteral(".tx")) ||
      name.endsWith(QStringLiteral(".ty")) || name.endsWith(QStringLiteral(".tz")))
    return tr("length");
  return {};
}

// The top axis shows the bottom one's frames as seconds.
void ChannelPlot::updateSecondsAxis() {
  plot_->xAxis2->setVisible(framesPerSecond_ > 0);
  if (framesPerSecond_ <= 0) return;
  const QCPRange frames = plot_->xAxis->range();
  plot_->xAxis2->setRange(frames.lower / framesPerSecond_, frames.upper / framesPerSecond_);
}

bool ChannelPlot::event(QEvent* event) {
  if (event->type() != QEvent::ToolTip) return QWidget::event(event);
  auto* help = static_cast<QHelpEvent*>(event);
  const QPoint at = plot_->mapFrom(this, help->pos());
  double nearest = std::numeric_limits<double>::max();
  QString name;
  for (int i = 0; i < plot_->graphCount(); ++i) {
    const double distance = plot_->graph(i)->selectTest(at, false);
    if (distance >= 0 && distance < nearest) {
      nearest = distance;
      name = plot_->graph(i)->name();
    }
  }
  if (!name.isEmpty() && nearest < 8) {
    const QString unit = channelUnit(name);
    QToolTip::showText(help->globalPos(), unit.isEmpty() ? name : tr("%1 (%2)").arg(name, unit),
                       this);
  } else {
    QToolTip::hideText();
    event->ignore();
  }
  return true;
}

}  // namespace motionlab
