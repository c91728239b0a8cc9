#pragma once
// Figures as files, for papers and slides: QCustomPlot plots as SVG (QSvgGenerator over
// QCustomPlot::toPainter: QCustomPlot has no SVG writer of its own), as PDF (vectors) or as
// PNG at 1x-4x the screen's pixels, and a VTK view (skeleton, latent space) as a PNG of a
// chosen width, rendered again at that size rather than scaled up. Every file is written
// atomically (io/atomic_file.h); failures throw std::runtime_error naming the file.
#include <QImage>
#include <QList>
#include <QString>

class QCustomPlot;

namespace motionlab {

class VtkViewWidget;

// The plot formats, by the file's extension.
enum class PlotFormat { Svg, Pdf, Png };
// .svg, .pdf or .png (any case); throws std::runtime_error for anything else.
PlotFormat plotFormatOf(const QString& path);

// The plots as laid out on screen (their bounding box in the window, each at its place) in
// one figure: SVG and PDF as vectors, PNG at `scale` (0.5..4) times their logical size.
// Throws std::runtime_error when there is nothing to draw or the file cannot be written.
void writePlotFigure(const QList<QCustomPlot*>& plots, const QString& path, double scale = 2.0);
// The size (logical pixels) of the figure writePlotFigure draws for these plots.
QSize plotFigureSize(const QList<QCustomPlot*>& plots);

// The view rendered again at `width` device pixels (the height keeps the view's aspect),
// the scene and camera as shown. Needs the view's GL context (a shown view, xvfb or a
// display). Throws std::runtime_error when the view has no context or the width is outside
// 16..kMaxViewExportWidth.
constexpr int kMaxViewExportWidth = 8192;
QImage renderViewImage(VtkViewWidget& view, int width);
// renderViewImage as a PNG file.
void writeViewPng(VtkViewWidget& view, const QString& path, int width);
// The view's size in device pixels (what a 1x export has).
QSize viewPixelSize(const VtkViewWidget& view);

}  // namespace motionlab
