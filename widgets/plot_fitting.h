#pragma once
// Keeps a QCustomPlot readable at whatever size its dock leaves it: the heading (a
// QCPTextElement in the layout's first row) wraps at spaces to the plot's width, each axis
// asks for as many ticks as its length holds without the labels running into each other, an
// axis label longer than its axis ends in "…" (the plot's tool tip then holds it in full),
// and the legend uses one column when two would be cut. Applied before every replot, so a
// resize (which replots) re-fits the plot.
#include <QString>

class QCustomPlot;

namespace motionlab {

// Installs the fitting on `plot` (once; later calls do nothing). Without `toolTipOfElided`
// the plot's tool tip is left alone (a plot whose owner shows its own tips on hover).
void fitPlotToSize(QCustomPlot* plot, bool toolTipOfElided = true);
// Sets the heading's full text (wrapped as the width requires when drawn); the heading is the
// QCPTextElement at row 0, column 0 of the plot's layout.
void setPlotHeading(QCustomPlot* plot, const QString& text);
// The heading as set (unwrapped), or "" without one.
QString plotHeading(const QCustomPlot* plot);
// The number of ticks an axis of `lengthPixels` holds: labels `labelPixels` long along the
// axis with at least as much space between them; 2 to `most`.
int ticksThatFit(int lengthPixels, int labelPixels, int most = 6);

}  // namespace motionlab
