// Tier 3 (xvfb): the latent view coloured by a quantity and the split latent view. The colour
// of each point follows the chosen quantity (the largest channel value gets the ramp's top
// colour, as drawn on screen too), the colour bar spans the data's range with the quantity's
// name and unit, speed and gait phase (CMU 35_01) and the support legend, the predictive
// variance of a small trained model; a second panel shows its own model, caption and
// dimensions; the window's View > Split latent view, whose second view picks frames and marks
// the frame shown; the previous-run curves name their data.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QSettings>
#include <QSignalSpy>
#include <QtTest>

#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "app/gui/main_window.h"
#include "core/authoring/latent_decoder.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/dataset.h"
#include "core/motion/motion_speed.h"
#include "io/asf_amc.h"
#include "io/datasets.h"
#include "widgets/colour_bar.h"
#include "widgets/latent_colouring.h"
#include "widgets/latent_models.h"
#include "widgets/latent_view.h"
#include "widgets/playback_controls.h"
#include "widgets/training_dashboard.h"
#include "widgets/training_data.h"
#include "widgets/training_types.h"

using motionlab::ColourBar;
using motionlab::Dataset;
using motionlab::GpSnapshot;
using motionlab::LatentPanel;
using motionlab::LatentView;

namespace {

// Two sequences of 30 frames, 3 channels: channel 1 peaks at frame 12 of sequence 1; the
// root-less data move fastest where channel 2 changes most.
std::shared_ptr<Dataset> threeChannels() {
  auto data = std::make_shared<Dataset>();
  data->name = "three";
  data->frameRate = 30.0;
  data->channelNames = {"a.rx", "b.tx", "c"};
  for (int s = 0; s < 2; ++s) {
    motionlab::Sequence sequence;
    sequence.name = "seq" + std::to_string(s);
    sequence.frames.resize(30, 3);
    for (int f = 0; f < 30; ++f)
      sequence.frames.row(f) << std::sin(0.2 * f + s), (s == 1 && f == 12 ? 9.0 : 0.1 * f),
          s == 0 ? 0.01 * f * f : 0.0;
    data->sequences.push_back(std::move(sequence));
  }
  return data;
}

// A snapshot of a model of `data` (latent points on a spiral).
GpSnapshot snapshotOf(const Dataset& dataset, int latentDims = 3) {
  GpSnapshot s;
  auto data = std::make_shared<motionlab::TrainingData>(motionlab::prepareTrainingData(dataset));
  const int n = data->ranges.back().end;
  s.means = Eigen::MatrixXd::Zero(n, latentDims);
  for (int r = 0; r < n; ++r) {
    const double a = 0.2 * r;
    s.means(r, 0) = std::cos(a) * (1.0 + static_cast<double>(r) / n);  // a spiral: apart
    s.means(r, 1) = std::sin(a) * (1.0 + static_cast<double>(r) / n);
    if (latentDims > 2) s.means(r, 2) = 0.01 * r;
    for (int q = 3; q < latentDims; ++q) s.means(r, q) = std::sin(q * a);
  }
  s.variances = Eigen::MatrixXd::Constant(n, latentDims, 1.0);  // the largest discs
  s.iteration = s.totalIterations = 10;
  s.final = true;
  s.data = data;
  return s;
}

// A snapshot of a small Bayesian GP-LVM with `latentDims` dimensions trained on `dataset`.
GpSnapshot trainedSnapshotOf(const Dataset& dataset, int latentDims) {
  GpSnapshot snapshot = snapshotOf(dataset, latentDims);
  motionlab::GpTrainingOptions options;
  options.kind = motionlab::LatentModelKind::BayesianGplvm;
  options.latentDim = latentDims;
  options.inducing = 10;
  options.iterations = 15;
  auto model = std::make_shared<motionlab::GpLatentModel>(
      snapshot.data->rows, snapshot.data->ranges, snapshot.data->times, options);
  model->fit();
  snapshot.model = model;
  snapshot.means = model->latentMeans();
  snapshot.variances = model->latentVariances();
  return snapshot;
}

int colourDistance(const QColor& a, const QColor& b) {
  return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
         std::abs(a.blue() - b.blue());
}

// The mean colour of the 3 x 3 pixels at a frame's disc.
QColor discColour(LatentView& view, int sequence, int frame) {
  const QImage image = view.grabFramebuffer().convertToFormat(QImage::Format_ARGB32);
  const qreal ratio = view.devicePixelRatioF();
  const QPointF p = view.displayPosition(sequence, frame);
  const QPoint c(qRound(p.x() * ratio), qRound(p.y() * ratio));
  int r = 0, g = 0, b = 0, n = 0;
  for (int y = c.y() - 1; y <= c.y() + 1; ++y)
    for (int x = c.x() - 1; x <= c.x() + 1; ++x)
      if (image.rect().contains(x, y)) {
        r += qRed(image.pixel(x, y));
        g += qGreen(image.pixel(x, y));
        b += qBlue(image.pixel(x, y));
        ++n;
      }
  return n > 0 ? QColor(r / n, g / n, b / n) : QColor();
}

QString describe(const QColor& c) {
  return QStringLiteral("(%1, %2, %3)").arg(c.red()).arg(c.green()).arg(c.blue());
}

// (sequence, frame) of latent row r.
std::pair<int, int> frameOfRow(const motionlab::TrainingData& data, int row) {
  for (std::size_t t = 0; t < data.ranges.size(); ++t)
    if (row >= data.ranges[t].start && row < data.ranges[t].end)
      return {static_cast<int>(t), row - data.ranges[t].start};
  return {-1, -1};
}

}  // namespace

