// motionlab: the desktop application. `motionlab [options] [file]` opens the CMU-35 benchmark,
// or the file given (a motion file, or a saved model together with CMU-35).
#include <QAction>
#include <QApplication>
#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QImage>
#include <QPainter>
#include <QScreen>
#include <QTimer>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/gui/authoring/authoring_controller.h"
#include "app/gui/main_window.h"
#include "core/gp/gp_latent_model.h"
#include "core/numerics/parallel.h"
#include "widgets/latent_view.h"
#include "widgets/training_dashboard.h"
#include "widgets/vtk_view_widget.h"

namespace {

// The window as it looks on screen. QWidget::grab leaves GL views to chance, so each view's
// own framebuffer is painted over its place.
QImage grabWindow(motionlab::MainWindow& window) {
  QImage image = window.grab().toImage().convertToFormat(QImage::Format_RGB32);
  QPainter painter(&image);
  for (motionlab::VtkViewWidget* view : window.findChildren<motionlab::VtkViewWidget*>()) {
    if (!view->isVisible()) continue;
    const QRect target(view->mapTo(&window, QPoint(0, 0)), view->size());
    painter.drawImage(target, view->grabFramebuffer());
  }
  return image;
}

bool parseFamily(const QString& name, motionlab::ModelFamily& family) {
  const QString n = name.toLower();
  if (n == "vgpds")
    family = motionlab::ModelFamily::Vgpds;
  else if (n == "bgplvm")
    family = motionlab::ModelFamily::BayesianGplvm;
  else if (n == "gplvm")
    family = motionlab::ModelFamily::Gplvm;
  else if (n == "crbm")
    family = motionlab::ModelFamily::Crbm;
  else
    return false;
  return true;
}

// Gaps between the ticks of a 5 ms timer: how long the event loop was kept from running.
class LatencyProbe : public QObject {
 public:
  explicit LatencyProbe(QObject* parent) : QObject(parent) {
    timer_.setTimerType(Qt::PreciseTimer);
    timer_.setInterval(5);
    connect(&timer_, &QTimer::timeout, this, [this] {
      const qint64 now = clock_.nsecsElapsed();
      if (last_ >= 0) {
        gaps_.push_back((now - last_) / 1e6);
        if (gaps_.back() > slowest_) {
          slowest_ = gaps_.back();
          slowestAt_ = now / 1e9;
        }
      }
      last_ = now;
    });
  }
  void start() {
    clock_.start();
    timer_.start();
  }
  void report(int updates) {
    timer_.stop();
    std::vector<double> sorted = gaps_;
    std::sort(sorted.begin(), sorted.end());
    if (sorted.empty()) {
      std::printf("latency: no ticks recorded\n");
      return;
    }
    const double p99 = sorted[std::min(
        sorted.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * sorted.size())) - 1)];
    const double p50 = sorted[sorted.size() / 2];
    std::printf("latency: %zu ticks over %.1f s (5 ms timer), %d training updates\n", sorted.size(),
                clock_.nsecsElapsed() / 1e9, updates);
    const auto over = [&sorted](double ms) {
      return sorted.end() - std::upper_bound(sorted.begin(), sorted.end(), ms);
    };
    std::printf("latency: gap median %.2f ms, 99th percentile %.2f ms, max %.2f ms (at %.1f s)\n",
                p50, p99, sorted.back(), slowestAt_);
    std::printf("latency: gaps over 50 ms: %td, over 100 ms: %td, over 500 ms: %td\n", over(50),
                over(100), over(500));
    std::fflush(stdout);
  }

 private:
  QTimer timer_;
  QElapsedTimer clock_;
  qint64 last_ = -1;
  std::vector<double> gaps_;
  double slowest_ = 0.0, slowestAt_ = 0.0;
};

}  // namespace

