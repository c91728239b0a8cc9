// Authoring in the latent space (issue 17's GUI), on a small GP-LVM of the first two CMU-35
// training walks: undo / redo gives back the exact state after a sequence of edits made with
// the mouse and the table; dragging shows the model's own prediction on the skeleton; a saved
// project reopens to the same authored motion bit for bit; a damaged project is refused with
// the file named and changes nothing; autosave writes a recovery file that is offered and
// restores the work. Runs under xvfb (the window holds GL views); XDG_DATA_HOME is a
// temporary folder, so the recovery file never touches the user's.
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QMenuBar>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "app/gui/authoring/authoring_controller.h"
#include "app/gui/authoring/authoring_panel.h"
#include "app/gui/authoring/blend_box.h"
#include "app/gui/authoring/project_reactions.h"
#include "app/gui/authoring/sequence_path_box.h"
#include "app/gui/authoring/transition_box.h"
#include "app/gui/main_window.h"
#include "core/authoring/latent_decoder.h"
#include "core/authoring/latent_ik.h"
#include "core/authoring/latent_path.h"
#include "core/gp/gp_latent_model.h"
#include "io/bvh.h"
#include "io/datasets.h"
#include "io/gp_model_file.h"
#include "io/parse_error.h"
#include "io/project_file.h"
#include "widgets/latent_editor.h"
#include "widgets/skeleton_view.h"
#include "widgets/training_data.h"
#include "widgets/vtk_view_widget.h"

using namespace motionlab;

namespace {

// Mouse events sent straight to the widget (QTest::mouseMove does not carry a held button to
// a widget without mouse tracking).
void mouse(QWidget* widget, QEvent::Type type, const QPointF& at, Qt::MouseButton button,
           Qt::MouseButtons held) {
  QMouseEvent event(type, at, widget->mapToGlobal(at), button, held, Qt::NoModifier);
  QCoreApplication::sendEvent(widget, &event);
}
void drag(QWidget* widget, const QPointF& from, const QPointF& to, int steps = 5) {
  mouse(widget, QEvent::MouseButtonPress, from, Qt::LeftButton, Qt::LeftButton);
  for (int i = 1; i <= steps; ++i)
    mouse(widget, QEvent::MouseMove, from + (to - from) * (double(i) / steps), Qt::NoButton,
          Qt::LeftButton);
  mouse(widget, QEvent::MouseButtonRelease, to, Qt::LeftButton, Qt::NoButton);
}
void click(QWidget* widget, const QPointF& at, Qt::MouseButton button = Qt::LeftButton) {
  mouse(widget, QEvent::MouseButtonPress, at, button, button);
  mouse(widget, QEvent::MouseButtonRelease, at, button, Qt::NoButton);
}

// Every paint event in the application while it is installed: the widget and its area.
class PaintRecorder : public QObject {
 public:
  std::vector<std::pair<QWidget*, QRect>> painted;
  bool eventFilter(QObject* object, QEvent* event) override {
    if (event->type() == QEvent::Paint)
      if (auto* widget = qobject_cast<QWidget*>(object))
        painted.emplace_back(widget, static_cast<QPaintEvent*>(event)->rect());
    return false;
  }
};

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// A widget position inside the editor's plot, as fractions of its size.
QPointF at(const LatentEditor* editor, double fx, double fy) {
  return {editor->width() * fx, editor->height() * fy};
}

}  // namespace

class AuthoringTest : public QObject {
  Q_OBJECT

 private:
  QTemporaryDir folder_;
  std::shared_ptr<const Dataset> cmu35_;
  GpSnapshot snapshot_;
  QString modelPath_;

  bool bindPanel(AuthoringPanel& panel) {
    QSignalSpy ready(&panel, &AuthoringPanel::modelReady);
    panel.setModel(snapshot_, cmu35_, modelPath_);
    if (!ready.wait(20000) || !ready.takeFirst().at(0).toBool()) return false;
    QSignalSpy background(&panel, &AuthoringPanel::backgroundUpdated);
    return panel.backgroundReady() || background.wait(20000);
  }