class TestLatentColouring : public QObject {
  Q_OBJECT

 private slots:
  void channelColouringFollowsTheValues();
  void speedOfDataWithoutARoot();
  void gaitPhaseAndSupportOfARealWalk();
  void predictiveVarianceOfATrainedModel();
  void confidenceSliceOfATrainedModel();
  void secondPanelShowsItsOwnModelAndDimensions();
  void windowSplitsTheLatentView();
  void secondViewPicksAndMarksFrames();
  void previousRunNamesItsDataSet();
};

void TestLatentColouring::channelColouringFollowsTheValues() {
  const auto dataset = threeChannels();
  LatentPanel panel;
  panel.resize(520, 460);
  panel.setDatasetLookup([dataset](const motionlab::TrainingData&) { return dataset; });
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  const GpSnapshot snapshot = snapshotOf(*dataset);
  panel.showSnapshot(snapshot);
  auto* box = panel.findChild<QComboBox*>("colouringCombo");
  QVERIFY(box);
  QCOMPARE(box->itemText(static_cast<int>(LatentPanel::ColourBy::Channel)), QString("channel"));
  // Every choice explains itself.
  for (int i = 0; i < box->count(); ++i)
    QVERIFY2(!box->itemData(i, Qt::ToolTipRole).toString().isEmpty(), qPrintable(box->itemText(i)));
  auto* channels = panel.findChild<QComboBox*>("latentChannelCombo");
  QVERIFY(channels);
  QVERIFY(channels->isHidden());
  panel.setColourBy(LatentPanel::ColourBy::Channel);
  QVERIFY(channels->isVisible());
  QCOMPARE(channels->count(), 3);
  panel.setColourChannel(1);  // b.tx: 9.0 at frame 12 of seq1, 0.0 at frame 0 of both
  QCOMPARE(panel.view()->colouring(), LatentView::Colouring::ByValue);
  const ColourBar* bar = panel.colourBar();
  QVERIFY(bar->isVisible());
  QCOMPARE(bar->name(), QString("b.tx"));
  QCOMPARE(bar->unit(), QString("length"));
  QCOMPARE(bar->title(), QString("b.tx (length)"));
  // The bar's range is the data's range over the model's frames.
  double low = 1e300, high = -1e300;
  for (const auto& sequence : dataset->sequences) {
    low = std::min(low, sequence.frames.col(1).minCoeff());
    high = std::max(high, sequence.frames.col(1).maxCoeff());
  }
  QCOMPARE(bar->low(), low);
  QCOMPARE(bar->high(), high);
  QCOMPARE(static_cast<int>(panel.quantity().values.size()), 60);
  // The largest value gets the ramp's top colour, the smallest its bottom one.
  QCOMPARE(panel.view()->pointColour(1, 12), LatentView::timeColour(1.0));
  QCOMPARE(panel.view()->pointColour(0, 0), LatentView::timeColour(0.0));
  QCOMPARE(bar->colourAt(high), LatentView::timeColour(1.0));
  // ... and on screen: the peak's disc is yellow, frame 0's dark purple.
  // (Shaded discs: near the ramp's end colour, far from its other end.)
  const QColor top = LatentView::timeColour(1.0), bottom = LatentView::timeColour(0.0);
  QTRY_VERIFY2(colourDistance(discColour(*panel.view(), 1, 12), top) < 120 &&
                   colourDistance(discColour(*panel.view(), 1, 12), bottom) > 300,
               qPrintable(describe(discColour(*panel.view(), 1, 12))));
  QVERIFY2(colourDistance(discColour(*panel.view(), 0, 0), bottom) < 120 &&
               colourDistance(discColour(*panel.view(), 0, 0), top) > 300,
           qPrintable(describe(discColour(*panel.view(), 0, 0))));
  // Another channel: its own range and name; a new snapshot of the same data keeps it.
  panel.setColourChannel(0);
  QCOMPARE(bar->name(), QString("a.rx"));
  QCOMPARE(bar->unit(), QString("degrees"));
  panel.showSnapshot(snapshot);
  QCOMPARE(bar->name(), QString("a.rx"));
  QVERIFY(bar->high() <= 1.0 && bar->low() >= -1.0 && bar->high() > 0.99);
  // Back to sequences: no bar, the legend again.
  panel.setColourBy(LatentPanel::ColourBy::Sequence);
  QVERIFY(!bar->isVisible());
  QVERIFY(panel.findChild<QLabel*>("latentLegend")->isVisible());
  QCOMPARE(panel.view()->colouring(), LatentView::Colouring::BySequence);
}

