#include "widgets/latent_view.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QVBoxLayout>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkGlyph3DMapper.h>
#include <vtkPointData.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "widgets/training_types.h"

namespace motionlab {

namespace {

// Tableau's 10 categorical colours.
const std::array<QColor, 10> kPalette = {
    QColor(31, 119, 180),  QColor(255, 127, 14), QColor(44, 160, 44),   QColor(214, 39, 40),
    QColor(148, 103, 189), QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
    QColor(188, 189, 34),  QColor(23, 190, 207)};

}  // namespace

struct LatentView::Scene {
  vtkSmartPointer<vtkPolyData> points = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkPolyData> lines = vtkSmartPointer<vtkPolyData>::New();
  vtkSmartPointer<vtkSphereSource> glyph = vtkSmartPointer<vtkSphereSource>::New();
  vtkSmartPointer<vtkGlyph3DMapper> pointMapper = vtkSmartPointer<vtkGlyph3DMapper>::New();
  vtkSmartPointer<vtkActor> pointActor = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkActor> lineActor = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkSphereSource> marker = vtkSmartPointer<vtkSphereSource>::New();
  vtkSmartPointer<vtkActor> markerActor = vtkSmartPointer<vtkActor>::New();
  vtkSmartPointer<vtkTextActor> caption = vtkSmartPointer<vtkTextActor>::New();
  vtkSmartPointer<vtkPointPicker> picker = vtkSmartPointer<vtkPointPicker>::New();
  double extent = 1.0;
};

LatentView::LatentView(QWidget* parent) : VtkViewWidget(parent), scene_(std::make_unique<Scene>()) {
  Scene& s = *scene_;
  s.glyph->SetRadius(1.0);  // scaled per point by the "radius" array
  s.glyph->SetThetaResolution(8);
  s.glyph->SetPhiResolution(5);
  s.pointMapper->SetInputData(s.points);
  s.pointMapper->SetSourceConnection(s.glyph->GetOutputPort());
  s.pointMapper->SetScaleArray("radius");
  s.pointMapper->SetScaleModeToScaleByMagnitude();
  s.pointMapper->ScalingOn();
  s.pointMapper->SetScalarModeToUsePointFieldData();
  s.pointMapper->SelectColorArray("colour");
  s.pointMapper->SetColorModeToDirectScalars();
  s.pointMapper->ScalarVisibilityOn();
  s.pointActor->SetMapper(s.pointMapper);
  s.pointActor->GetProperty()->SetSpecular(0.2);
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
  s.lineActor->GetProperty()->SetOpacity(0.6);

  s.marker->SetThetaResolution(20);
  s.marker->SetPhiResolution(14);
  auto markerMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  markerMapper->SetInputConnection(s.marker->GetOutputPort());
  s.markerActor->SetMapper(markerMapper);
  s.markerActor->GetProperty()->SetColor(0.1, 0.1, 0.1);
  s.markerActor->GetProperty()->SetOpacity(0.85);
  s.markerActor->PickableOff();
  s.markerActor->VisibilityOff();

  s.caption->GetTextProperty()->SetFontSize(14);
  s.caption->GetTextProperty()->SetColor(0.15, 0.15, 0.2);
  s.caption->SetDisplayPosition(8, 8);

  // Picks the nearest latent point along the click ray: the polylines hold every point.
  s.picker->SetTolerance(0.01);
  s.picker->PickFromListOn();
  s.picker->AddPickList(s.lineActor);

  vtkRenderer* view = renderer();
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
  rebuild();
}

void LatentView::setLatent(const Eigen::MatrixXd& means, const Eigen::MatrixXd& variances,
                           std::vector<RowRange> ranges, std::vector<std::string> labels) {
  const bool reframe = !framed_ || means.cols() != means_.cols();
  means_ = means;
  variances_ = variances;
  ranges_ = std::move(ranges);
  labels_ = std::move(labels);
  labels_.resize(ranges_.size());
  for (int& d : dimensions_) d = std::clamp(d, 0, std::max(0, latentDimensions() - 1));
  rebuild();
  if (reframe && pointCount() > 0) resetCamera();
}

void LatentView::setDimensions(const std::array<int, 3>& dimensions) {
  const std::array<int, 3> before = dimensions_;
  dimensions_ = dimensions;
  for (int& d : dimensions_) d = std::clamp(d, 0, std::max(0, latentDimensions() - 1));
  if (dimensions_ == before) return;
  rebuild();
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
  rebuild();
}

QColor LatentView::pointColour(int sequence) const {
  if (colouring_ == Colouring::ByLabel) {
    const std::string& label =
        sequence >= 0 && sequence < static_cast<int>(labels_.size()) ? labels_[sequence] : "";
    if (label == "walk") return kPalette[0];
    if (label == "jog") return kPalette[1];
    return kPalette[7];
  }
  return kPalette[static_cast<std::size_t>(std::max(0, sequence)) % kPalette.size()];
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

void LatentView::rebuild() {
  Scene& s = *scene_;
  const int n = pointCount();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetNumberOfPoints(n);
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(1e300), upper = -lower;
  for (int r = 0; r < n; ++r) {
    const Eigen::Vector3d p = position(r);
    points->SetPoint(r, p.data());
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  s.extent = n > 0 ? std::max((upper - lower).norm(), 1e-6) : 1.0;

  // Sphere radius: the posterior standard deviation (mean over the three shown dimensions),
  // kept between 0.3% and 1.5% of the cloud's extent so that points stay visible and separate.
  auto radius = vtkSmartPointer<vtkDoubleArray>::New();
  radius->SetName("radius");
  radius->SetNumberOfTuples(n);
  auto colour = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colour->SetName("colour");
  colour->SetNumberOfComponents(3);
  colour->SetNumberOfTuples(n);
  const bool hasVariance = variances_.rows() == n && variances_.cols() == means_.cols();
  const double smallest = 0.003 * s.extent, largest = 0.015 * s.extent;
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto lineColour = vtkSmartPointer<vtkUnsignedCharArray>::New();
  lineColour->SetName("colour");
  lineColour->SetNumberOfComponents(3);
  for (std::size_t q = 0; q < ranges_.size(); ++q) {
    const RowRange& range = ranges_[q];
    const QColor c = pointColour(static_cast<int>(q));
    const unsigned char rgb[3] = {static_cast<unsigned char>(c.red()),
                                  static_cast<unsigned char>(c.green()),
                                  static_cast<unsigned char>(c.blue())};
    lines->InsertNextCell(range.size());
    for (int r = range.start; r < range.end && r < n; ++r) {
      lines->InsertCellPoint(r);
      colour->SetTypedTuple(r, rgb);
      double sd = 0.0;
      if (hasVariance)
        sd =
            std::sqrt(std::max(0.0, (variances_(r, dimensions_[0]) + variances_(r, dimensions_[1]) +
                                     variances_(r, dimensions_[2])) /
                                        3.0));
      radius->SetValue(r, std::clamp(sd, smallest, largest));
    }
    lineColour->InsertNextTypedTuple(rgb);
  }
  s.points->SetPoints(points);
  s.points->GetPointData()->Initialize();
  s.points->GetPointData()->AddArray(radius);
  s.points->GetPointData()->AddArray(colour);
  s.points->Modified();
  s.lines->SetPoints(points);
  s.lines->SetLines(lines);
  s.lines->GetCellData()->Initialize();
  s.lines->GetCellData()->AddArray(lineColour);
  s.lines->Modified();
  s.pointActor->SetVisibility(n > 0);
  s.lineActor->SetVisibility(n > 0);

  const int row = rowOf(selectedSequence_, selectedFrame_);
  if (row >= 0 && row < n) {
    s.marker->SetCenter(position(row).data());
    s.marker->SetRadius(0.045 * s.extent);
    s.markerActor->VisibilityOn();
  } else {
    s.markerActor->VisibilityOff();
  }
  if (n > 0) {
    s.caption->SetInput(qPrintable(tr("x: latent %1   y: latent %2   z: latent %3   (%4 frames)")
                                       .arg(dimensions_[0] + 1)
                                       .arg(dimensions_[1] + 1)
                                       .arg(dimensions_[2] + 1)
                                       .arg(n)));
  } else {
    s.caption->SetInput(qPrintable(tr("No latent space yet: train a GP model")));
  }
  renderer()->ResetCameraClippingRange();
  requestRender();
}

void LatentView::setSelected(int sequence, int frame) {
  selectedSequence_ = sequence;
  selectedFrame_ = frame;
  rebuild();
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
  view->ResetCamera();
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

LatentPanel::LatentPanel(QWidget* parent) : QWidget(parent) {
  view_ = new LatentView;
  auto* controls = new QHBoxLayout;
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    axes_[a] = new QComboBox;
    axes_[a]->setObjectName(QStringLiteral("latentAxis") + names[a]);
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
    if (on) updateDimensionBoxes(view_->latentDimensions(), weights_);
  });
  colouring_ = new QComboBox;
  colouring_->setObjectName("colouringCombo");
  colouring_->addItem(tr("by sequence"));
  colouring_->addItem(tr("by label"));
  connect(colouring_, &QComboBox::currentIndexChanged, this, [this](int index) {
    view_->setColouring(index == 1 ? LatentView::Colouring::ByLabel
                                   : LatentView::Colouring::BySequence);
  });
  auto* frame = new QPushButton(tr("Frame"));
  connect(frame, &QPushButton::clicked, view_, &LatentView::resetCamera);
  controls->addWidget(followArd_);
  controls->addSpacing(8);
  controls->addWidget(new QLabel(tr("colour")));
  controls->addWidget(colouring_);
  controls->addWidget(frame);
  controls->addStretch(1);
  info_ = new QLabel;
  info_->setObjectName("latentInfo");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(controls);
  layout->addWidget(view_, 1);
  layout->addWidget(info_);
}

void LatentPanel::showSnapshot(const GpSnapshot& snapshot) {
  weights_ = snapshot.ardWeights;
  std::vector<RowRange> ranges;
  std::vector<std::string> labels;
  if (snapshot.data) {
    ranges = snapshot.data->ranges;
    labels = snapshot.data->labels;
  }
  view_->setLatent(snapshot.means, snapshot.variances, std::move(ranges), std::move(labels));
  updateDimensionBoxes(static_cast<int>(snapshot.means.cols()), weights_);
  info_->setText(tr("Iteration %1 of %2, noise precision %3")
                     .arg(snapshot.iteration)
                     .arg(snapshot.totalIterations)
                     .arg(snapshot.noisePrecision, 0, 'g', 4));
}

void LatentPanel::updateDimensionBoxes(int latentDimensions, const Eigen::VectorXd& weights) {
  updating_ = true;
  for (QComboBox* box : axes_) {
    const int current = box->currentIndex();
    if (box->count() != latentDimensions) {
      box->clear();
      for (int q = 0; q < latentDimensions; ++q) box->addItem(QString::number(q + 1));
    }
    for (int q = 0; q < latentDimensions; ++q)
      box->setItemText(q, weights.size() == latentDimensions
                              ? tr("%1 (ARD %2)").arg(q + 1).arg(weights(q), 0, 'g', 3)
                              : QString::number(q + 1));
    if (current >= 0 && current < latentDimensions) box->setCurrentIndex(current);
  }
  std::array<int, 3> dims = view_->dimensions();
  if (followArd_->isChecked() && weights.size() == latentDimensions && latentDimensions > 0)
    dims = LatentView::largestDimensions(weights);
  for (std::size_t a = 0; a < 3; ++a)
    if (dims[a] < latentDimensions) axes_[a]->setCurrentIndex(dims[a]);
  updating_ = false;
  applyDimensions();
}

void LatentPanel::applyDimensions() {
  if (updating_) return;
  view_->setDimensions({std::max(0, axes_[0]->currentIndex()),
                        std::max(0, axes_[1]->currentIndex()),
                        std::max(0, axes_[2]->currentIndex())});
}

}  // namespace motionlab
