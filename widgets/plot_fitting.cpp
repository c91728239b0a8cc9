// fitPlotToSize (plot_fitting.h): heading wrapping, tick counts and legend columns of a
// QCustomPlot, recomputed from its current size before each replot.
#include "widgets/plot_fitting.h"

#include <qcustomplot.h>

#include <QFontMetrics>
#include <QStringList>
#include <algorithm>

namespace motionlab {
namespace {

constexpr char kFullTextProperty[] = "motionlabFullText";
constexpr char kFittedProperty[] = "motionlabFitted";
constexpr char kShownProperty[] = "motionlabShownText";
constexpr char kTipProperty[] = "motionlabElidedTip";
constexpr char kTipsProperty[] = "motionlabTipsOfElided";
constexpr char kMinimumProperty[] = "motionlabLayoutMinimum";

QCPTextElement* headingOf(const QCustomPlot* plot) {
  QCPLayoutGrid* grid = plot->plotLayout();
  if (grid->rowCount() == 0 || grid->columnCount() == 0) return nullptr;
  return qobject_cast<QCPTextElement*>(grid->element(0, 0));
}

// `text` broken at spaces into lines no wider than `width` pixels in `metrics`.
QString wrapToWidth(const QString& text, const QFontMetrics& metrics, int width) {
  QStringList lines;
  QString current;
  for (const QString& word : text.split(QLatin1Char(' '), Qt::SkipEmptyParts)) {
    const QString candidate = current.isEmpty() ? word : current + QLatin1Char(' ') + word;
    if (!current.isEmpty() && metrics.horizontalAdvance(candidate) > width) {
      lines << current;
      current = word;
    } else {
      current = candidate;
    }
  }
  if (!current.isEmpty()) lines << current;
  return lines.join(QLatin1Char('\n'));
}

void fitNow(QCustomPlot* plot, bool toolTipOfElided) {
  // The viewport, not the widget: an exported figure is laid out at its own size.
  const int width = std::max(40, plot->viewport().width() - 8);
  if (QCPTextElement* heading = headingOf(plot)) {
    const QString full = heading->property(kFullTextProperty).toString();
    if (!full.isEmpty()) {
      const QString wrapped = wrapToWidth(full, QFontMetrics(heading->font()), width);
      if (wrapped != heading->text()) {
        heading->setText(wrapped);
        plot->updateGeometry();  // one more line: a taller minimum
      }
    }
  }
  QCPAxisRect* rect = plot->axisRect();
  QStringList elided;
  if (rect != nullptr) {
    for (QCPAxis* axis : rect->axes()) {
      if (!axis->visible() || !axis->ticker()) continue;
      // The label as last set by its owner (a label differing from what was last shown was
      // set anew), elided to the axis' length.
      if (axis->label() != axis->property(kShownProperty).toString())
        axis->setProperty(kFullTextProperty, axis->label());
      const QString full = axis->property(kFullTextProperty).toString();
      // A label is centred on its axis and may run past the axis' ends into the axis rect's
      // margins (where the tick labels are), not into the heading or the legend.
      const QRect outer = rect->outerRect();
      const int along =
          (axis->orientation() == Qt::Horizontal ? outer.width() : outer.height()) - 4;
      const QString shown =
          QFontMetrics(axis->labelFont()).elidedText(full, Qt::ElideRight, std::max(20, along));
      if (shown != full) elided << full;
      axis->setProperty(kShownProperty, shown);
      if (shown != axis->label()) axis->setLabel(shown);
      const QFontMetrics metrics(axis->tickLabelFont());
      const bool horizontal = axis->orientation() == Qt::Horizontal;
      // Along a horizontal axis a label takes its width ("0.25" or "1000"), along a vertical
      // one its height.
      const int label =
          horizontal ? metrics.horizontalAdvance(QStringLiteral("0.000")) : metrics.height();
      const int length = horizontal ? rect->width() : rect->height();
      if (length > 0) axis->ticker()->setTickCount(ticksThatFit(length, label));
    }
  }
  if (plot->legend != nullptr && plot->legend->visible()) {
    // Two columns when the widest two entries fit side by side, else one.
    const QFontMetrics metrics(plot->legend->font());
    int widest = 0;
    for (int i = 0; i < plot->legend->itemCount(); ++i)
      if (auto* item = qobject_cast<QCPPlottableLegendItem*>(plot->legend->item(i)))
        widest = std::max(widest, metrics.horizontalAdvance(item->plottable()->name()));
    const int entry = widest + plot->legend->iconSize().width() + 20;
    const int columns = 2 * entry <= width ? 2 : 1;
    if (plot->legend->wrap() != columns) {
      plot->legend->setWrap(columns);
      plot->legend->setFillOrder(plot->legend->fillOrder(), true);  // re-places the entries
      plot->updateGeometry();
    }
  }
  // What an elided axis label says in full, on hover.
  const QString tip = elided.isEmpty() ? QString() : elided.join(QStringLiteral("\n"));
  if (toolTipOfElided && plot->property(kTipProperty).toString() != tip) {
    plot->setProperty(kTipProperty, tip);
    plot->setToolTip(tip);
  }
}

}  // namespace

int ticksThatFit(int lengthPixels, int labelPixels, int most) {
  const int each = std::max(1, 2 * labelPixels);  // a label and a gap as large
  return std::clamp(lengthPixels / each, 2, std::max(2, most));
}

void fitPlotToSize(QCustomPlot* plot, bool toolTipOfElided) {
  if (plot->property(kFittedProperty).toBool()) return;
  plot->setProperty(kFittedProperty, true);
  // Neither the heading nor the legend may set the plot's minimum width (a long heading
  // would widen the dock); each is fitted to the width the plot gets instead. Their heights
  // still follow their contents.
  if (QCPTextElement* heading = headingOf(plot)) heading->setMinimumSize(40, 0);
  if (plot->legend != nullptr) plot->legend->setMinimumSize(40, 0);
  plot->setProperty(kTipsProperty, toolTipOfElided);
  QObject::connect(plot, &QCustomPlot::beforeReplot, plot,
                   [plot, toolTipOfElided] { fitNow(plot, toolTipOfElided); });
  // The plot's minimum size (QCustomPlot::minimumSizeHint) is its layout's, which depends on
  // tick labels known only once laid out: tell the widget layout when it changes, so that a
  // scroll area scrolls rather than squeezes the plot below it.
  QObject::connect(plot, &QCustomPlot::afterLayout, plot, [plot] {
    const QSize minimum = plot->plotLayout()->minimumOuterSizeHint();
    if (plot->property(kMinimumProperty).toSize() != minimum) {
      plot->setProperty(kMinimumProperty, minimum);
      plot->updateGeometry();
    }
  });
}

void setPlotHeading(QCustomPlot* plot, const QString& text) {
  QCPTextElement* heading = headingOf(plot);
  if (!heading) return;
  heading->setProperty(kFullTextProperty, text);
  if (plot->property(kFittedProperty).toBool()) heading->setMinimumSize(40, 0);
  heading->setText(text);
  if (plot->property(kFittedProperty).toBool())
    fitNow(plot, plot->property(kTipsProperty).toBool());
}

QString plotHeading(const QCustomPlot* plot) {
  const QCPTextElement* heading = headingOf(plot);
  return heading ? heading->property(kFullTextProperty).toString() : QString();
}

}  // namespace motionlab