void TestLatentColouring::speedOfDataWithoutARoot() {
  const auto dataset = threeChannels();
  LatentPanel panel;
  panel.setDatasetLookup([dataset](const motionlab::TrainingData&) { return dataset; });
  panel.showSnapshot(snapshotOf(*dataset));
  panel.setColourBy(LatentPanel::ColourBy::Speed);
  const motionlab::PointQuantity& q = panel.quantity();
  QVERIFY2(q.available(), qPrintable(q.problem));
  QCOMPARE(q.name, QString("frame-to-frame speed"));
  QCOMPARE(q.unit, QString("data units/s"));
  const Eigen::VectorXd expected = motionlab::frameSpeed(dataset->sequences[1].frames, 30.0);
  Eigen::Index peak = 0;
  expected.maxCoeff(&peak);
  QCOMPARE(q.values(30 + 12), expected(12));
  QCOMPARE(panel.colourBar()->high(), q.values.maxCoeff());
  QCOMPARE(panel.view()->pointColour(1, static_cast<int>(peak)), LatentView::timeColour(1.0));
  // Gait phase needs a skeleton: the legend says so and the points are grey.
  panel.setColourBy(LatentPanel::ColourBy::GaitPhase);
  QVERIFY(!panel.quantity().available());
  QCOMPARE(panel.view()->pointColour(0, 3), LatentView::noValueColour());
  const QString legend = panel.findChild<QLabel*>("latentLegend")->text();
  QVERIFY2(legend.contains("three has no skeleton"), qPrintable(legend));
  // Without an open data set, nothing to colour by.
  LatentPanel alone;
  alone.showSnapshot(snapshotOf(*dataset));
  alone.setColourBy(LatentPanel::ColourBy::Channel);
  QVERIFY2(alone.quantity().problem.contains("not open"), qPrintable(alone.quantity().problem));
}

