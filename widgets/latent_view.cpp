// The latent view: its VTK pipeline, colourings, camera and picking (the panel around it is
// in latent_panel.cpp).
#include "widgets/latent_view.h"

#include <QMouseEvent>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTexture.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numeric>

namespace motionlab {

namespace {

// The Okabe-Ito palette (safe for the common colour-vision deficiencies), black left out: the
// mark is near-black. Sequences beyond the seventh repeat the hues a shade lighter or darker
// per round, and the legend says so.
const std::array<QColor, 7> kPalette = {
    QColor(0, 114, 178),   QColor(230, 159, 0),  QColor(0, 158, 115), QColor(213, 94, 0),
    QColor(204, 121, 167), QColor(86, 180, 233), QColor(240, 228, 66)};
const QColor kUnlabelled(130, 130, 130);

// The sphere look of a splat: discs of the splat's radius, shaded as if lit from the viewer.
// vtkPointGaussianMapper draws each point as one screen-aligned quad, so thousands of
// variance-sized points cost a few thousand triangles instead of a glyph mesh each.
const char* const kSphereSplat =
    "//VTK::Color::Impl\n"
    "  float dist = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "  if (dist > 1.0) { discard; }\n"
    "  float shade = 0.45 + 0.55 * sqrt(1.0 - dist);\n"
    "  ambientColor *= shade;\n"
    "  diffuseColor *= shade;\n";

}  // namespace

// One VTK pipeline for the life of the view: later data only refill its arrays in place.
struct LatentView::Scene {
  vtkSmartPointer<vtkPoints> positions = vtkSmartPointer<vtkPoints>::New();
  vtkSmartPointer<vtkDoubleArray> radius = vtkSmartPointer<vtkDoubleArray>::New();
  vtkSmartPointer<vtkUnsignedCharArray> colour = vtkSmartPointer<vtkUnsignedCharArray>::New();
  vtkSmartPointer<vtkCellArray> lineCells = vtkSmartPointer<vtkCellArray>::New();
  vtkSmartPointer<vtkUnsignedCharArray> lineColour = vtkSmartPointer<vtkUnsignedCharArray>::New();
  vtkSmartPointer<vtkPolyData> points = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkPolyData> lines = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkPointGaussianMapper> pointMapper =
      vtkSmartPointer<vtkPointGaussianMapper>::New();
  vtkSmartPointer<vtkActor> pointActor = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkActor> lineActor = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkSphereSource> marker = vtkSmartPointer<vtkSphereSource>::New();
  vtkSmartPointer<vtkActor> markerActor = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkTextActor> caption = vtkSmartPointer<vtkTextActor>::New();
  vtkSmartPointer<vtkPointPicker> picker = vtkSmartPointer<vtkPointPicker>::New();
  vtkSmartPointer<vtkPlaneSource> slicePlane = vtkSmartPointer<vtkPlaneSource>::New();
  vtkSmartPointer<vtkTexture> sliceTexture = vtkSmartPointer<vtkTexture>::New();
  vtkSmartPointer<vtkActor> sliceActor = vtkSmartPointer<vtkActor>::New();
  std::string captionText;
  double extent = 1.0;
};

LatentView::LatentView(QWidget* parent) : VtkViewWidget(parent), scene_(std::make_unique<Scene>()) {
  Scene& s = *scene_;
  s.radius->SetName("radius");
  s.colour->SetName("colour");
  s.colour->SetNumberOfComponents(3);
  s.lineColour->SetName("colour");
  s.lineColour->SetNumberOfComponents(3);
  s.points->SetPoints(s.positions);
  s.points->GetPointData()->AddArray(s.radius);
  s.points->GetPointData()->AddArray(s.colour);
  s.lines->SetPoints(s.positions);
  s.lines->SetLines(s.lineCells);
  s.lines->GetCellData()->AddArray(s.lineColour);

  s.pointMapper->SetInputData(s.points);
  s.pointMapper->SetScaleArray("radius");  // world units: the radius of each point
  s.pointMapper->SetScaleFactor(1.0);
  s.pointMapper->SetSplatShaderCode(kSphereSplat);
  s.pointMapper->SetTriangleScale(1.0);  // the disc fills its quad: no fragments wasted
  s.pointMapper->EmissiveOff();          // opaque, depth-tested
  s.pointMapper->SetScalarModeToUsePointFieldData();
  s.pointMapper->SelectColorArray("colour");
  s.pointMapper->SetColorModeToDirectScalars();
  s.pointMapper->ScalarVisibilityOn();
  s.pointActor->SetMapper(s.pointMapper);
  s.pointActor->PickableOff();

  auto lineMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  lineMapper->SetInputData(s.lines);
  lineMapper->SetScalarModeToUseCellFieldData();
  lineMapper->SelectColorArray("colour");
  lineMapper->SetColorModeToDirectScalars();
  lineMapper->ScalarVisibilityOn();
  s.lineActor->SetMapper(lineMapper);
  s.lineActor->GetProperty()->SetLineWidth(1.5);
  s.lineActor->GetProperty()->LightingOff();
  // Everything is opaque (lines pale by colour, not alpha): translucent geometry would add
  // VTK's translucent pass, full-window framebuffer work that llvmpipe pays on every frame.

  s.marker->SetThetaResolution(20);
  s.marker->SetPhiResolution(14);
  auto markerMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  markerMapper->SetInputConnection(s.marker->GetOutputPort());
  s.markerActor->SetMapper(markerMapper);
  s.markerActor->GetProperty()->SetColor(0.1, 0.1, 0.1);

  s.markerActor->PickableOff();
  s.markerActor->VisibilityOff();

  s.caption->GetTextProperty()->SetFontSize(14);
  s.caption->GetTextProperty()->SetColor(0.15, 0.15, 0.2);
  // On a plate of its own: points drawn under the caption do not make it unreadable.
  s.caption->GetTextProperty()->SetBackgroundColor(1.0, 1.0, 1.0);
  s.caption->GetTextProperty()->SetBackgroundOpacity(0.85);
  s.caption->SetDisplayPosition(8, 8);

  // Picks the nearest latent point along the click ray: the polylines hold every point.
  s.picker->SetTolerance(0.01);
  s.picker->PickFromListOn();
  s.picker->AddPickList(s.lineActor);

  auto sliceMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  sliceMapper->SetInputConnection(s.slicePlane->GetOutputPort());
  s.sliceTexture->InterpolateOn();
  s.sliceActor->SetMapper(sliceMapper);
  s.sliceActor->SetTexture(s.sliceTexture);
  s.sliceActor->GetProperty()->LightingOff();
  s.sliceActor->GetProperty()->SetOpacity(0.55);
  s.sliceActor->PickableOff();
  s.sliceActor->VisibilityOff();

  vtkRenderer* view = renderer();
  view->AddActor(s.sliceActor);
  view->AddActor(s.lineActor);
  view->AddActor(s.pointActor);
  view->AddActor(s.markerActor);
  view->AddViewProp(s.caption);
  view->GradientBackgroundOn();
  view->SetBackground(0.86, 0.88, 0.91);
  view->SetBackground2(1.0, 1.0, 1.0);
  clear();
}

LatentView::~LatentView() = default;

void LatentView::clear() {
  means_.resize(0, 0);
  variances_.resize(0, 0);
  ranges_.clear();
  labels_.clear();
  selectedSequence_ = selectedFrame_ = -1;
  framed_ = false;
  scene_->sliceActor->VisibilityOff();
  rebuildTopology();
  rebuildGeometry();
  updateMarker();
  requestRender();
}

namespace {

bool sameRanges(const std::vector<RowRange>& a, const std::vector<RowRange>& b) {
  return std::equal(
      a.begin(), a.end(), b.begin(), b.end(),
      [](const RowRange& x, const RowRange& y) { return x.start == y.start && x.end == y.end; });
}

}  // namespace

void LatentView::setLatent(const Eigen::MatrixXd& means, const Eigen::MatrixXd& variances,
                           std::vector<RowRange> ranges, std::vector<std::string> labels,
                           const std::array<int, 3>* dimensions) {
  const bool reframe = !framed_ || means.cols() != means_.cols();
  labels.resize(ranges.size());
  const bool topology =
      means.rows() != means_.rows() || !sameRanges(ranges, ranges_) || labels != labels_;
  const std::array<int, 3> before = dimensions_;
  means_ = means;
  variances_ = variances;
  ranges_ = std::move(ranges);
  labels_ = std::move(labels);
  if (dimensions) dimensions_ = *dimensions;
  for (int& d : dimensions_) d = std::clamp(d, 0, std::max(0, latentDimensions() - 1));
  if (topology) rebuildTopology();
  rebuildGeometry();
  updateMarker();
  requestRender();
  if ((reframe || dimensions_ != before) && pointCount() > 0) resetCamera();
}

void LatentView::setDimensions(const std::array<int, 3>& dimensions) {
  const std::array<int, 3> before = dimensions_;
  dimensions_ = dimensions;
  for (int& d : dimensions_) d = std::clamp(d, 0, std::max(0, latentDimensions() - 1));
  if (dimensions_ == before) return;
  rebuildGeometry();
  updateMarker();
  requestRender();
  if (pointCount() > 0) resetCamera();
}

std::array<int, 3> LatentView::largestDimensions(const Eigen::VectorXd& weights) {
  std::vector<int> order(static_cast<std::size_t>(weights.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&weights](int a, int b) { return weights(a) > weights(b); });
  std::array<int, 3> best{0, 0, 0};
  for (std::size_t i = 0; i < 3; ++i)
    best[i] = order.empty() ? 0 : order[std::min(i, order.size() - 1)];
  return best;
}

void LatentView::setColouring(Colouring colouring) {
  if (colouring == colouring_) return;
  colouring_ = colouring;
  rebuildTopology();
  requestRender();
}

QColor LatentView::timeColour(double t) {
  // Five stops of matplotlib's viridis, linearly interpolated.
  static const std::array<std::array<double, 3>, 5> kStops = {
      {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  const double x = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (kStops.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), kStops.size() - 2);
  const double u = x - static_cast<double>(i);
  std::array<int, 3> rgb{};
  for (std::size_t c = 0; c < 3; ++c)
    rgb[c] = static_cast<int>(std::lround((1.0 - u) * kStops[i][c] + u * kStops[i + 1][c]));
  return QColor(rgb[0], rgb[1], rgb[2]);
}

QColor LatentView::categoryColour(int category) {
  if (category < 0) return noValueColour();
  const auto index = static_cast<std::size_t>(category);
  const QColor hue = kPalette[index % kPalette.size()];
  const std::size_t round = index / kPalette.size();
  if (round == 0) return hue;
  // Rounds alternate darker and lighter, further each time.
  const int step = 100 + 30 * static_cast<int>((round + 1) / 2);
  return round % 2 == 1 ? hue.darker(step) : hue.lighter(std::min(step, 160));
}

void LatentView::setPointValues(const Eigen::VectorXd& values, double low, double high) {
  values_ = values;
  valueLow_ = low;
  valueHigh_ = high;
  colouring_ = Colouring::ByValue;
  rebuildTopology();
  requestRender();
}

void LatentView::setPointCategories(std::vector<int> categories, std::vector<QString> names) {
  categories_ = std::move(categories);
  categoryNames_ = std::move(names);
  colouring_ = Colouring::ByCategory;
  rebuildTopology();
  requestRender();
}

QColor LatentView::pointColour(int sequence, int frame) const {
  if (colouring_ == Colouring::ByValue || colouring_ == Colouring::ByCategory) {
    const int row = rowOf(sequence, frame);
    if (row < 0) return noValueColour();
    if (colouring_ == Colouring::ByCategory)
      return row < static_cast<int>(categories_.size())
                 ? categoryColour(categories_[static_cast<std::size_t>(row)])
                 : noValueColour();
    if (values_.size() != pointCount() || !std::isfinite(values_(row))) return noValueColour();
    const double span = valueHigh_ - valueLow_;
    return timeColour(span > 0.0 ? (values_(row) - valueLow_) / span : 0.5);
  }
  if (colouring_ != Colouring::ByTime) return pointColour(sequence);
  const int n = sequence >= 0 && sequence < static_cast<int>(ranges_.size())
                    ? ranges_[static_cast<std::size_t>(sequence)].size()
                    : 1;
  return timeColour(n > 1 ? static_cast<double>(frame) / (n - 1) : 0.0);
}

QColor LatentView::pointColour(int sequence) const {
  if (colouring_ == Colouring::ByTime || colouring_ == Colouring::ByValue ||
      colouring_ == Colouring::ByCategory)
    return QColor(150, 150, 150);
  if (colouring_ == Colouring::ByLabel) {
    const std::string& label =
        sequence >= 0 && sequence < static_cast<int>(labels_.size()) ? labels_[sequence] : "";
    if (label == "walk") return kPalette[0];
    if (label == "jog") return kPalette[1];
    return kUnlabelled;
  }
  return categoryColour(std::max(0, sequence));
}

QString LatentView::legendHtml() const {
  auto swatch = [](const QColor& colour, const QString& text) {
    return QStringLiteral("<span style=\"color:%1\">&#9632;</span>&nbsp;%2")
        .arg(colour.name(), text.toHtmlEscaped());
  };
  if (means_.rows() == 0) return {};
  switch (colouring_) {
    case Colouring::ByLabel:
      return swatch(kPalette[0], tr("walk")) + QStringLiteral("&nbsp;&nbsp;") +
             swatch(kPalette[1], tr("jog")) + QStringLiteral("&nbsp;&nbsp;") +
             swatch(kUnlabelled, tr("other"));
    case Colouring::ByTime:
      return swatch(timeColour(0.0), tr("first frame")) + QStringLiteral(" &rarr; ") +
             swatch(timeColour(0.5), tr("middle")) + QStringLiteral(" &rarr; ") +
             swatch(timeColour(1.0), tr("last frame of each sequence"));
    case Colouring::ByValue:
      return {};
    case Colouring::ByCategory: {
      QString text;
      for (std::size_t c = 0; c < categoryNames_.size(); ++c)
        text += swatch(categoryColour(static_cast<int>(c)), categoryNames_[c]) +
                QStringLiteral("&nbsp;&nbsp;");
      return text;  // grey: none (the combo box's tool tip says so)
    }
    case Colouring::BySequence:
      break;
  }
  const int sequences = static_cast<int>(ranges_.size());
  QString text;
  for (int q = 0; q < std::min<int>(sequences, static_cast<int>(kPalette.size())); ++q)
    text += swatch(pointColour(q), QString::number(q + 1)) + QStringLiteral(" ");
  if (sequences > static_cast<int>(kPalette.size()))
    text += tr("… %1 sequences: the %2 hues repeat darker / lighter; click a point to name its "
               "sequence")
                .arg(sequences)
                .arg(kPalette.size());
  return text;
}

Eigen::Vector3d LatentView::position(int row) const {
  return {means_(row, dimensions_[0]), means_(row, dimensions_[1]), means_(row, dimensions_[2])};
}

int LatentView::rowOf(int sequence, int frame) const {
  if (sequence < 0 || sequence >= static_cast<int>(ranges_.size())) return -1;
  const RowRange& range = ranges_[static_cast<std::size_t>(sequence)];
  if (frame < 0 || frame >= range.size()) return -1;
  return range.start + frame;
}

// What changes only with the sequences and the colouring: the polylines and the colours.
void LatentView::rebuildTopology() {
  Scene& s = *scene_;
  const int n = pointCount();
  s.colour->SetNumberOfTuples(n);
  const unsigned char grey[3] = {127, 127, 127};
  for (int r = 0; r < n; ++r) s.colour->SetTypedTuple(r, grey);  // rows of no sequence
  s.lineCells->Reset();
  s.lineColour->SetNumberOfTuples(static_cast<vtkIdType>(ranges_.size()));
  for (std::size_t q = 0; q < ranges_.size(); ++q) {
    const RowRange& range = ranges_[q];
    const QColor c = pointColour(static_cast<int>(q));
    const unsigned char rgb[3] = {static_cast<unsigned char>(c.red()),
                                  static_cast<unsigned char>(c.green()),
                                  static_cast<unsigned char>(c.blue())};
    const int first = std::clamp(range.start, 0, n), last = std::clamp(range.end, first, n);
    const bool perFrame = colouring_ == Colouring::ByTime || colouring_ == Colouring::ByValue ||
                          colouring_ == Colouring::ByCategory;
    s.lineCells->InsertNextCell(last - first);
    for (int r = first; r < last; ++r) {
      s.lineCells->InsertCellPoint(r);
      if (perFrame) {
        const QColor t = pointColour(static_cast<int>(q), r - range.start);
        const unsigned char frameRgb[3] = {static_cast<unsigned char>(t.red()),
                                           static_cast<unsigned char>(t.green()),
                                           static_cast<unsigned char>(t.blue())};
        s.colour->SetTypedTuple(r, frameRgb);
      } else {
        s.colour->SetTypedTuple(r, rgb);
      }
    }
    // 60% of the colour on white: what an alpha of 0.6 gave on the light background.
    const unsigned char pale[3] = {static_cast<unsigned char>(0.6 * rgb[0] + 102),
                                   static_cast<unsigned char>(0.6 * rgb[1] + 102),
                                   static_cast<unsigned char>(0.6 * rgb[2] + 102)};
    s.lineColour->SetTypedTuple(static_cast<vtkIdType>(q), pale);
  }
  s.colour->Modified();
  s.lineCells->Modified();
  s.lineColour->Modified();
  s.lines->Modified();
  s.points->Modified();
}

// What changes with every snapshot: positions and radii, written into the existing arrays.
void LatentView::rebuildGeometry() {
  Scene& s = *scene_;
  const int n = pointCount();
  s.positions->SetNumberOfPoints(n);
  s.radius->SetNumberOfTuples(n);
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e300), upper = -lower;
  for (int r = 0; r < n; ++r) {
    const Eigen::Vector3d p = position(r);
    s.positions->SetPoint(r, p.data());
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  s.extent = n > 0 ? std::max((upper - lower).norm(), 1e-6) : 1.0;
  // Radius: the posterior standard deviation (mean over the three shown dimensions), kept
  // between 0.3% and 1.5% of the cloud's extent so that points stay visible and separate.
  const bool hasVariance = variances_.rows() == n && variances_.cols() == means_.cols();
  const double smallest = 0.003 * s.extent, largest = 0.015 * s.extent;
  for (int r = 0; r < n; ++r) {
    double sd = 0.0;
    if (hasVariance)
      sd = std::sqrt(std::max(0.0, (variances_(r, dimensions_[0]) + variances_(r, dimensions_[1]) +
                                    variances_(r, dimensions_[2])) /
                                       3.0));
    s.radius->SetValue(r, std::clamp(sd, smallest, largest));
  }
  s.positions->Modified();
  s.radius->Modified();
  s.points->Modified();
  s.lines->Modified();
  s.pointActor->SetVisibility(n > 0);
  s.lineActor->SetVisibility(n > 0);

  updateCaption();
  renderer()->ResetCameraClippingRange();
}

void LatentView::updateCaption() {
  Scene& s = *scene_;
  // The caption's font is 14 device pixels; its characters average under 8 pixels wide.
  const double devicePixels = width() * devicePixelRatioF() - 16.0;
  const int maxChars = std::max(16, static_cast<int>(devicePixels / 8.0));
  const std::string text = wrapLines(captionText(), maxChars).toStdString();
  if (text != s.captionText) {  // a new caption is a new texture: only when it changes
    s.captionText = text;
    s.caption->SetInput(text.c_str());
  }
}

void LatentView::resizeGL(int width, int height) {
  VtkViewWidget::resizeGL(width, height);
  updateCaption();
}

QString LatentView::wrapLines(const QString& text, int maxChars) {
  QStringList out;
  for (const QString& line : text.split(QLatin1Char('\n'))) {
    QString current;
    // Runs of spaces (the axes line's separators) stay inside a line, not at a break.
    for (const QString& word : line.split(QLatin1Char(' '))) {
      const QString candidate = current.isNull() ? word : current + QLatin1Char(' ') + word;
      if (!current.isNull() && !current.trimmed().isEmpty() && candidate.size() > maxChars &&
          !word.isEmpty()) {
        out << current.trimmed();
        current = word;
      } else {
        current = candidate;
      }
    }
    out << current.trimmed();
  }
  return out.join(QLatin1Char('\n'));
}

void LatentView::setTitle(const QString& title) {
  if (title == title_) return;
  title_ = title;
  rebuildGeometry();
  requestRender();
}

QString LatentView::captionText() const {
  if (pointCount() == 0) return tr("No latent space yet: train a GP model or open one");
  const QString axes = tr("x: latent %1   y: latent %2   z: latent %3   (%4 frames)")
                           .arg(dimensions_[0] + 1)
                           .arg(dimensions_[1] + 1)
                           .arg(dimensions_[2] + 1)
                           .arg(pointCount());
  return title_.isEmpty() ? axes : title_ + QLatin1Char('\n') + axes;
}

void LatentView::setConfidenceSlice(const QImage& image, double x0, double x1, double y0, double y1,
                                    double height) {
  Scene& s = *scene_;
  if (image.isNull()) {
    s.sliceActor->VisibilityOff();
    requestRender();
    return;
  }
  const QImage rgba = image.convertToFormat(QImage::Format_RGBA8888);
  auto pixels = vtkSmartPointer<vtkImageData>::New();
  pixels->SetDimensions(rgba.width(), rgba.height(), 1);
  pixels->AllocateScalars(VTK_UNSIGNED_CHAR, 4);
  for (int r = 0; r < rgba.height(); ++r) {  // VTK's row 0 is the bottom, QImage's the top
    const uchar* from = rgba.constScanLine(rgba.height() - 1 - r);
    auto* to = static_cast<unsigned char*>(pixels->GetScalarPointer(0, r, 0));
    std::copy(from, from + 4 * rgba.width(), to);
  }
  s.sliceTexture->SetInputData(pixels);
  // The plane in the view's (x, y, z) = the first, second and third shown dimensions.
  s.slicePlane->SetOrigin(x0, y0, height);
  s.slicePlane->SetPoint1(x1, y0, height);
  s.slicePlane->SetPoint2(x0, y1, height);
  s.sliceActor->VisibilityOn();
  sliceExtent_ = {x0, x1, y0, y1, height};
  requestRender();
}

bool LatentView::hasConfidenceSlice() const { return scene_->sliceActor->GetVisibility() != 0; }

void LatentView::updateMarker() {
  Scene& s = *scene_;
  const int row = rowOf(selectedSequence_, selectedFrame_);
  if (row >= 0 && row < pointCount()) {
    s.marker->SetCenter(position(row).data());
    s.marker->SetRadius(0.045 * s.extent);
    s.markerActor->VisibilityOn();
  } else {
    s.markerActor->VisibilityOff();
  }
}

void LatentView::paintGL() {
  if (!warmedUp_ && context() && isValid()) {
    warmedUp_ = true;
    if (pointCount() == 0) {
      fillWarmUpScene();
      VtkViewWidget::paintGL();  // drawn, never shown: the real frame below replaces it
      rebuildTopology();
      rebuildGeometry();
      updateMarker();
      framed_ = false;
    }
  }
  VtkViewWidget::paintGL();
}

// Two points, their line and the mark, with the properties the real scene has.
void LatentView::fillWarmUpScene() {
  Scene& s = *scene_;
  s.positions->SetNumberOfPoints(2);
  s.positions->SetPoint(0, 0.0, 0.0, 0.0);
  s.positions->SetPoint(1, 1.0, 0.0, 0.0);
  s.radius->SetNumberOfTuples(2);
  s.radius->SetValue(0, 0.05);
  s.radius->SetValue(1, 0.05);
  s.colour->SetNumberOfTuples(2);
  const unsigned char rgb[3] = {31, 119, 180};
  s.colour->SetTypedTuple(0, rgb);
  s.colour->SetTypedTuple(1, rgb);
  s.lineCells->Reset();
  s.lineCells->InsertNextCell(2);
  s.lineCells->InsertCellPoint(0);
  s.lineCells->InsertCellPoint(1);
  s.lineColour->SetNumberOfTuples(1);
  s.lineColour->SetTypedTuple(0, rgb);
  for (vtkObject* changed : std::initializer_list<vtkObject*>{
           s.positions, s.radius, s.colour, s.lineCells, s.lineColour, s.points, s.lines})
    changed->Modified();
  s.marker->SetCenter(0.0, 0.0, 0.0);
  s.marker->SetRadius(0.1);
  s.pointActor->VisibilityOn();
  s.lineActor->VisibilityOn();
  s.markerActor->VisibilityOn();
  renderer()->ResetCamera();  // in view: the renderer culls what the camera cannot see
}

void LatentView::setSelected(int sequence, int frame) {
  if (sequence == selectedSequence_ && frame == selectedFrame_) return;
  selectedSequence_ = sequence;
  selectedFrame_ = frame;
  updateMarker();  // only the mark moves
  requestRender();
}

void LatentView::resetCamera() {
  vtkRenderer* view = renderer();
  view->ResetCamera();
  vtkCamera* camera = view->GetActiveCamera();
  double focal[3];
  camera->GetFocalPoint(focal);
  const double distance = camera->GetDistance();
  camera->SetPosition(focal[0], focal[1], focal[2] + distance);
  camera->SetViewUp(0.0, 1.0, 0.0);
  // Looking down the third axis only the first two extents show: frame those (VTK fits a
  // sphere around the box, which the depth extent would make needlessly large).
  double bounds[6];
  scene_->points->GetBounds(bounds);
  if (pointCount() > 0 && bounds[0] <= bounds[1]) {
    const double middle = 0.5 * (bounds[4] + bounds[5]);
    bounds[4] = bounds[5] = middle;
    view->ResetCamera(bounds);
  } else {
    view->ResetCamera();
  }
  view->ResetCameraClippingRange();
  framed_ = true;
  requestRender();
}

QPointF LatentView::displayPosition(int sequence, int frame) const {
  const int row = rowOf(sequence, frame);
  if (row < 0) return {-1, -1};
  const Eigen::Vector3d p = position(row);
  vtkRenderer* view = renderer();
  view->SetWorldPoint(p.x(), p.y(), p.z(), 1.0);
  view->WorldToDisplay();
  double display[3];
  view->GetDisplayPoint(display);
  const qreal ratio = devicePixelRatioF();
  return {display[0] / ratio, height() - display[1] / ratio};
}

bool LatentView::pick(const QPointF& widgetPosition) {
  const qreal ratio = devicePixelRatioF();
  const double x = widgetPosition.x() * ratio;
  const double y = (height() - widgetPosition.y()) * ratio;
  Scene& s = *scene_;
  if (pointCount() == 0 || !s.picker->Pick(x, y, 0.0, renderer())) return false;
  const vtkIdType id = s.picker->GetPointId();
  if (id < 0 || id >= pointCount()) return false;
  for (std::size_t q = 0; q < ranges_.size(); ++q) {
    if (id >= ranges_[q].start && id < ranges_[q].end) {
      const int frame = static_cast<int>(id) - ranges_[q].start;
      setSelected(static_cast<int>(q), frame);
      emit pointPicked(static_cast<int>(q), frame);
      return true;
    }
  }
  return false;
}

void LatentView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) {
    pressPosition_ = event->position();
    pressed_ = true;
  }
  VtkViewWidget::mousePressEvent(event);
}

void LatentView::mouseReleaseEvent(QMouseEvent* event) {
  VtkViewWidget::mouseReleaseEvent(event);
  // A click, not a drag: pick.
  if (event->button() == Qt::LeftButton && pressed_) {
    pressed_ = false;
    if ((event->position() - pressPosition_).manhattanLength() < 4) pick(event->position());
  }
}

}  // namespace motionlab
