#include "widgets/channel_plot.h"

#include <qcustomplot.h>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <algorithm>

namespace motionlab {

namespace {

// Tableau's 10 categorical colours, as the latent view uses.
const QColor kPalette[10] = {QColor(31, 119, 180),  QColor(255, 127, 14),  QColor(44, 160, 44),
                             QColor(214, 39, 40),   QColor(148, 103, 189), QColor(140, 86, 75),
                             QColor(227, 119, 194), QColor(127, 127, 127), QColor(188, 189, 34),
                             QColor(23, 190, 207)};

}  // namespace

ChannelPlot::ChannelPlot(QWidget* parent) : QWidget(parent) {
  title_ = new QLabel;
  title_->setObjectName("channelPlotTitle");
  channels_ = new QComboBox;
  channels_->setObjectName("channelCombo");
  channels_->setToolTip(tr("Show every channel of the sequence, or one"));
  connect(channels_, &QComboBox::activated, this,
          [this](int index) { setShownChannel(index - 1); });
  plot_ = new QCustomPlot;
  plot_->setObjectName("channelPlot");
  plot_->setPlottingHint(QCP::phImmediateRefresh, false);  // repaint with the window
  plot_->setMinimumHeight(140);
  plot_->xAxis->setLabel(tr("frame"));
  plot_->yAxis->setLabel(tr("value"));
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
  title_->setText(tr("No sequence selected"));
  rebuildGraphs();
}

void ChannelPlot::setSequence(const QString& name, const Eigen::MatrixXd& frames,
                              const QStringList& channelNames) {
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
  title_->setText(tr("%1: %2 channels, %3 frames").arg(name).arg(channelCount()).arg(frameCount()));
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
    QColor colour = kPalette[c % 10];
    if (shownChannel_ < 0) colour.setAlpha(150);
    graph->setPen(QPen(colour, shownChannel_ >= 0 ? 1.6 : 0.8));
    graph->setData(keys, values, true);
  }
  plot_->yAxis->setLabel(shownChannel_ >= 0 ? names_.value(shownChannel_) : tr("value"));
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

}  // namespace motionlab