void TestLatentColouring::gaitPhaseAndSupportOfARealWalk() {
  auto walk = std::make_shared<Dataset>();
  const std::string folder = std::string(MOTIONLAB_SOURCE_DATA_DIR) + "/cmu35/";
  const motionlab::AsfSkeleton skeleton = motionlab::readAsf(folder + "35.asf");
  motionlab::Sequence sequence;
  sequence.name = "35_01";
  sequence.frames = motionlab::readAmc(folder + "35_01.amc", skeleton).frames;
  walk->name = "walk";
  walk->frameRate = 120.0;
  walk->channelNames = skeleton.channelNames();
  walk->sequences.push_back(sequence);
  walk->skeleton = std::make_shared<const motionlab::SkeletonVariant>(skeleton);
  LatentPanel panel;
  panel.setDatasetLookup([walk](const motionlab::TrainingData&) { return walk; });
  const GpSnapshot snapshot = snapshotOf(*walk);
  panel.showSnapshot(snapshot);
  panel.setColourBy(LatentPanel::ColourBy::GaitPhase);
  const motionlab::PointQuantity& phase = panel.quantity();
  QVERIFY2(phase.available(), qPrintable(phase.problem));
  QCOMPARE(panel.colourBar()->title(), QString("gait phase (fraction of the left stride)"));
  QCOMPARE(panel.colourBar()->low(), 0.0);  // a fraction: the whole stride, not the data's range
  QCOMPARE(panel.colourBar()->high(), 1.0);
  int defined = 0, zeros = 0;
  for (Eigen::Index r = 0; r < phase.values.size(); ++r) {
    if (!std::isfinite(phase.values(r))) continue;
    ++defined;
    QVERIFY(phase.values(r) >= 0.0 && phase.values(r) < 1.0);
    if (phase.values(r) == 0.0) ++zeros;
  }
  QVERIFY2(defined > phase.values.size() / 2, qPrintable(QString::number(defined)));
  QVERIFY(zeros >= 2);  // the left strikes
  panel.setColourBy(LatentPanel::ColourBy::Speed);
  QCOMPARE(panel.quantity().name, QString("root speed"));
  QCOMPARE(panel.quantity().unit, QString("m/s"));
  // A walk: about 1.3 m/s on average.
  const double mean = panel.quantity().values.mean();
  QVERIFY2(mean > 1.0 && mean < 1.6, qPrintable(QString::number(mean)));
  panel.setColourBy(LatentPanel::ColourBy::Support);
  QCOMPARE(panel.view()->colouring(), LatentView::Colouring::ByCategory);
  QVERIFY(panel.colourBar()->isHidden());
  const QString legend = panel.findChild<QLabel*>("latentLegend")->text();
  for (const char* name : {"left stance", "right stance", "double support", "flight"})
    QVERIFY2(legend.contains(name), qPrintable(legend));
  const auto [s, f] = frameOfRow(*snapshot.data, 0);
  const int category = panel.quantity().categories[0];
  QCOMPARE(panel.view()->pointColour(s, f), LatentView::categoryColour(category));
}

void TestLatentColouring::predictiveVarianceOfATrainedModel() {
  const auto dataset = threeChannels();
  const GpSnapshot snapshot = trainedSnapshotOf(*dataset, 2);
  const auto& model = snapshot.model;
  LatentPanel panel;
  panel.showSnapshot(snapshot);
  panel.setColourBy(LatentPanel::ColourBy::PredictiveVariance);
  const motionlab::PointQuantity& q = panel.quantity();
  QVERIFY2(q.available(), qPrintable(q.problem));
  const Eigen::VectorXd expected = motionlab::LatentDecoder(*model).variance(snapshot.means);
  QCOMPARE(q.values.size(), expected.size());
  QVERIFY((q.values - expected).cwiseAbs().maxCoeff() < 1e-12);
  QCOMPARE(panel.colourBar()->low(), expected.minCoeff());
  QCOMPARE(panel.colourBar()->high(), expected.maxCoeff());
  QCOMPARE(panel.colourBar()->name(), QString("predictive variance"));
  Eigen::Index most = 0;
  expected.maxCoeff(&most);
  const auto [s, f] = frameOfRow(*snapshot.data, static_cast<int>(most));
  QCOMPARE(panel.view()->pointColour(s, f), LatentView::timeColour(1.0));
  QVERIFY(panel.caption().startsWith("Bayesian GP-LVM Q 2 on three"));
}

// "confidence": the model's confidence slice in the 3-D view, on the shown x and y dimensions
// over the latent points' extent, at the points' centre on the third; it changes the picture
// where it lies, and goes away when unticked.
void TestLatentColouring::confidenceSliceOfATrainedModel() {
  const auto dataset = threeChannels();
  const GpSnapshot snapshot = trainedSnapshotOf(*dataset, 3);
  const auto& model = snapshot.model;
  LatentPanel panel;
  panel.resize(500, 420);
  panel.show();
  QVERIFY(QTest::qWaitForWindowExposed(&panel));
  panel.showSnapshot(snapshot);
  LatentView& view = *panel.view();
  QTest::qWait(100);
  const QImage without = view.grabFramebuffer();
  QVERIFY(!view.hasConfidenceSlice());
  auto* slice = panel.findChild<QCheckBox*>("confidenceSliceCheck");
  QVERIFY(slice);
  slice->setChecked(true);
  QTRY_VERIFY_WITH_TIMEOUT(view.hasConfidenceSlice(), 10000);
  const std::array<int, 3> dims = view.dimensions();
  const motionlab::LatentDecoder decoder(*model);
  const motionlab::GridAxis x = motionlab::latentAxis(decoder, dims[0], 120);
  const motionlab::GridAxis y = motionlab::latentAxis(decoder, dims[1], 120);
  const std::array<double, 5> extent = view.confidenceSliceExtent();
  QCOMPARE(extent[0], x.low);
  QCOMPARE(extent[1], x.high);
  QCOMPARE(extent[2], y.low);
  QCOMPARE(extent[3], y.high);
  QVERIFY(std::abs(extent[4] - snapshot.means.col(dims[2]).mean()) < 1e-12);
  QTest::qWait(100);
  const QImage with = view.grabFramebuffer();
  int changed = 0;
  for (int py = 0; py < with.height(); py += 3)
    for (int px = 0; px < with.width(); px += 3)
      changed += colourDistance(with.pixelColor(px, py), without.pixelColor(px, py)) > 30;
  QVERIFY2(changed > 200, qPrintable(QString("%1 pixels changed").arg(changed)));
  slice->setChecked(false);
  QVERIFY(!view.hasConfidenceSlice());
}

