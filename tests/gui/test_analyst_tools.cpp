// The window's analysts' tools (xvfb): File > Close Data Set and the browser's context menu
// (the item and every link to it go, an unsaved model trained on it asks first, a training
// run on it refuses; the benchmark opened twice is one data set); File > Export Figure (the
// SVG parses and holds the plot's axis labels, a 3x PNG has 3x the pixels, a 3-D view
// rendered at 3x its size shows the same scene); Analysis > Taylor reconstruction (the panel's
// SC and RA equal the core's on the same model or Table 1 row, it runs in the background and
// cancels, and its skeletons part where the frames were filled in).
#include <qcustomplot.h>
#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QMenu>
#include <QSettings>
#include <QSignalSpy>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QTimer>
#include <QTreeWidget>
#include <QXmlStreamReader>
#include <QtTest>

#include <cmath>
#include <memory>

#include "app/gui/main_window.h"
#include "app/gui/reactions/analysis_reactions.h"
#include "app/gui/reactions/file_reactions.h"
#include "core/experiments/cmu35_experiment.h"
#include "core/gp/gp_latent_model.h"
#include "core/rbm/crbm.h"
#include "widgets/channel_plot.h"
#include "widgets/figure_export.h"
#include "widgets/playback_controls.h"
#include "widgets/skeleton_view.h"
#include "widgets/taylor_panel.h"
#include "widgets/taylor_reconstruction.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

using motionlab::MainWindow;
using motionlab::ModelFamily;
using motionlab::TrainingDashboard;
using motionlab::TrainingSettings;

namespace {

bool showWindow(MainWindow& window) {
  window.setInteractive(false);
  window.resize(1280, 900);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return false;
  QApplication::setActiveWindow(&window);
  return true;
}

bool openData(MainWindow& window, const QString& nameOrPath) {
  QSignalSpy loaded(&window, &MainWindow::datasetLoadFinished);
  window.openDatasetInBackground(nameOrPath);
  return loaded.wait(20000) && loaded.first().at(0).toBool();
}

bool train(MainWindow& window, const TrainingSettings& settings) {
  QSignalSpy finished(window.dashboard(), &TrainingDashboard::trainingFinished);
  window.dashboard()->setSettings(settings);
  window.dashboard()->start();
  return finished.wait(60000) && finished.first().at(1).toString().isEmpty();
}

TrainingSettings tinyGp() {
  TrainingSettings s;
  s.family = ModelFamily::BayesianGplvm;
  s.maxSequences = 2;
  s.latentDim = 2;
  s.inducing = 10;
  s.iterations = 4;
  s.snapshotEvery = 1;
  return s;
}

TrainingSettings tinyCrbm() {
  TrainingSettings s;
  s.family = ModelFamily::Crbm;
  s.maxSequences = 3;
  s.hidden = 20;
  s.epochs = 2;
  s.aisEveryEpochs = 0;
  return s;
}

QAction* actionNamed(MainWindow& window, const char* name) {
  return window.findChild<QAction*>(QString::fromLatin1(name));
}

// The share of pixels that differ clearly from the image's corner (the background).
double sceneShare(const QImage& image) {
  const QColor background = image.pixelColor(1, 1);
  qint64 differ = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (std::abs(c.red() - background.red()) + std::abs(c.green() - background.green()) +
              std::abs(c.blue() - background.blue()) >
          60)
        ++differ;
    }
  return static_cast<double>(differ) / (static_cast<double>(image.width()) * image.height());
}

// Where the skeleton is (its bones and joints: strongly coloured, unlike the grey background
// and grid), as a share of the image: x, y, width, height in 0..1; empty when none is seen.
QRectF skeletonBox(const QImage& image, double* share) {
  int left = image.width(), right = -1, topRow = image.height(), bottom = -1;
  qint64 count = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      if (std::abs(c.blue() - c.red()) <= 70) continue;
      ++count;
      left = std::min(left, x);
      right = std::max(right, x);
      topRow = std::min(topRow, y);
      bottom = std::max(bottom, y);
    }
  *share = static_cast<double>(count) / (static_cast<double>(image.width()) * image.height());
  if (right < 0) return {};
  return QRectF(static_cast<double>(left) / image.width(),
                static_cast<double>(topRow) / image.height(),
                static_cast<double>(right - left + 1) / image.width(),
                static_cast<double>(bottom - topRow + 1) / image.height());
}

bool closeBoxes(const QRectF& a, const QRectF& b, double tolerance) {
  return std::abs(a.x() - b.x()) < tolerance && std::abs(a.y() - b.y()) < tolerance &&
         std::abs(a.width() - b.width()) < tolerance &&
         std::abs(a.height() - b.height()) < tolerance;
}