  // A window with CMU-35 open and the test model opened from its file, bound for authoring.
  bool openWindow(MainWindow& window) {
    window.setInteractive(false);
    window.resize(1366, 768);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window)) return false;
    QSignalSpy data(&window, &MainWindow::datasetLoadFinished);
    window.openDatasetInBackground(QStringLiteral("cmu35"));
    if (!data.wait(30000)) return false;
    AuthoringPanel* panel = window.authoring()->panel();
    window.authoring()->dockWidget()->raise();  // the editor at its real size
    QSignalSpy ready(panel, &AuthoringPanel::modelReady);
    window.openModelInBackground(modelPath_);
    if (!ready.wait(30000) || !ready.takeFirst().at(0).toBool()) return false;
    QSignalSpy background(panel, &AuthoringPanel::backgroundUpdated);
    return panel->backgroundReady() || background.wait(20000);
  }

  // Two control points placed with the mouse in Path mode, the first one dragged.
  static void drawPath(AuthoringPanel& panel) {
    LatentEditor* editor = panel.editor();
    panel.findChild<QComboBox*>(QStringLiteral("authoringMode"))->setCurrentIndex(1);
    click(editor, at(editor, 0.3, 0.4));
    click(editor, at(editor, 0.7, 0.6));
    drag(editor,
         editor->toWidget(QPointF(panel.state().controls[0].point(panel.dimX()),
                                  panel.state().controls[0].point(panel.dimY()))),
         at(editor, 0.35, 0.3));
  }

 private slots:
  void initTestCase() {
    QVERIFY(folder_.isValid());
    cmu35_ = std::make_shared<const Dataset>(openDataset("cmu35"));
    auto data = std::make_shared<TrainingData>(prepareTrainingData(*cmu35_, 2));
    GpTrainingOptions options;
    options.kind = LatentModelKind::BayesianGplvm;
    options.latentDim = 3;
    options.inducing = 15;
    options.iterations = 30;
    options.fixedBetaIterations = 10;
    auto model = std::make_shared<GpLatentModel>(data->rows, data->ranges, data->times, options);
    model->fit();
    modelPath_ = folder_.filePath(QStringLiteral("small.model"));
    saveGpModelFile(modelPath_.toStdString(), *model, "cmu35, 2 sequences");
    snapshot_.final = true;
    snapshot_.means = model->latentMeans();
    snapshot_.variances = model->latentVariances();
    snapshot_.ardWeights = model->ardWeights();
    snapshot_.model = model;
    snapshot_.data = data;
  }

  void undoRedoRestoresTheExactStateAfterEachEdit() {
    AuthoringPanel panel;
    panel.resize(900, 380);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QVERIFY(bindPanel(panel));
    QUndoStack* undo = panel.undoStack();
    LatentEditor* editor = panel.editor();
    std::vector<AuthoringState> states{panel.state()};
    std::vector<QString> names;
    auto record = [&](const QString& name) {
      states.push_back(panel.state());
      names.push_back(name);
      QCOMPARE(undo->count(), static_cast<int>(names.size()));
      QCOMPARE(undo->undoText(), name);
    };
    drag(editor, at(editor, 0.5, 0.5), at(editor, 0.6, 0.45));
    record(QStringLiteral("Move Latent Point"));
    // The path, with the mouse in Path mode: two clicks add control points, a drag moves one.
    panel.findChild<QComboBox*>(QStringLiteral("authoringMode"))->setCurrentIndex(1);
    click(editor, at(editor, 0.3, 0.4));
    record(QStringLiteral("Add Control Point"));
    click(editor, at(editor, 0.7, 0.6));
    record(QStringLiteral("Add Control Point"));
    QCOMPARE(panel.state().controls.size(), std::size_t(2));
    QCOMPARE(panel.state().controls[1].time, 1.0);
    const Eigen::RowVectorXd first = panel.state().controls[0].point;
    drag(editor, editor->toWidget(QPointF(first(panel.dimX()), first(panel.dimY()))),
         at(editor, 0.35, 0.3));
    record(QStringLiteral("Move Control Point"));
    QVERIFY(panel.state().controls[0].point != first);
    // A time edited in the table; an invalid one is refused and changes nothing.
    auto* table = panel.findChild<QTableWidget*>(QStringLiteral("controlPointTable"));
    table->item(1, 0)->setText(QStringLiteral("2.5"));
    record(QStringLiteral("Change Time"));
    QCOMPARE(panel.state().controls[1].time, 2.5);
    table->item(1, 0)->setText(QStringLiteral("-1"));
    QCOMPARE(undo->count(), 5);
    QVERIFY(panel.state() == states.back());
    QCOMPARE(table->item(1, 0)->text(), QStringLiteral("2.5"));
    panel.findChild<QComboBox*>(QStringLiteral("interpolationCombo"))->setCurrentIndex(1);
    record(QStringLiteral("Change Interpolation"));
    click(editor,
          editor->toWidget(QPointF(panel.state().controls[1].point(panel.dimX()),
                                   panel.state().controls[1].point(panel.dimY()))),
          Qt::RightButton);
    record(QStringLiteral("Remove Control Point"));
    QCOMPARE(panel.state().controls.size(), std::size_t(1));

    // All the way back, and forward again: each state exactly as it was.
    for (int k = static_cast<int>(states.size()) - 2; k >= 0; --k) {
      undo->undo();
      QVERIFY2(panel.state() == states[static_cast<std::size_t>(k)],
               qPrintable(QString::number(k)));
    }
    QVERIFY(!undo->canUndo());
    for (std::size_t k = 1; k < states.size(); ++k) {
      undo->redo();
      QVERIFY2(panel.state() == states[k], qPrintable(QString::number(k)));
    }
  }

  void pinningAJointMovesThePointByLatentIk() {
    AuthoringPanel panel;
    panel.resize(900, 380);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    QVERIFY(bindPanel(panel));
    const std::shared_ptr<const AuthoringModel> model = panel.model();
    QVERIFY(model->canPin());
    QCOMPARE(static_cast<int>(model->effectors().size()), 4);  // both feet, both hands
    // The left foot where it is in training frame 40; the edit starts from frame 0.
    const Eigen::RowVectorXd start = panel.state().point;
    const Eigen::Vector3d target =
        model->jointPosition("lfoot", model->decoder().trainingLatents().row(40));
    const double cm = model->centimetresPerUnit();
    QVERIFY2((model->jointPosition("lfoot", start) - target).norm() * cm > 3.0,
             "the start already has the foot there");
    QSignalSpy solved(&panel, &AuthoringPanel::ikFinished);
    panel.pin("lfoot", target);
    QVERIFY(solved.wait(20000));
    QVERIFY2(solved.first().at(0).toBool(), qPrintable(solved.first().at(1).toString()));
    QCOMPARE(panel.undoStack()->undoText(), QStringLiteral("Pin left foot"));
    QCOMPARE(panel.state().pins.size(), std::size_t(1));
    const double error = (model->jointPosition("lfoot", panel.state().point) - target).norm() * cm;
    QVERIFY2(error < 1.0, qPrintable(QStringLiteral("%1 cm from the target").arg(error)));
    panel.undoStack()->undo();
    QVERIFY(sameBits(panel.state().point, start));
    QVERIFY(panel.state().pins.empty());
  }

  void draggingShowsTheModelsPrediction() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringPanel* panel = window.authoring()->panel();
    window.authoring()->dockWidget()->raise();
    QTest::qWait(50);
    LatentEditor* editor = panel->editor();
    QSignalSpy preview(panel, &AuthoringPanel::posePreview);
    const QPointF target = at(editor, 0.62, 0.41);
    drag(editor, at(editor, 0.4, 0.6), target);
    QVERIFY(preview.count() >= 6);  // press, five moves (and the release)
    const Eigen::RowVectorXd point = panel->state().point;
    const QPointF latent = editor->toLatent(target);
    QCOMPARE(point(panel->dimX()), latent.x());
    QCOMPARE(point(panel->dimY()), latent.y());
    // The model's own prediction at the point, posed in the body frame on the CMU skeleton.
    Eigen::MatrixXd mean;
    snapshot_.model->predict(point, Eigen::MatrixXd::Zero(1, point.size()), mean);
    const Eigen::VectorXd channels =
        cmu35BodyFrameChannels(mean.row(0), snapshot_.data->constantChannelValues);
    const BoneSegments expected =
        skeletonSegments(std::get<AsfSkeleton>(*cmu35_->skeleton), channels);
    const BoneSegments shown = window.skeletonView()->segments();
    QCOMPARE(shown.size(), expected.size());
    double largest = 0;
    for (std::size_t b = 0; b < shown.size(); ++b)
      largest = std::max({largest, (shown[b].first - expected[b].first).norm(),
                          (shown[b].second - expected[b].second).norm()});
    QVERIFY2(largest < 1e-9, qPrintable(QString::number(largest)));
    // The Edit menu names the edit.
    auto* undoAction = window.findChild<QAction*>(QStringLiteral("undoAction"));
    QVERIFY(undoAction && undoAction->isEnabled());
    QCOMPARE(undoAction->text(), QStringLiteral("&Undo Move Latent Point"));
    QCOMPARE(undoAction->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Z));
    QCOMPARE(window.findChild<QAction*>(QStringLiteral("redoAction"))->shortcut(),
             QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z));
    // The background is the confidence field: lighter (more confident) near training points.
    const QImage background = editor->background();
    QCOMPARE(background.width(), 150);
    QCOMPARE(background.height(), 150);
    const LatentDecoder& decoder = panel->model()->decoder();
    const GridAxis ax = latentAxis(decoder, panel->dimX()), ay = latentAxis(decoder, panel->dimY());
    auto grey = [&](double x, double y) {
      const int c = std::clamp(
          static_cast<int>(std::lround((x - ax.low) / (ax.high - ax.low) * 149)), 0, 149);
      const int r = std::clamp(
          static_cast<int>(std::lround((y - ay.low) / (ay.high - ay.low) * 149)), 0, 149);
      return qGray(background.pixel(c, 149 - r));
    };
    double atData = 0;
    const Eigen::MatrixXd& latents = decoder.trainingLatents();
    for (Eigen::Index i = 0; i < latents.rows(); ++i)
      atData += grey(latents(i, panel->dimX()), latents(i, panel->dimY())) / double(latents.rows());
    const double atCorners = (grey(ax.low, ay.low) + grey(ax.low, ay.high) + grey(ax.high, ay.low) +
                              grey(ax.high, ay.high)) /
                             4.0;
    QVERIFY2(atData > atCorners + 30,
             qPrintable(QStringLiteral("%1 vs %2").arg(atData).arg(atCorners)));

    const QString shot = qEnvironmentVariable("MOTIONLAB_AUTHORING_SCREENSHOT");
    if (!shot.isEmpty()) {
      drawPath(*panel);
      QSignalSpy added(window.authoring(), &AuthoringController::authoredMotionAdded);
      panel->findChild<QPushButton*>(QStringLiteral("decodePathButton"))->click();
      QVERIFY(added.wait(20000));
      window.authoring()->dockWidget()->raise();
      drag(editor, at(editor, 0.4, 0.6), target);
      QTest::qWait(400);
      QImage image = window.grab().toImage().convertToFormat(QImage::Format_RGB32);
      QPainter painter(&image);
      for (VtkViewWidget* view : window.findChildren<VtkViewWidget*>())
        if (view->isVisible())
          painter.drawImage(QRect(view->mapTo(&window, QPoint(0, 0)), view->size()),
                            view->grabFramebuffer());
      QVERIFY(image.save(shot, "PNG"));
    }
  }

  void savedProjectReopensToTheSameMotionBitForBit() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringController* authoring = window.authoring();
    AuthoringPanel* panel = authoring->panel();
    drawPath(*panel);
    panel->setPhysicsCleanup(true);
    const AuthoredMotion before = panel->authorNow();
    const AuthoringState saved = panel->state();
    const QString project = folder_.filePath(QStringLiteral("walk.mlproject"));
    QVERIFY(authoring->saveProject(project));
    QVERIFY(!panel->isModified());

    // The decoded motion enters the browser, plays, and exports as BVH.
    QSignalSpy added(authoring, &AuthoringController::authoredMotionAdded);
    panel->findChild<QPushButton*>(QStringLiteral("decodePathButton"))->click();
    QVERIFY(added.wait(20000));
    const QString name = added.takeFirst().at(0).toString();
    const int index = window.datasetIndexNamed(name);
    QVERIFY(index >= 0);
    QCOMPARE(window.currentDatasetIndex(), index);
    const QString bvh = folder_.filePath(QStringLiteral("authored.bvh"));
    window.exportMotion(bvh);
    QCOMPARE(static_cast<Eigen::Index>(readBvh(bvh.toStdString()).frames.rows()),
             before.dataset->sequences[0].frames.rows());

    // Later edits, then Open Project: the saved work, and the same motion to the last bit.
    drag(panel->editor(), at(panel->editor(), 0.5, 0.5), at(panel->editor(), 0.2, 0.8));
    panel->undoStack()->undo();
    panel->undoStack()->undo();  // the path's move as well
    panel->setPhysicsCleanup(false);
    QVERIFY(panel->state() != saved);
    QSignalSpy opened(authoring, &AuthoringController::projectOpened);
    QVERIFY(authoring->openProject(project));
    QVERIFY(opened.count() == 1 || opened.wait(20000));
    QCOMPARE(opened.takeFirst().at(0).toBool(), true);
    QVERIFY(panel->state() == saved);
    QVERIFY(panel->physicsCleanup());
    QCOMPARE(panel->undoStack()->count(), 0);
    const AuthoredMotion after = panel->authorNow();
    QVERIFY(sameBits(after.dataset->sequences[0].frames, before.dataset->sequences[0].frames));
    QVERIFY(sameBits(after.variance, before.variance));

    // A second window (a new session) opens the project, its model first, to the same motion.
    MainWindow other;
    other.setInteractive(false);
    other.show();
    QVERIFY(QTest::qWaitForWindowExposed(&other));
    QSignalSpy data(&other, &MainWindow::datasetLoadFinished);
    other.openDatasetInBackground(QStringLiteral("cmu35"));
    QVERIFY(data.wait(30000));
    QSignalSpy reopened(other.authoring(), &AuthoringController::projectOpened);
    QVERIFY(other.authoring()->openProject(project));
    QVERIFY(reopened.wait(30000));
    QCOMPARE(reopened.takeFirst().at(0).toBool(), true);
    QVERIFY(other.authoring()->panel()->state() == saved);
    QVERIFY(sameBits(other.authoring()->panel()->authorNow().dataset->sequences[0].frames,
                     before.dataset->sequences[0].frames));
  }

  void damagedProjectIsRefusedAndChangesNothing() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringController* authoring = window.authoring();
    AuthoringPanel* panel = authoring->panel();
    drawPath(*panel);
    const QString good = folder_.filePath(QStringLiteral("good.mlproject"));
    QVERIFY(authoring->saveProject(good));
    drag(panel->editor(), at(panel->editor(), 0.5, 0.5), at(panel->editor(), 0.25, 0.7));
    const AuthoringState current = panel->state();
    const int edits = panel->undoStack()->count();
    std::ifstream in(good.toStdString());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

    const struct {
      const char* file;
      std::string content;
      const char* expected;
    } cases[] = {
        {"truncated.mlproject", text.substr(0, text.size() / 3), "not valid JSON"},
        {"late.mlproject",
         [&] {
           std::string t = text;
           t.replace(t.find("\"latentDim\": 3"), 14, "\"latentDim\": 4");
           return t;
         }(),
         "probe has 3 numbers, 4 expected"},
    };
    for (const auto& c : cases) {
      const QString path = folder_.filePath(QString::fromLatin1(c.file));
      std::ofstream(path.toStdString()) << c.content;
      QSignalSpy opened(authoring, &AuthoringController::projectOpened);
      QVERIFY(!authoring->openProject(path));
      QCOMPARE(opened.count(), 1);
      QCOMPARE(opened.takeFirst().at(0).toBool(), false);
      QVERIFY2(window.lastError().contains(path), qPrintable(window.lastError()));
      QVERIFY2(window.lastError().contains(QString::fromLatin1(c.expected)),
               qPrintable(window.lastError()));
      QVERIFY(panel->state() == current);
      QCOMPARE(panel->undoStack()->count(), edits);
    }
    // Well-formed but for another model (two latent dimensions): refused by the panel.
    Project wrong = readProjectFile(good.toStdString());
    wrong.latentDim = 2;
    wrong.probe = wrong.probe.head(2).eval();
    for (ProjectPath& path : wrong.paths)
      for (ProjectControlPoint& point : path.controlPoints)
        point.latent = point.latent.head(2).eval();
    wrong.view.dimX = 0;
    wrong.view.dimY = 1;
    const QString other = folder_.filePath(QStringLiteral("narrow.mlproject"));
    writeProjectFile(other.toStdString(), wrong);
    QVERIFY(!authoring->openProject(other));
    QVERIFY2(window.lastError().contains(QStringLiteral("2 dimensions, the model has 3")),
             qPrintable(window.lastError()));
    QVERIFY(panel->state() == current);
    QCOMPARE(panel->undoStack()->count(), edits);
  }

  void autosaveWritesARecoveryFileThatIsOffered() {
    const QString recovery = ProjectAutosave::recoveryPath();
    QVERIFY2(recovery.startsWith(qEnvironmentVariable("XDG_DATA_HOME")), qPrintable(recovery));
    QCOMPARE(ProjectAutosave::kIntervalMs, 60000);
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringController* authoring = window.authoring();
    AuthoringPanel* panel = authoring->panel();
    QVERIFY(!authoring->autosave()->autosaveNow());  // nothing authored yet
    drawPath(*panel);
    QVERIFY(authoring->autosave()->autosaveNow());
    QVERIFY(QFileInfo::exists(recovery));
    QVERIFY(!authoring->autosave()->autosaveNow());  // unchanged since
    const AuthoringState autosaved = panel->state();
    drag(panel->editor(), at(panel->editor(), 0.5, 0.5), at(panel->editor(), 0.8, 0.2));
    QVERIFY(panel->state() != autosaved);

    // As at the next start after a crash: the file is offered; "no" removes it.
    QString asked;
    QSignalSpy opened(authoring, &AuthoringController::projectOpened);
    QVERIFY(authoring->offerRecovery([&asked](const QString& question) {
      asked = question;
      return true;
    }));
    QVERIFY(asked.contains(QStringLiteral("small.model")));
    QVERIFY(opened.count() == 1 || opened.wait(20000));
    QVERIFY(panel->state() == autosaved);
    QVERIFY(!authoring->offerRecovery([](const QString&) { return false; }));
    QVERIFY(!QFileInfo::exists(recovery));
    QVERIFY(!authoring->offerRecovery([](const QString&) { return true; }));  // none left
  }

  // A foot dragged on the skeleton view is pinned where it is left: the pin's target is the
  // point under the mouse on the plane through the foot facing the camera, and latent IK moves
  // the edited point. A press away from every foot and hand turns the camera instead.
  void draggingAFootOnTheSkeletonPinsIt() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringPanel* panel = window.authoring()->panel();
    LatentEditor* editor = panel->editor();
    drag(editor, at(editor, 0.5, 0.5), at(editor, 0.45, 0.55));  // the skeleton shows the pose
    SkeletonView* view = window.skeletonView();
    QTRY_VERIFY(!view->draggableJoints().empty());
    QTest::qWait(100);  // drawn: the camera is where the user sees it
    const int foot = panel->model()->asfSkeleton()->findBone("lfoot");
    QVERIFY(foot >= 0);
    const Eigen::Vector3d joint = view->segments()[static_cast<std::size_t>(foot)].second;
    const QPointF shown = view->displayPosition(joint);
    QVERIFY(view->rect().contains(shown.toPoint()));
    QVERIFY((view->worldPosition(shown, joint) - joint).norm() < 1e-6 * (1.0 + joint.norm()));
    const QPointF left = shown + QPointF(25.0, -10.0);
    const Eigen::Vector3d expected = view->worldPosition(left, joint);
    const Eigen::RowVectorXd before = panel->state().point;
    QVERIFY(panel->state().pins.empty());
    drag(view, shown, left);
    QTRY_VERIFY_WITH_TIMEOUT(!panel->state().pins.empty(), 20000);
    QCOMPARE(panel->state().pins.front().bone, std::string("lfoot"));
    QVERIFY((panel->state().pins.front().target - expected).norm() < 1e-9);
    QVERIFY(panel->state().point != before);  // latent IK moved the point
    // ... towards the target: the foot (in the pins' body frame, as drawn) came closer to it.
    const double was = (panel->model()->jointPosition("lfoot", before) - expected).norm();
    const double now =
        (panel->model()->jointPosition("lfoot", panel->state().point) - expected).norm();
    QVERIFY2(now < 0.5 * was, qPrintable(QString("%1 -> %2 units").arg(was).arg(now)));
    QCOMPARE(panel->undoStack()->undoText().contains(QStringLiteral("Pin")), true);

    // Far from any foot or hand: no new pin.
    const std::size_t pins = panel->state().pins.size();
    QTRY_VERIFY(!view->draggableJoints().empty());
    drag(view, QPointF(5, 5), QPointF(40, 20));
    QTest::qWait(300);
    QCOMPARE(panel->state().pins.size(), pins);
  }

  // The Transition box: a path from a frame of one training sequence to a frame of the other,
  // through the confident region, as one undoable edit that decodes like a drawn path.
  void transitionBecomesAnUndoablePath() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringController* authoring = window.authoring();
    AuthoringPanel* panel = authoring->panel();
    TransitionBox* box = panel->transitionBox();
    QVERIFY(box->isEnabled());
    QVERIFY(!box->choose(0, 100000, 1, 0));  // a row past the sequence's end is refused
    QVERIFY(box->choose(0, 10, 1, 20));
    const AuthoringState before = panel->state();
    QSignalSpy ready(panel, &AuthoringPanel::transitionReady);
    box->findChild<QPushButton*>(QStringLiteral("makeTransitionButton"))->click();
    QVERIFY(ready.wait(20000));
    QVERIFY2(ready.first().at(0).toBool(), qPrintable(ready.first().at(1).toString()));
    const AuthoringState& after = panel->state();
    QVERIFY(after.controls.size() >= 2);
    const Eigen::MatrixXd& latents = panel->model()->decoder().trainingLatents();
    const auto& ranges = panel->model()->data().ranges;
    // It starts and ends exactly on the two frames' latent points, at time 0 and later.
    QVERIFY(after.controls.front().point == latents.row(ranges[0].start + 10));
    QVERIFY(after.controls.back().point == latents.row(ranges[1].start + 20));
    QCOMPARE(after.controls.front().time, 0.0);
    for (std::size_t c = 1; c < after.controls.size(); ++c)
      QVERIFY(after.controls[c].time > after.controls[c - 1].time);
    QCOMPARE(panel->undoStack()->undoText(), QStringLiteral("Make Transition"));
    panel->undoStack()->undo();
    QVERIFY(panel->state() == before);
    panel->undoStack()->redo();
    QVERIFY(panel->state().controls.size() == after.controls.size());
    // Decoded, it enters the browser as an authored motion.
    QSignalSpy added(authoring, &AuthoringController::authoredMotionAdded);
    panel->findChild<QPushButton*>(QStringLiteral("decodePathButton"))->click();
    QVERIFY(added.wait(20000));
  }

  // A drag step repaints what changed and nothing else: in the editor the ring's old and new
  // places (not the whole plot), then the skeleton view; no widget behind the view and no
  // playback control. (Under a software renderer every repainted pixel is composed again.)
  void aDragStepRepaintsOnlyWhatChanged() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringPanel* panel = window.authoring()->panel();
    LatentEditor* editor = panel->editor();
    QWidget* view = window.skeletonView();
    mouse(editor, QEvent::MouseButtonPress, at(editor, 0.4, 0.5), Qt::LeftButton, Qt::LeftButton);
    QTest::qWait(100);  // the first pose and the pause settle
    PaintRecorder recorder;
    qApp->installEventFilter(&recorder);
    for (int i = 1; i <= 5; ++i) {
      mouse(editor, QEvent::MouseMove, at(editor, 0.4 + 0.02 * i, 0.5), Qt::NoButton,
            Qt::LeftButton);
      QTest::qWait(30);
    }
    qApp->removeEventFilter(&recorder);
    mouse(editor, QEvent::MouseButtonRelease, at(editor, 0.5, 0.5), Qt::LeftButton, Qt::NoButton);
    int editorPaints = 0, viewPaints = 0;
    for (const auto& [widget, rect] : recorder.painted) {
      if (widget == editor) {
        ++editorPaints;
        QVERIFY2(rect.width() * rect.height() < editor->width() * editor->height() / 20,
                 qPrintable(QString("%1 x %2 of the editor's %3 x %4")
                                .arg(rect.width())
                                .arg(rect.height())
                                .arg(editor->width())
                                .arg(editor->height())));
      } else if (widget == view) {
        ++viewPaints;
      } else {
        QFAIL(qPrintable(QString("a drag step repainted %1 '%2' (%3 x %4)")
                             .arg(widget->metaObject()->className(), widget->objectName())
                             .arg(rect.width())
                             .arg(rect.height())));
      }
    }
    QVERIFY(editorPaints >= 5);
    QVERIFY(viewPaints >= 5);
  }

  // The Blend box: a stretch of one training walk fading into a stretch of the other, as one
  // undoable edit whose path is the core's blend of the two latent stretches (it starts on A's
  // first frame, ends on B's last, and follows the blend in between), refused with nothing
  // changed when it does not fit.
  void blendBecomesAnUndoablePath() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringController* authoring = window.authoring();
    AuthoringPanel* panel = authoring->panel();
    BlendBox* box = panel->blendBox();
    QVERIFY(box->isEnabled());
    const auto& ranges = panel->model()->data().ranges;
    PathBlend blend;
    blend.sequenceA = 0;
    blend.firstA = 10;
    blend.framesA = 60;
    blend.sequenceB = 1;
    blend.firstB = 20;
    blend.framesB = 80;
    blend.from = 0.25;
    blend.to = 0.75;
    PathBlend tooLong = blend;
    tooLong.framesB = ranges[1].size();  // from row 20 it runs past the end
    QVERIFY(!box->choose(tooLong));
    PathBlend backwards = blend;
    backwards.from = 0.8;
    QVERIFY(!box->choose(backwards));
    QVERIFY(box->choose(blend));
    const AuthoringState before = panel->state();
    QSignalSpy messages(panel, &AuthoringPanel::message);
    QVERIFY(!panel->makeBlend(tooLong));  // asked for directly: a message, no edit
    QVERIFY(panel->state() == before);
    QVERIFY(messages.last().at(0).toString().contains(QStringLiteral("outside")));
    box->findChild<QPushButton*>(QStringLiteral("makeBlendButton"))->click();
    const AuthoringState after = panel->state();
    QCOMPARE(panel->undoStack()->undoText(), QStringLiteral("Make Blend"));
    QCOMPARE(after.controls.size(), std::size_t{70});  // one per frame
    const Eigen::MatrixXd& latents = panel->model()->decoder().trainingLatents();
    const Eigen::MatrixXd a = latents.middleRows(ranges[0].start + 10, 60);
    const Eigen::MatrixXd b = latents.middleRows(ranges[1].start + 20, 80);
    QVERIFY(after.controls.front().point == a.row(0));
    QVERIFY(after.controls.back().point == b.row(79));
    QVERIFY(after.point == a.row(0));
    // Sampled at the frame rate, the path is the core's blend: 70 frames, the same points.
    const Eigen::MatrixXd expected = blendPaths(a, b, 70, 0.25, 0.75);
    const Eigen::MatrixXd path = panel->model()->pathLatents(after);
    QCOMPARE(path.rows(), expected.rows());
    const double off = (path - expected).cwiseAbs().maxCoeff();
    QVERIFY2(off < 1e-9, qPrintable(QString::number(off)));
    // In the middle of the fade it lies between the two stretches, away from both.
    const Eigen::RowVectorXd mid = path.row(35);
    const Eigen::MatrixXd ra = resamplePath(a, 70), rb = resamplePath(b, 70);
    QVERIFY((mid - ra.row(35)).norm() > 0.2 * (ra.row(35) - rb.row(35)).norm());
    QVERIFY((mid - rb.row(35)).norm() > 0.2 * (ra.row(35) - rb.row(35)).norm());
    panel->undoStack()->undo();
    QVERIFY(panel->state() == before);
    panel->undoStack()->redo();
    QVERIFY(panel->state() == after);
    // Decoded, it enters the browser as an authored motion.
    QSignalSpy added(authoring, &AuthoringController::authoredMotionAdded);
    panel->findChild<QPushButton*>(QStringLiteral("decodePathButton"))->click();
    QVERIFY(added.wait(20000));
  }

  // The Sequence path box: a stretch of a training sequence's own latent path becomes the
  // edited path (its latent points every N frames, timed at the frame rate), one undoable
  // edit; a stretch that does not fit is refused with nothing changed.
  void sequencePathBecomesTheEditedPath() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringPanel* panel = window.authoring()->panel();
    SequencePathBox* box = panel->sequencePathBox();
    QVERIFY(box->isEnabled());
    const auto& ranges = panel->model()->data().ranges;
    QVERIFY(!box->choose(1, 20, ranges[1].size(), 4));  // runs past the sequence's end
    QVERIFY(!box->choose(1, 20, 40, 0));
    QVERIFY(box->choose(1, 20, 40, 4));
    const AuthoringState before = panel->state();
    QVERIFY(!panel->editSequencePath(1, 20, 40, 0));
    QVERIFY(panel->state() == before);
    box->findChild<QPushButton*>(QStringLiteral("editSequencePathButton"))->click();
    const AuthoringState after = panel->state();
    QCOMPARE(panel->undoStack()->undoText(), QStringLiteral("Edit Sequence Path"));
    // Rows 20, 24, ..., 56 and the last, 59, of the sequence: 11 points, on its latents.
    QCOMPARE(after.controls.size(), std::size_t{11});
    const Eigen::MatrixXd& latents = panel->model()->decoder().trainingLatents();
    const double rate = panel->model()->frameRate();
    for (std::size_t c = 0; c < 10; ++c) {
      QVERIFY(after.controls[c].point == latents.row(ranges[1].start + 20 + 4 * int(c)));
      QCOMPARE(after.controls[c].time, 4.0 * c / rate);
    }
    QVERIFY(after.controls.back().point == latents.row(ranges[1].start + 59));
    QCOMPARE(after.controls.back().time, 39.0 / rate);
    // It edits like a drawn path: a control point dragged in the editor moves.
    LatentEditor* editor = panel->editor();
    const QPointF third = editor->toWidget(
        QPointF(after.controls[3].point(panel->dimX()), after.controls[3].point(panel->dimY())));
    drag(editor, third, third + QPointF(25, -15));
    QVERIFY(panel->state().controls[3].point != after.controls[3].point);
    QCOMPARE(panel->undoStack()->undoText(), QStringLiteral("Move Control Point"));
    panel->undoStack()->undo();
    QVERIFY(panel->state() == after);
    panel->undoStack()->undo();
    QVERIFY(panel->state() == before);
  }

  // Closing the window with authored work not saved in a project asks first: Cancel keeps the
  // window open, Save writes the project (the path prompt answered) and closes, Discard closes.
  void closingWithUnsavedAuthoringAsks() {
    MainWindow window;
    QVERIFY(openWindow(window));
    AuthoringController* authoring = window.authoring();
    AuthoringPanel* panel = authoring->panel();
    QVERIFY(!authoring->hasUnsavedWork());
    drawPath(*panel);
    QVERIFY(authoring->hasUnsavedWork());
    QStringList asked;
    MainWindow::UnsavedAnswer answer = MainWindow::UnsavedAnswer::Cancel;
    window.setUnsavedPrompt([&](const QString& question) {
      asked << question;
      return answer;
    });
    QVERIFY(!window.close());
    QVERIFY(window.isVisible());
    QCOMPARE(asked.size(), 1);
    QVERIFY2(asked[0].contains(QStringLiteral("project")), qPrintable(asked[0]));

    // Save, with the path prompt cancelled: still open, nothing written.
    const QString project = folder_.filePath(QStringLiteral("on_close.mlproject"));
    QString path;
    authoring->setProjectPathPrompt([&path](const QString&) { return path; });
    answer = MainWindow::UnsavedAnswer::Save;
    QVERIFY(!window.close());
    QVERIFY(!QFileInfo::exists(project));
    // Save to a file: written, and the window closes.
    path = project;
    const AuthoringState state = panel->state();
    QVERIFY(window.close());
    QVERIFY(QFileInfo::exists(project));
    QVERIFY(!authoring->hasUnsavedWork());

    // Discard: another window with work closes without writing anything.
    MainWindow other;
    QVERIFY(openWindow(other));
    drawPath(*other.authoring()->panel());
    other.setUnsavedPrompt([](const QString&) { return MainWindow::UnsavedAnswer::Discard; });
    other.authoring()->setProjectPathPrompt([](const QString&) -> QString {
      qFatal("Discard must not ask for a path");
      return {};
    });
    QVERIFY(other.close());
    // The saved project holds the state that was closed.
    QSignalSpy opened(other.authoring(), &AuthoringController::projectOpened);
    QVERIFY(other.authoring()->openProject(project));
    QVERIFY(opened.count() == 1 || opened.wait(20000));
    QVERIFY(other.authoring()->panel()->state() == state);
  }
};

int main(int argc, char** argv) {
  motionlab::VtkViewWidget::prepareApplication();
  // The recovery file and settings go to a folder of the test's own.
  QTemporaryDir home;
  qputenv("XDG_DATA_HOME", home.filePath(QStringLiteral("data")).toLocal8Bit());
  qputenv("XDG_CONFIG_HOME", home.filePath(QStringLiteral("config")).toLocal8Bit());
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName(QStringLiteral("MotionLabTests"));
  QCoreApplication::setApplicationName(QStringLiteral("Authoring"));
  AuthoringTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_authoring.moc"