void TestLatentColouring::secondPanelShowsItsOwnModelAndDimensions() {
  const auto dataset = threeChannels();
  auto other = threeChannels();
  other->name = "other";
  other->sequences.pop_back();
  motionlab::LatentModelList models;
  LatentPanel first, second;
  second.setModelList(&models);
  auto* modelBox = second.findChild<QComboBox*>("latentModelCombo");
  QVERIFY(modelBox && modelBox->isVisibleTo(&second));
  QVERIFY(!first.findChild<QComboBox*>("latentModelCombo")->isVisibleTo(&first));
  GpSnapshot a = snapshotOf(*other, 5), b = snapshotOf(*dataset, 4);
  motionlab::GpTrainingOptions options;
  options.kind = motionlab::LatentModelKind::BayesianGplvm;
  options.latentDim = 2;  // the model only has to exist: the snapshot says Q 5
  options.inducing = 10;
  auto model = std::make_shared<motionlab::GpLatentModel>(a.data->rows, a.data->ranges,
                                                          a.data->times, options);
  a.model = model;
  b.model = std::make_shared<motionlab::GpLatentModel>(*model);  // another model object
  models.offer(a, "a.model");
  first.showSnapshot(b);
  models.offer(b);
  QCOMPARE(models.count(), 2);
  QCOMPARE(modelBox->count(), 3);  // the latest, then the two kept
  QVERIFY(modelBox->itemText(1).contains("on other"));
  QVERIFY(modelBox->itemText(1).endsWith("a.model"));
  // Following the latest model (b), live.
  QTRY_COMPARE(second.view()->pointCount(), 60);
  // Model a in the second view, b in the first: each caption says which.
  modelBox->setCurrentIndex(1);
  emit modelBox->activated(1);
  QCOMPARE(second.view()->pointCount(), 30);
  QCOMPARE(second.view()->latentDimensions(), 5);
  QVERIFY2(second.caption().contains("Q 5 on other"), qPrintable(second.caption()));
  QVERIFY2(first.caption().contains("Q 4 on three"), qPrintable(first.caption()));
  // Its own axes: dimensions 4, 5, 1 in the second view leave the first view's alone.
  const std::array<int, 3> firstDims = first.view()->dimensions();
  const char* axes[3] = {"latentAxisx", "latentAxisy", "latentAxisz"};
  const int chosen[3] = {3, 4, 0};
  for (int i = 0; i < 3; ++i) {
    auto* axis = second.findChild<QComboBox*>(axes[i]);
    axis->setCurrentIndex(chosen[i]);
    emit axis->activated(chosen[i]);
  }
  QCOMPARE(second.view()->dimensions(), (std::array<int, 3>{3, 4, 0}));
  // The caption in the view's corner: the model and data set, then the axes.
  QVERIFY2(
      second.view()->captionText().startsWith(second.caption() + "\nx: latent 4   y: latent 5"),
      qPrintable(second.view()->captionText()));
  QVERIFY2(second.fitState().startsWith("10 iterations"), qPrintable(second.fitState()));
  QCOMPARE(first.view()->dimensions(), firstDims);
  // A later live model does not move the second view off its chosen one.
  models.offer(snapshotOf(*dataset, 4));
  QTest::qWait(LatentPanel::kMinimumIntervalMs + LatentPanel::kDelayMs + 20);
  QCOMPARE(second.view()->pointCount(), 30);
}