// Every piece of text in an SVG file, and whether it parsed as XML.
QString svgText(const QString& path, bool* wellFormed) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  QXmlStreamReader xml(&file);
  QString text;
  bool rootIsSvg = false;
  while (!xml.atEnd()) {
    xml.readNext();
    if (xml.isStartElement() && !rootIsSvg && xml.name() == QStringLiteral("svg")) rootIsSvg = true;
    if (xml.isCharacters()) text += xml.text().toString() + QLatin1Char('\n');
  }
  *wellFormed = !xml.hasError() && rootIsSvg;
  return text;
}

bool runPanel(motionlab::TaylorPanel& panel, int timeoutMs = 60000) {
  QSignalSpy finished(&panel, &motionlab::TaylorPanel::finished);
  if (!panel.start()) return false;
  return finished.wait(timeoutMs) && finished.first().at(0).toBool();
}

}  // namespace

class TestAnalystTools : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
    QCoreApplication::setApplicationName(QStringLiteral("AnalystTools"));
    QSettings().clear();
    QVERIFY2(motionlab::VtkViewWidget::isOpenGLAvailable(), "needs xvfb with GLX");
  }

  void closeDatasetRemovesItAndItsLinks() {
    MainWindow window;
    QVERIFY(showWindow(window));
    auto* tree = window.findChild<QTreeWidget*>();
    QAction* close = actionNamed(window, "closeDatasetAction");
    QVERIFY(close);
    QVERIFY(!close->isEnabled());  // nothing open yet
    QVERIFY(openData(window, QStringLiteral("cmu35")));
    QVERIFY(close->isEnabled());
    // The benchmark a second time (File > Open CMU-35 benchmark) shows the open one.
    for (QAction* action : window.findChildren<QAction*>())
      if (action->text().contains(QStringLiteral("CMU-35"))) action->trigger();
    QTest::qWait(200);
    QCOMPARE(tree->topLevelItemCount(), 1);

    // A model trained on cmu35, its reconstruction over 35_01.
    QVERIFY(train(window, tinyGp()));
    QVERIFY(window.hasUnsavedModel());
    window.selectFrame(0, 0, 5);
    const int gpChoice =
        window.playback()->overlayBox()->findText(QStringLiteral("GP reconstruction"));
    QVERIFY(gpChoice > 0);
    window.playback()->overlayBox()->setCurrentIndex(gpChoice);
    QTRY_VERIFY_WITH_TIMEOUT(!window.skeletonView()->overlaySegments().empty(), 20000);

    const QString bvh = QStringLiteral(MOTIONLAB_TEST_DATA_DIR "/bvh/three_joints.bvh");
    QVERIFY(openData(window, bvh));
    QCOMPARE(tree->topLevelItemCount(), 2);
    window.selectFrame(0, 0, 5);  // 35_01 again, the BVH open behind it

    // Unsaved model trained on cmu35: asks; Cancel keeps everything.
    QStringList asked;
    MainWindow::UnsavedAnswer answer = MainWindow::UnsavedAnswer::Cancel;
    window.setUnsavedPrompt([&](const QString& question) {
      asked << question;
      return answer;
    });
    QVERIFY(!window.closeDataset(0));
    QCOMPARE(asked.size(), 1);
    QVERIFY(asked.front().contains(QStringLiteral("cmu35")));
    QCOMPARE(tree->topLevelItemCount(), 2);
    QCOMPARE(window.datasetIndexNamed(QStringLiteral("cmu35")), 0);

    // Discard: the item goes, the BVH data set moves to index 0 (its items renumbered), the
    // model stays but no longer shows on anything (it was linked to index 0, now the BVH's).
    answer = MainWindow::UnsavedAnswer::Discard;
    QSignalSpy closed(&window, &MainWindow::datasetClosed);
    QVERIFY(window.closeDataset(0));
    QCOMPARE(asked.size(), 2);
    QCOMPARE(closed.size(), 1);
    QCOMPARE(closed.first().at(0).toString(), QStringLiteral("cmu35"));
    QCOMPARE(tree->topLevelItemCount(), 1);
    QCOMPARE(window.datasetCount(), 1);
    QCOMPARE(window.datasetIndexNamed(QStringLiteral("cmu35")), -1);
    QTreeWidgetItem* top = tree->topLevelItem(0);
    QCOMPARE(window.datasetIndexNamed(top->text(0)), 0);
    QCOMPARE(top->data(0, Qt::UserRole).toInt(), 0);
    for (int s = 0; s < top->childCount(); ++s)
      QCOMPARE(top->child(s)->data(0, Qt::UserRole).toInt(), 0);
    QCOMPARE(window.currentDatasetIndex(), 0);
    QCOMPARE(window.trainingDatasetIndex(), 0);
    QVERIFY(window.latestGpModel().model != nullptr);  // the model itself is kept
    QTest::qWait(300);  // an overlay decoding under way would land now
    QVERIFY(window.skeletonView()->overlaySegments().empty());
    QVERIFY(window.exportableMotion().contains(top->child(0)->text(0)));

    // The benchmark opened again is a new data set: the model is not linked to it.
    QVERIFY(openData(window, QStringLiteral("cmu35")));
    QCOMPARE(tree->topLevelItemCount(), 2);
    QCOMPARE(window.datasetIndexNamed(QStringLiteral("cmu35")), 1);
    window.selectFrame(1, 0, 5);
    QTest::qWait(300);
    QVERIFY(window.skeletonView()->overlaySegments().empty());

    // A training run on a data set refuses to close it.
    TrainingSettings longer = tinyGp();
    longer.iterations = 400;
    QSignalSpy finished(window.dashboard(), &TrainingDashboard::trainingFinished);
    window.dashboard()->setSettings(longer);
    window.dashboard()->start();
    QVERIFY(window.dashboard()->isRunning());
    QVERIFY(!window.closeDataset(1));
    QVERIFY(window.lastError().contains(QStringLiteral("training")));
    QCOMPARE(window.datasetCount(), 2);
    window.dashboard()->cancel();
    QVERIFY(finished.wait(30000));

    // The browser's context menu closes the BVH data set (no model trained on it: no prompt).
    asked.clear();
    std::unique_ptr<QMenu> menu = window.datasetContextMenu(0);
    QVERIFY(menu);
    auto* entry = menu->findChild<QAction*>(QStringLiteral("closeDatasetMenuAction"));
    QVERIFY(entry);
    entry->trigger();
    QCOMPARE(asked.size(), 0);
    QCOMPARE(window.datasetCount(), 1);
    QCOMPARE(window.datasetIndexNamed(QStringLiteral("cmu35")), 0);
    QCOMPARE(tree->topLevelItem(0)->data(0, Qt::UserRole).toInt(), 0);

    // File > Close Data Set closes the last one; the views empty and the action disables.
    answer = MainWindow::UnsavedAnswer::Discard;
    close->trigger();
    QCOMPARE(window.datasetCount(), 0);
    QCOMPARE(tree->topLevelItemCount(), 0);
    QVERIFY(!close->isEnabled());
    QVERIFY(window.skeletonView()->segments().empty());
    QVERIFY(!window.playback()->isEnabled());
    QCOMPARE(window.exportableMotion(), QString());
    window.setUnsavedPrompt({});  // it refers to this function's variables
  }

  void figuresExport() {
    QTemporaryDir dir;
    MainWindow window;
    QVERIFY(showWindow(window));
    QVERIFY(openData(window, QStringLiteral("cmu35")));
    QVERIFY(train(window, tinyGp()));
    QCustomPlot* channels = window.channelPlot()->plot();

    // SVG: well-formed, rendered by Qt's SVG module, the axis labels as text.
    const QString svg = dir.filePath(QStringLiteral("channels.svg"));
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::ChannelPlot, svg);
    bool wellFormed = false;
    const QString text = svgText(svg, &wellFormed);
    QVERIFY(wellFormed);
    QVERIFY(QSvgRenderer(svg).isValid());
    QVERIFY2(text.contains(channels->xAxis->label()) && text.contains(QStringLiteral("time (s)")),
             qPrintable(text.left(300)));

    // The training plots in one SVG, each plot's labels in it.
    const QString trainingSvg = dir.filePath(QStringLiteral("training.svg"));
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::TrainingPlots, trainingSvg);
    const QString trainingText = svgText(trainingSvg, &wellFormed);
    QVERIFY(wellFormed);
    const auto plots = window.dashboard()->findChildren<QCustomPlot*>();
    QVERIFY(plots.size() >= 2);
    for (QCustomPlot* plot : plots)
      if (plot->isVisibleTo(&window))
        QVERIFY2(trainingText.contains(plot->yAxis->label()), qPrintable(plot->yAxis->label()));

    // PNG at 1x and 3x: 3x the pixels each way, and the same picture (as much drawn on it).
    const QString png1 = dir.filePath(QStringLiteral("channels1.png"));
    const QString png3 = dir.filePath(QStringLiteral("channels3.png"));
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::ChannelPlot, png1, 1.0);
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::ChannelPlot, png3, 3.0);
    const QSize logical = motionlab::plotFigureSize({channels});
    const QImage one(png1), three(png3);
    QCOMPARE(one.size(), logical);
    QCOMPARE(three.size(), logical * 3);
    QVERIFY(sceneShare(one) > 0.01);
    QVERIFY(sceneShare(three) > 0.3 * sceneShare(one));

    // PDF: a PDF file; anything else: an error naming the file.
    const QString pdf = dir.filePath(QStringLiteral("channels.pdf"));
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::ChannelPlot, pdf);
    QFile pdfFile(pdf);
    QVERIFY(pdfFile.open(QIODevice::ReadOnly));
    QVERIFY(pdfFile.read(5) == "%PDF-");
    try {
      motionlab::exportWindowFigure(window, motionlab::WindowFigure::ChannelPlot,
                                    dir.filePath(QStringLiteral("channels.gif")));
      QFAIL("a .gif export was accepted");
    } catch (const std::runtime_error& error) {
      QVERIFY(QString::fromUtf8(error.what()).contains(QStringLiteral("channels.gif")));
    }
    QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("channels.gif"))));

    // The skeleton view at 3x its size.
    motionlab::SkeletonView* view = window.skeletonView();
    view->requestRender();
    QTest::qWait(200);
    const QImage screen = view->grabFramebuffer();
    const QSize pixels = motionlab::viewPixelSize(*view);
    QCOMPARE(screen.size(), pixels);

    const QImage large = motionlab::renderViewImage(*view, 3 * pixels.width());
    QCOMPARE(large.size(), pixels * 3);
    // The same scene, framed alike: the skeleton in the same place, as large, as much of it.
    double shown = 0.0, exported = 0.0;
    const QRectF onScreen = skeletonBox(screen, &shown);
    const QRectF inExport = skeletonBox(large, &exported);
    QVERIFY2(shown > 0.001 && !onScreen.isEmpty(), "no skeleton on screen");
    QVERIFY2(closeBoxes(onScreen, inExport, 0.03) && std::abs(exported - shown) < 0.3 * shown,
             qPrintable(QStringLiteral("screen %1 (%2 %3 %4 %5), export %6 (%7 %8 %9 %10)")
                            .arg(shown)
                            .arg(onScreen.x())
                            .arg(onScreen.y())
                            .arg(onScreen.width())
                            .arg(onScreen.height())
                            .arg(exported)
                            .arg(inExport.x())
                            .arg(inExport.y())
                            .arg(inExport.width())
                            .arg(inExport.height())));
    // The view on screen is as before (its render size given back).
    view->requestRender();
    QTest::qWait(200);
    const QImage again = view->grabFramebuffer();
    QCOMPARE(again.size(), pixels);
    double shownAgain = 0.0;
    QVERIFY(closeBoxes(skeletonBox(again, &shownAgain), onScreen, 0.01));

    // Through the window's export, as a file, and the latent view too.
    const QString path = dir.filePath(QStringLiteral("skeleton.png"));
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::SkeletonView, path, 1.0,
                                  3 * pixels.width());
    QCOMPARE(QImage(path).size(), pixels * 3);
    const QString latent = dir.filePath(QStringLiteral("latent.png"));
    motionlab::exportWindowFigure(window, motionlab::WindowFigure::LatentView, latent, 1.0, 640);
    QCOMPARE(QImage(latent).width(), 640);
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, motionlab::renderViewImage(*view, 100000));
    QVERIFY_THROWS_EXCEPTION(std::runtime_error,
                             motionlab::writeViewPng(*view, dir.filePath("skeleton.svg"), 640));
  }

  void taylorPanelMatchesTheCore() {
    MainWindow window;
    QVERIFY(showWindow(window));
    QVERIFY(openData(window, QStringLiteral("cmu35")));
    QVERIFY(train(window, tinyGp()));
    QAction* action = actionNamed(window, "taylorReconstructionAction");
    QVERIFY(action);
    action->trigger();
    auto* panel = window.findChild<motionlab::TaylorPanel*>(QStringLiteral("taylorPanel"));
    QVERIFY(panel && panel->isVisible());
    QCOMPARE(panel->sourceKey(), QStringLiteral("gp"));  // the window's model first

    const std::shared_ptr<const motionlab::TaylorTask> task = motionlab::loadTaylorTask();
    const motionlab::Cmu35Problem& problem = task->problem;

    // A Table 1 row: the figures `reproduce cmu35 --methods nn` prints.
    QVERIFY(panel->selectSource(QStringLiteral("table:nn")));
    panel->setBlock(QStringLiteral("leg"));
    QVERIFY(runPanel(*panel));
    const motionlab::Cmu35MethodResult nn =
        motionlab::cmu35Methods().at("nn")(problem, {}, nullptr);
    QCOMPARE(panel->outcome().score.sc, nn.leg.sc);
    QCOMPARE(panel->outcome().score.ra, nn.leg.ra);
    QVERIFY2(panel->resultText().contains(QString::number(nn.leg.sc, 'f', 4)) &&
                 panel->resultText().contains(QStringLiteral("13.5")),
             qPrintable(panel->resultText()));
    // The skeletons agree before frame 63 and part after it (the leg was filled in).
    panel->playback()->setCurrentFrame(10);
    QVERIFY(!panel->view()->overlaySegments().empty());
    QVERIFY(panel->view()->segments() == panel->view()->overlaySegments());
    panel->playback()->setCurrentFrame(90);
    QVERIFY(panel->view()->segments() != panel->view()->overlaySegments());
    // For looking at it: MOTIONLAB_SCREENSHOT_DIR=dir keeps a picture of the panel's window.
    const QString pictures = qEnvironmentVariable("MOTIONLAB_SCREENSHOT_DIR");
    if (!pictures.isEmpty()) {
      QTest::qWait(300);
      panel->window()->grab().save(QDir(pictures).filePath(QStringLiteral("taylor_panel.png")));
    }

    // The window's GP model (trained above on 2 cmu35 sequences, 59 outputs), body missing.
    const auto gp = window.latestGpModel().model;
    QVERIFY(gp && gp->outputDim() == 59);
    QVERIFY(panel->selectSource(QStringLiteral("gp")));
    panel->setBlock(QStringLiteral("body"));
    panel->setTestIterations(3);
    QVERIFY(runPanel(*panel));
    const std::vector<int> body = motionlab::cmu35MissingColumns("body");
    const motionlab::Reconstruction r =
        gp->reconstruct(motionlab::cmu35MaskedTest(problem, body), problem.test.times, 3);
    const motionlab::Cmu35BlockResult expected = motionlab::cmu35Score(problem, body, r.filled);
    QVERIFY2(
        std::abs(panel->outcome().score.sc - expected.sc) <= 1e-9 * (1.0 + expected.sc),
        qPrintable(QStringLiteral("%1 vs %2").arg(panel->outcome().score.sc).arg(expected.sc)));
    QVERIFY(std::abs(panel->outcome().score.ra - expected.ra) <= 1e-9 * (1.0 + expected.ra));

    // A CRBM trained in the window, the same way.
    QVERIFY(train(window, tinyCrbm()));
    const auto crbm = window.latestCrbm().model;
    QVERIFY(crbm);
    QVERIFY(panel->selectSource(QStringLiteral("crbm")));
    panel->setBlock(QStringLiteral("leg"));
    QVERIFY(runPanel(*panel));
    const std::vector<int> leg = motionlab::cmu35MissingColumns("leg");
    const motionlab::Cmu35BlockResult crbmExpected = motionlab::cmu35Score(
        problem, leg,
        motionlab::reconstructMissingCrbm(*crbm, motionlab::cmu35MaskedTest(problem, leg), {}));
    QCOMPARE(panel->outcome().score.sc, crbmExpected.sc);
    QCOMPARE(panel->outcome().score.ra, crbmExpected.ra);

    // A long row runs in the background (the event loop goes on) and cancels.
    QVERIFY(panel->selectSource(QStringLiteral("table:vgpds-rbf")));
    panel->setQuick(true);
    int ticks = 0;
    QTimer ticker;
    connect(&ticker, &QTimer::timeout, this, [&ticks] { ++ticks; });
    ticker.start(20);
    QSignalSpy finished(panel, &motionlab::TaylorPanel::finished);
    QVERIFY(panel->start());
    QVERIFY(panel->isRunning());
    QVERIFY(!panel->start());  // one at a time
    QTest::qWait(300);
    QVERIFY2(ticks >= 5, qPrintable(QStringLiteral("%1 timer ticks while it ran").arg(ticks)));
    panel->cancel();
    QVERIFY(finished.wait(60000));
    QCOMPARE(finished.first().at(0).toBool(), false);
    QVERIFY(!panel->isRunning());
    QVERIFY(panel->statusText().contains(QStringLiteral("Cancelled")));
    QCOMPARE(panel->outcome().score.sc, crbmExpected.sc);  // the last result stays shown
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  TestAnalystTools test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_analyst_tools.moc"