int main(int argc, char* argv[]) {
  motionlab::keepFreedMemoryForReuse();
  // Before QApplication: the GL format VTK needs and a GLX-capable platform.
  motionlab::VtkViewWidget::prepareApplication();
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("MotionLab"));
  QApplication::setOrganizationName(QStringLiteral("MotionLab"));
  QApplication::setApplicationVersion(QStringLiteral(MOTIONLAB_VERSION));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("Models of human motion capture data."));
  parser.addHelpOption();
  parser.addVersionOption();
  const QCommandLineOption screenshotOption(
      QStringLiteral("screenshot"),
      QStringLiteral("Open the CMU-35 benchmark, save the window as <file> (PNG) and exit; with "
                     "--train, once training has finished (or after --screenshot-after updates)."),
      QStringLiteral("file"));
  const QCommandLineOption trainOption(
      QStringLiteral("train"),
      QStringLiteral("Train <model> (vgpds, bgplvm, gplvm, crbm) from the dashboard once CMU-35 "
                     "is open."),
      QStringLiteral("model"));
  const QCommandLineOption iterationsOption(QStringLiteral("iterations"),
                                            QStringLiteral("GP iterations (default 300)."),
                                            QStringLiteral("n"));
  const QCommandLineOption epochsOption(
      QStringLiteral("epochs"), QStringLiteral("CRBM epochs (default 400)."), QStringLiteral("n"));
  const QCommandLineOption sequencesOption(
      QStringLiteral("sequences"),
      QStringLiteral("Train on the first <n> sequences (default all)."), QStringLiteral("n"));
  const QCommandLineOption offsetsOption(
      QStringLiteral("sequence-offsets"),
      QStringLiteral("With --train and a GP model: also fit each training sequence's own "
                     "offset per channel (the form's 'per-sequence offsets')."));
  const QCommandLineOption timeKernelOption(
      QStringLiteral("time-kernel"),
      QStringLiteral("With --train vgpds: the time kernel <kernel> (rbf, matern32, matern52, "
                     "periodic, rbf+periodic; bias and white are added; the form's 'Time "
                     "kernel')."),
      QStringLiteral("kernel"));
  const QCommandLineOption afterOption(
      QStringLiteral("screenshot-after"),
      QStringLiteral("With --train: take the screenshot after <n> live updates, mid-run."),
      QStringLiteral("n"));
  const QCommandLineOption latencyOption(
      QStringLiteral("measure-latency"),
      QStringLiteral("With --train: measure the event loop's latency for <seconds> while the "
                     "model trains, print the figures and exit."),
      QStringLiteral("seconds"));
  const QCommandLineOption frameOption(
      QStringLiteral("frame"),
      QStringLiteral("Once CMU-35 is open, show frame <n> of its first sequence (screenshots)."),
      QStringLiteral("n"));
  const QCommandLineOption delayOption(
      QStringLiteral("start-delay"),
      QStringLiteral("With --measure-latency: press Start <ms> after the data set is shown "
                     "(default 1000; 0: at once, while the window still draws the data set)."),
      QStringLiteral("ms"));
  const QCommandLineOption compareOption(
      QStringLiteral("compare-cd"),
      QStringLiteral("With --train crbm: first train <n> epochs with CD-1 (no persistent chains), "
                     "then the run asked for with persistent chains (PCD), whose plots then show "
                     "the CD-1 run as the previous run (screenshots)."),
      QStringLiteral("n"));
  parser.addPositionalArgument(
      QStringLiteral("file"),
      QStringLiteral("A motion file (.bvh, .amc with its .asf beside it, .asf, .csv) to open "
                     "instead of CMU-35, or a saved model (.model) to open with it."));
  const QCommandLineOption colourOption(
      QStringLiteral("latent-colour"),
      QStringLiteral("Colour the latent view by <choice> (sequence, label, time, channel, speed, "
                     "gait phase, support, predictive variance); \"first,second\" colours the "
                     "two views of --split-latent."),
      QStringLiteral("choice"));
  const QCommandLineOption splitOption(
      QStringLiteral("split-latent"),
      QStringLiteral("Show a second latent view beside the first (View > Split latent view)."));
  parser.addOptions({screenshotOption, trainOption, iterationsOption, epochsOption, sequencesOption,
                     offsetsOption, timeKernelOption, afterOption, latencyOption, frameOption,
                     delayOption, compareOption, colourOption, splitOption});
  parser.process(app);
  const QStringList files = parser.positionalArguments();
  if (files.size() > 1) {
    std::fprintf(stderr, "motionlab: one file at a time (got %lld)\n",
                 static_cast<long long>(files.size()));
    return 2;
  }
  const QString startFile = files.value(0);
  if (!startFile.isEmpty() && !QFileInfo(startFile).isFile()) {
    std::fprintf(stderr, "motionlab: cannot open '%s': no such file\n", qUtf8Printable(startFile));
    return 2;
  }
  const QString screenshot = parser.value(screenshotOption);
  const double latencySeconds = parser.value(latencyOption).toDouble();
  const int screenshotAfter = parser.value(afterOption).toInt();
  const int startFrame = parser.isSet(frameOption) ? parser.value(frameOption).toInt() : -1;
  const int startDelay = parser.isSet(delayOption) ? parser.value(delayOption).toInt() : 1000;
  motionlab::TrainingSettings settings;
  const bool train = parser.isSet(trainOption);
  if (train && !parseFamily(parser.value(trainOption), settings.family)) {
    std::fprintf(stderr, "motionlab: unknown model '%s' (vgpds, bgplvm, gplvm, crbm)\n",
                 qUtf8Printable(parser.value(trainOption)));
    return 2;
  }
  if (parser.isSet(iterationsOption)) settings.iterations = parser.value(iterationsOption).toInt();
  if (parser.isSet(epochsOption)) settings.epochs = parser.value(epochsOption).toInt();
  if (parser.isSet(sequencesOption)) settings.maxSequences = parser.value(sequencesOption).toInt();
  settings.sequenceOffsets = parser.isSet(offsetsOption);
  if (settings.sequenceOffsets && (!train || !motionlab::isGpFamily(settings.family))) {
    std::fprintf(stderr, "motionlab: --sequence-offsets needs --train vgpds, bgplvm or gplvm\n");
    return 2;
  }
  if (parser.isSet(timeKernelOption)) {
    const std::string timeKernel = parser.value(timeKernelOption).toStdString();
    const std::vector<std::string>& choices = motionlab::vgpdsTimeKernelChoices();
    if (std::find(choices.begin(), choices.end(), timeKernel) == choices.end()) {
      std::string known;
      for (const std::string& choice : choices) known += (known.empty() ? "" : ", ") + choice;
      std::fprintf(stderr, "motionlab: unknown time kernel '%s' (%s)\n", timeKernel.c_str(),
                   known.c_str());
      return 2;
    }
    if (!train || settings.family != motionlab::ModelFamily::Vgpds) {
      std::fprintf(stderr, "motionlab: --time-kernel needs --train vgpds\n");
      return 2;
    }
    settings.timeKernel = timeKernel;
  }
  // The dock's default for the CRBM: a walk model, as `motionlab-cli train`.
  if (settings.family == motionlab::ModelFamily::Crbm) settings.walksOnly = true;
  const int compareEpochs = parser.value(compareOption).toInt();
  bool comparing = compareEpochs > 0;
  if (comparing) settings.persistent = true;  // CD-1 first, then PCD beside it
  if (comparing &&
      (!train || settings.family != motionlab::ModelFamily::Crbm || latencySeconds > 0)) {
    std::fprintf(stderr,
                 "motionlab: --compare-cd needs --train crbm (without --measure-latency)\n");
    return 2;
  }
  if (latencySeconds > 0 && !train) {
    std::fprintf(stderr, "motionlab: --measure-latency needs --train\n");
    return 2;
  }

  if (!motionlab::VtkViewWidget::isOpenGLAvailable()) {
    std::fprintf(stderr,
                 "motionlab: no OpenGL 3.2 context on the '%s' platform; the 3-D view needs "
                 "X11 with GLX (headless: xvfb-run motionlab ...)\n",
                 qUtf8Printable(QApplication::platformName()));
    return 1;
  }

  motionlab::MainWindow window;
  // 1280 x 800 where there is room; on a laptop's screen (1366 x 768, or any screen at 150%)
  // the whole screen, maximised, as users of small screens expect.
  const QRect screen = window.screen()->availableGeometry();
  const bool smallScreen = screen.width() < 1440 || screen.height() < 860;
  if (smallScreen)
    window.resize(screen.size());  // also where no window manager maximises (xvfb)
  else
    window.resize(1280, 800);
  const bool scripted = !screenshot.isEmpty() || latencySeconds > 0;
  window.setInteractive(!scripted);
  motionlab::TrainingDashboard* dashboard = window.dashboard();
  if (parser.isSet(splitOption)) {
    auto* split = window.findChild<QAction*>(QStringLiteral("splitLatentViewAction"));
    if (split && !split->isChecked()) split->trigger();
  }
  const QStringList colours = parser.value(colourOption).split(QLatin1Char(','));
  for (int v = 0; parser.isSet(colourOption) && v < std::min<int>(2, colours.size()); ++v) {
    motionlab::LatentPanel* panel = v == 0 ? window.latentPanel() : window.secondLatentPanel();
    if (!panel->setColourByName(colours[v].trimmed())) {
      const QString known = motionlab::LatentPanel::colourByNames().join(QStringLiteral(", "));
      std::fprintf(stderr, "motionlab: unknown latent colouring '%s' (%s)\n",
                   qUtf8Printable(colours[v]), qUtf8Printable(known));
      return 2;
    }
  }

  auto saveAndExit = [&window, screenshot](int code) {
    // Let the layout settle and the views paint first.
    QTimer::singleShot(300, &window, [&window, screenshot, code] {
      if (!grabWindow(window).save(screenshot, "PNG")) {
        std::fprintf(stderr, "motionlab: cannot write %s\n", qUtf8Printable(screenshot));
        QApplication::exit(2);
        return;
      }
      QApplication::exit(code);
    });
  };

  int updates = 0;
  auto* probe = new LatencyProbe(&app);
  if (train) {
    auto onUpdate = [&] {
      if (comparing) return;  // the CD-1 run before the one asked for
      ++updates;
      if (!screenshot.isEmpty() && screenshotAfter > 0 && updates == screenshotAfter)
        saveAndExit(0);
    };
    QObject::connect(dashboard, &motionlab::TrainingDashboard::gpSnapshot, &app,
                     [onUpdate] { onUpdate(); });
    QObject::connect(dashboard, &motionlab::TrainingDashboard::crbmEpoch, &app,
                     [onUpdate] { onUpdate(); });
    QObject::connect(dashboard, &motionlab::TrainingDashboard::trainingFinished, &app,
                     [&, screenshot](bool, const QString& error) {
                       if (!error.isEmpty())
                         std::fprintf(stderr, "motionlab: training failed: %s\n",
                                      qUtf8Printable(error));
                       if (comparing && error.isEmpty()) {
                         comparing = false;  // now the run asked for
                         QTimer::singleShot(0, &app, [&] {
                           dashboard->setSettings(settings);
                           dashboard->start();
                         });
                         return;
                       }
                       if (!screenshot.isEmpty() && screenshotAfter <= 0)
                         saveAndExit(error.isEmpty() ? 0 : 1);
                     });
  }
  QObject::connect(&window, &motionlab::MainWindow::datasetLoadFinished, &app, [&](bool succeeded) {
    if (!succeeded && scripted) {
      QApplication::exit(1);
      return;
    }
    if (succeeded && startFrame >= 0) window.selectFrame(0, 0, startFrame);
    if (!train) {
      if (!screenshot.isEmpty()) saveAndExit(succeeded ? 0 : 1);
      return;
    }
    if (comparing) {
      motionlab::TrainingSettings first = settings;
      first.persistent = false;
      first.cdSteps = 1;
      first.epochs = compareEpochs;
      dashboard->setSettings(first);
    } else {
      dashboard->setSettings(settings);
    }
    if (latencySeconds <= 0) {
      dashboard->start();
      return;
    }
    // As a user would: the data set is shown (the skeleton, the channel plot and the window's
    // new layout drawn once), then Start. The probe covers the training from its start.
    QTimer::singleShot(std::max(0, startDelay), &app, [&] {
      dashboard->start();
      probe->start();
      QTimer::singleShot(static_cast<int>(latencySeconds * 1000), &app, [&] {
        probe->report(updates);
        QApplication::exit(0);
      });
    });
  });
  if (smallScreen)
    window.showMaximized();
  else
    window.show();
  window.openStartupFile(startFile);
  // Authoring work autosaved by a session that did not end cleanly: offered once the window is up.
  if (!scripted) QTimer::singleShot(0, &window, [&window] { window.authoring()->offerRecovery(); });
  return QApplication::exec();
}