void TestLatentColouring::windowSplitsTheLatentView() {
  QSettings().clear();  // no dock layout of an earlier run
  motionlab::MainWindow window;
  window.setInteractive(false);
  window.resize(1280, 800);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  auto* split = window.findChild<QAction*>("splitLatentViewAction");
  QVERIFY(split);
  QVERIFY(split->isCheckable());
  QVERIFY(window.secondLatentPanel());
  QVERIFY(!window.secondLatentPanel()->isVisible());
  split->trigger();
  QTRY_VERIFY(window.secondLatentPanel()->isVisible());
  // Beside the first one, in the same dock, without widening the window.
  QTRY_COMPARE(window.width(), 1280);
  // Side by side: the second view right of the first, at the same height.
  const QRect firstRect(window.latentPanel()->mapTo(&window, QPoint(0, 0)),
                        window.latentPanel()->size());
  const QRect secondRect(window.secondLatentPanel()->mapTo(&window, QPoint(0, 0)),
                         window.secondLatentPanel()->size());
  QVERIFY2(secondRect.left() >= firstRect.right(),
           qPrintable(QString("%1 vs %2").arg(secondRect.left()).arg(firstRect.right())));
  QVERIFY(std::abs(secondRect.top() - firstRect.top()) < 10);
  QVERIFY(window.secondLatentPanel()->findChild<QComboBox*>("latentModelCombo")->isVisible());
  split->trigger();
  QTRY_VERIFY(!window.secondLatentPanel()->isVisible());
}

// The second view's own model: a click on one of its points shows that frame (sequence and
// playback position), and the frame shown is marked in it.
void TestLatentColouring::secondViewPicksAndMarksFrames() {
  QSettings().clear();
  motionlab::MainWindow window;
  window.setInteractive(false);
  window.resize(1280, 800);
  window.show();
  QVERIFY(QTest::qWaitForWindowExposed(&window));
  QSignalSpy loaded(&window, &motionlab::MainWindow::datasetLoadFinished);
  window.openDatasetInBackground(QStringLiteral("cmu35"));
  QVERIFY(loaded.wait(20000));
  QVERIFY(loaded.first().at(0).toBool());
  const int datasetIndex = window.datasetIndexNamed(QStringLiteral("cmu35"));
  QVERIFY(datasetIndex >= 0);
  // A model of the same data, offered to the second view only (the first follows gp_).
  const Dataset cmu = motionlab::openDataset("cmu35", "");
  const GpSnapshot snapshot = snapshotOf(cmu, 3);
  window.findChild<QAction*>("splitLatentViewAction")->trigger();
  LatentPanel& second = *window.secondLatentPanel();
  QTRY_VERIFY(second.isVisible());
  window.latentModels()->offer(snapshot);
  QTRY_COMPARE(second.view()->pointCount(), snapshot.data->ranges.back().end);

  const int trainingSequence = 4;
  const int sequence = snapshot.data->datasetSequence[trainingSequence];
  emit second.view()->pointPicked(trainingSequence, 17);
  QCOMPARE(window.currentDatasetIndex(), datasetIndex);
  QCOMPARE(window.currentSequenceIndex(), sequence);
  QCOMPARE(window.playback()->currentFrame(), motionlab::rawFrameOfRow(*snapshot.data, 17));
  QCOMPARE(second.view()->selectedSequence(), trainingSequence);
  QCOMPARE(second.view()->selectedFrame(), 17);
  // Stepping the playback moves the mark with it.
  window.selectFrame(datasetIndex, sequence, motionlab::rawFrameOfRow(*snapshot.data, 30));
  QCOMPARE(second.view()->selectedSequence(), trainingSequence);
  QCOMPARE(second.view()->selectedFrame(), 30);
}

void TestLatentColouring::previousRunNamesItsDataSet() {
  auto data = threeChannels();
  data->name = "synthetic walks";
  motionlab::TrainingDashboard dashboard;
  dashboard.setDataset(data);
  QSignalSpy finished(&dashboard, &motionlab::TrainingDashboard::trainingFinished);
  motionlab::TrainingSettings s;
  s.family = motionlab::ModelFamily::Crbm;
  s.order = 2;
  s.hidden = 8;
  s.epochs = 2;
  s.batchSize = 20;
  s.aisEveryEpochs = 0;
  dashboard.setSettings(s);
  dashboard.start();
  QVERIFY(finished.wait(15000));
  finished.clear();
  dashboard.start();
  QVERIFY(dashboard.previousRunLabel().endsWith("on synthetic walks"));
  QVERIFY(finished.wait(15000));
}

int main(int argc, char* argv[]) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
  QCoreApplication::setApplicationName(QStringLiteral("LatentColouring"));
  TestLatentColouring test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_latent_colouring.moc"
