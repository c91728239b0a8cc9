// Figure export (figure_export.h): plots through QCustomPlot's painter into SVG, PDF or a
// scaled raster; VTK views rendered again at the asked size and read back.
#include "widgets/figure_export.h"

// Qt's GL header first (GL_TRUE); no VTK header below pulls in GLEW.
#include <QtGui/qopengl.h>
#include <qcustomplot.h>
#include <QBuffer>
#include <QFileInfo>
#include <QOpenGLContext>
#include <QPdfWriter>
#include <QSvgGenerator>

#include <vtkNew.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkOpenGLState.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "widgets/vtk_view_widget.h"

namespace motionlab {

namespace {

std::runtime_error failure(const QString& path, const QString& why) {
  return std::runtime_error((path + QStringLiteral(": ") + why).toStdString());
}

void writeBytesAtomically(const QString& path, const QByteArray& bytes) {
  writeFileAtomically(path.toStdString(), [&bytes](std::ostream& out) {
    out.write(bytes.constData(), static_cast<std::streamsize>(bytes.size()));
  });
}

// The plots that are shown, and where each sits in the figure (its window's coordinates,
// moved so that the bounding box starts at 0, 0).
struct PlacedPlot {
  QCustomPlot* plot;
  QPoint offset;
};

std::vector<PlacedPlot> placePlots(const QList<QCustomPlot*>& plots, QRect* box) {
  std::vector<PlacedPlot> placed;
  QRect bounds;
  for (QCustomPlot* plot : plots) {
    if (!plot || plot->width() <= 0 || plot->height() <= 0) continue;
    // Hidden plots (a page of the dashboard not shown) are left out, as on screen.
    if (!plot->isVisibleTo(plot->window())) continue;
    const QPoint topLeft = plot->mapTo(plot->window(), QPoint(0, 0));
    placed.push_back({plot, topLeft});
    bounds = bounds.united(QRect(topLeft, plot->size()));
  }
  for (PlacedPlot& p : placed) p.offset -= bounds.topLeft();
  *box = QRect(QPoint(0, 0), bounds.size());
  return placed;
}

// Each plot paints itself (vectors: no cached layers) at its place.
bool paintPlots(QCPPainter& painter, const std::vector<PlacedPlot>& placed, double scale) {
  if (!painter.isActive()) return false;
  painter.setMode(QCPPainter::pmVectorized);
  painter.setMode(QCPPainter::pmNoCaching);
  for (const PlacedPlot& p : placed) {
    painter.save();
    painter.scale(scale, scale);
    painter.translate(p.offset);
    p.plot->toPainter(&painter, p.plot->width(), p.plot->height());
    painter.restore();
  }
  return painter.end();
}

}  // namespace

PlotFormat plotFormatOf(const QString& path) {
  const QString suffix = QFileInfo(path).suffix().toLower();
  if (suffix == QStringLiteral("svg")) return PlotFormat::Svg;
  if (suffix == QStringLiteral("pdf")) return PlotFormat::Pdf;
  if (suffix == QStringLiteral("png")) return PlotFormat::Png;
  throw failure(path, QStringLiteral("export a plot as .svg, .pdf or .png"));
}

QSize plotFigureSize(const QList<QCustomPlot*>& plots) {
  QRect box;
  placePlots(plots, &box);
  return box.size();
}

void writePlotFigure(const QList<QCustomPlot*>& plots, const QString& path, double scale) {
  const PlotFormat format = plotFormatOf(path);
  QRect box;
  const std::vector<PlacedPlot> placed = placePlots(plots, &box);
  if (placed.empty() || box.isEmpty()) throw failure(path, QStringLiteral("no plot is shown"));
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  bool painted = false;
  if (format == PlotFormat::Svg) {
    QSvgGenerator svg;
    svg.setOutputDevice(&buffer);
    svg.setSize(box.size());
    svg.setViewBox(box);
    svg.setTitle(QFileInfo(path).completeBaseName());
    svg.setDescription(QStringLiteral("MotionLab figure"));
    QCPPainter painter(&svg);
    painted = paintPlots(painter, placed, 1.0);
  } else if (format == PlotFormat::Pdf) {
    QPdfWriter pdf(&buffer);
    pdf.setCreator(QStringLiteral("MotionLab"));
    pdf.setResolution(96);
    pdf.setPageSize(QPageSize(box.size(), QPageSize::Point));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    QCPPainter painter(&pdf);
    const double toPage = pdf.width() / std::max(1.0, static_cast<double>(box.width()));
    painted = paintPlots(painter, placed, toPage);
  } else {
    // A raster at `scale` times the logical size: sharp in a paper or on a slide.
    scale = std::clamp(scale, 0.5, 4.0);
    QImage image(box.size() * scale, QImage::Format_RGB32);
    image.fill(Qt::white);
    QCPPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    painted = paintPlots(painter, placed, scale);
    if (painted) painted = image.save(&buffer, "PNG");
  }
  buffer.close();
  if (!painted || bytes.isEmpty())
    throw failure(path, QStringLiteral("the figure could not be drawn"));
  writeBytesAtomically(path, bytes);
}

QSize viewPixelSize(const VtkViewWidget& view) {
  const qreal ratio = view.devicePixelRatioF();
  return QSize(std::max(1, static_cast<int>(std::lround(view.width() * ratio))),
               std::max(1, static_cast<int>(std::lround(view.height() * ratio))));
}

QImage renderViewImage(VtkViewWidget& view, int width) {
  if (width < 16 || width > kMaxViewExportWidth)
    throw std::runtime_error("an image of the view must be 16 to " +
                             std::to_string(kMaxViewExportWidth) + " pixels wide, not " +
                             std::to_string(width));
  QOpenGLContext* context = view.context();
  if (!context || !context->isValid() || !view.isValid())
    throw std::runtime_error("the view is not shown: there is nothing to render");
  const QSize shown = viewPixelSize(view);
  const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(width) *
                                                              shown.height() / shown.width())));
  if (height > kMaxViewExportWidth)
    throw std::runtime_error("an image " + std::to_string(width) +
                             " pixels wide would be too tall for this view");
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(view.renderWindow());
  if (!window) throw std::runtime_error("the view has no OpenGL render window");

  // VTK renders into its own framebuffer, which follows the window's size: render once at the
  // asked size, read it back, and give the window its size again (the next paint is as before).
  const std::array<int, 2> previous{window->GetSize()[0], window->GetSize()[1]};
  vtkNew<vtkUnsignedCharArray> pixels;
  view.makeCurrent();  // not inside a VTK render: rebinding Qt's framebuffer is harmless here
  vtkOpenGLState* state = window->GetState();
  state->Reset();
  state->Push();
  state->vtkglDepthMask(GL_TRUE);
  window->SetSize(width, height);
  window->Render();
  const int read = window->GetRGBACharPixelData(0, 0, width - 1, height - 1, 0, pixels);
  window->SetSize(previous[0], previous[1]);
  state->Pop();
  view.doneCurrent();
  view.requestRender();
  if (read == 0 || pixels->GetNumberOfTuples() != static_cast<vtkIdType>(width) * height)
    throw std::runtime_error("the view could not be read back at " + std::to_string(width) + " x " +
                             std::to_string(height) + " pixels");

  // VTK's rows run bottom-up; the figure is opaque (the view's alpha only blends on screen).
  QImage image(width, height, QImage::Format_RGB32);
  const unsigned char* data = pixels->GetPointer(0);
  for (int y = 0; y < height; ++y) {
    auto* line = reinterpret_cast<QRgb*>(image.scanLine(height - 1 - y));
    const unsigned char* source = data + static_cast<std::size_t>(y) * width * 4;
    for (int x = 0; x < width; ++x, source += 4) line[x] = qRgb(source[0], source[1], source[2]);
  }
  return image;
}

void writeViewPng(VtkViewWidget& view, const QString& path, int width) {
  if (QFileInfo(path).suffix().compare(QStringLiteral("png"), Qt::CaseInsensitive) != 0)
    throw failure(path, QStringLiteral("export a 3-D view as .png"));
  const QImage image = renderViewImage(view, width);
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) throw failure(path, QStringLiteral("PNG encoding failed"));
  buffer.close();
  writeBytesAtomically(path, bytes);
}

}  // namespace motionlab
