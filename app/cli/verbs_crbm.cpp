// motionlab-cli verbs for the CRBM family: train (rbm, crbm, cdbn), ais (held-out
// log-likelihood through annealed importance sampling, beside a Gaussian and a linear AR
// baseline), generate (BVH, AMC or CSV, with the range of every channel against the training
// range), reconstruct (the CMU-35 missing-data task with a saved CRBM) and predict (N-step-ahead
// prediction error against repeat-last-frame and a linear AR model).
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include "arguments.h"
#include "column_errors.h"
#include "core/experiments/cmu35_experiment.h"
#include "core/motion/cmu35_representation.h"
#include "core/motion/skeleton_conversion.h"
#include "core/numerics/progress.h"
#include "core/rbm/ais.h"
#include "core/rbm/conditional_dbn.h"
#include "core/rbm/crbm.h"
#include "core/rbm/crbm_quality.h"
#include "core/rbm/crbm_selection.h"
#include "core/rbm/rbm.h"
#include "io/asf_amc.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/cmu35.h"
#include "io/cmu35_export.h"
#include "io/crbm_file.h"
#include "io/csv.h"
#include "io/parse_error.h"
#include "physics_summary.h"
#include "progress_bar.h"
#include "verbs.h"

namespace fs = std::filesystem;
using namespace motionlab;
using motionlab::cli::Arguments;
using motionlab::cli::ProgressBar;
using motionlab::cli::registerVerbs;
using motionlab::cli::UsageError;

namespace {

// ---- shared helpers ----------------------------------------------------------------------

int intOption(const Arguments& arguments, const std::string& option, int fallback, int minimum,
              int maximum) {
  if (!arguments.has(option)) return fallback;
  const std::string text = arguments.required(option);
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty())
    throw UsageError("--" + option + " must be an integer, got '" + text + "'");
  if (value < minimum || value > maximum)
    throw UsageError("--" + option + " must be between " + std::to_string(minimum) + " and " +
                     std::to_string(maximum) + ", got " + text);
  return static_cast<int>(value);
}

std::string lowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

Eigen::MatrixXd stackedFrames(const std::vector<Sequence>& sequences) {
  Eigen::Index rows = 0;
  for (const Sequence& s : sequences) rows += s.frames.rows();
  Eigen::MatrixXd stacked(rows, sequences.empty() ? 0 : sequences.front().frames.cols());
  rows = 0;
  for (const Sequence& s : sequences) {
    stacked.middleRows(rows, s.frames.rows()) = s.frames;
    rows += s.frames.rows();
  }
  return stacked;
}

void requireCmu35(const Arguments& arguments) {
  const std::string data = arguments.value("data", "cmu35");
  if (data != "cmu35") throw UsageError("--data '" + data + "' is not available; use cmu35");
}

// The first token of a model file tells a CRBM ("motionlab-crbm") from a conditional DBN.
enum class ModelKind { Crbm, Cdbn };
ModelKind modelKindOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the file for reading");
  std::string header;
  in >> header;
  if (header == "motionlab-cdbn") return ModelKind::Cdbn;
  if (header == "motionlab-crbm") return ModelKind::Crbm;
  throw ParseError(path, 1, "not a MotionLab CRBM or conditional-DBN model file");
}

std::string number(double value, int precision = 4) {
  if (std::isnan(value)) return "n/a";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

// ---- train ------------------------------------------------------------------------------

const char* const kTrainUsage =
    "usage: motionlab-cli train --model rbm|crbm|cdbn --data cmu35 --out MODEL\n"
    "                           [--order n] [--hidden H] [--cd k] [--persistent]\n"
    "                           [--fast-weights] [--epochs E] [--batch B] [--learning-rate LR]\n"
    "                           [--ar-scale F] [--trials walks|all] [--seed S]\n"
    "                           [--select-every K] [--layer2-epochs E]\n"
    "\n"
    "Trains a model of human motion with contrastive divergence (docs/MODELS.md section 1) on\n"
    "the training walks of CMU subject 35 (or all 31 training trials) and saves it to MODEL\n"
    "(versioned text format).\n"
    "Data: the 59-dim GP-LVM representation (2613 frames, radians; root as frame-to-frame\n"
    "ground-plane differences, height, and sin/cos of the root rotations), z-scored by the\n"
    "model. It is used instead of the raw 62 channels because the raw absolute root position\n"
    "and heading are not stationary (a walk across the room never revisits them), which an\n"
    "autoregressive model cannot learn from 31 short trials; the differenced root is, and the\n"
    "folded angles avoid 360-degree wraps. The same rows are what the reconstruction benchmark\n"
    "scores. 'generate' turns them back into raw channels.\n"
    "  --model rbm    a Gaussian-visible RBM on single frames (saved as an order-1 CRBM with\n"
    "                 zero history weights, which is the same distribution)\n"
    "  --model crbm   conditional RBM of order n (default)\n"
    "  --model cdbn   two-layer conditional DBN, both layers of order n and H hidden units\n"
    "  --order n      history length in frames (default 6: with 3, generated walks lose their\n"
    "                 knee swing within 10 s; docs/BENCHMARKS.md, gait)\n"
    "  --hidden H     hidden units (default 150)\n"
    "  --cd k         Gibbs steps per update (default 1)\n"
    "  --persistent   persistent CD (one chain per training frame)\n"
    "  --fast-weights fast-weights persistent CD (implies --persistent)\n"
    "  --epochs E     passes over the data (default 400 for crbm and the cdbn's layer 1; 200\n"
    "                 for rbm)\n"
    "  --select-every K  crbm, cdbn: train in chunks of K epochs and keep the checkpoint whose\n"
    "                 20 s rollout from 35_01 swings like the data (per-dimension standard\n"
    "                 deviations over its second half closest to the training walks'; the\n"
    "                 DBN: its layer 1; default 25, 0 = keep the last epoch). Without it the\n"
    "                 generated swing decays or grows, differently for every seed\n"
    "                 (docs/BENCHMARKS.md, gait)\n"
    "  --layer2-epochs E  cdbn: layer 2's epochs (default 50)\n"
    "  --batch B      mini-batch size (default 100)\n"
    "  --learning-rate LR (default 1e-3)\n"
    "  --ar-scale F   the autoregressive (history) weights learn at F x LR (default 1; the\n"
    "                 CRBM row of `reproduce cmu35` uses 0.1 with 400 epochs)\n"
    "  --trials T     walks (default: the 22 training walks, a walk model; with the jogs its\n"
    "                 generated walks slow to 0.3-0.45 m/s) or all (the 31 training trials,\n"
    "                 as `reproduce cmu35` trains its CRBM row)\n"
    "  --seed S       initialisation and sampling seed (default 1)\n"
    "Progress goes to stderr; the summary (epochs, final reconstruction error, free-energy gap\n"
    "between the held-out trial 35_29 and the training frames, seconds) to stdout.\n";

int train(const std::vector<std::string>& args) {
  const Arguments arguments(
      args,
      {"model", "data", "order", "hidden", "cd", "epochs", "batch", "learning-rate", "ar-scale",
       "trials", "seed", "out", "select-every", "layer2-epochs"},
      {"persistent", "fast-weights"});
  arguments.expectPositional(0, "");
  const std::string model = arguments.choice("model", {"rbm", "crbm", "cdbn"}, "crbm");
  if (!arguments.has("data")) throw UsageError("missing required option --data");
  requireCmu35(arguments);
  const std::string out = arguments.required("out");
  const std::string trials = arguments.choice("trials", {"walks", "all"}, "walks");
  const int order = intOption(arguments, "order", 6, 1, 100);
  const int hidden = intOption(arguments, "hidden", 150, 1, 100000);
  CdTrainingOptions options;
  options.cdSteps = intOption(arguments, "cd", 1, 1, 10000);
  options.epochs = intOption(arguments, "epochs", model == "rbm" ? 200 : 400, 1, 10000000);
  if (model == "rbm" && arguments.has("select-every"))
    throw UsageError("--select-every applies to crbm and cdbn models");
  RolloutSelectionOptions selection;
  selection.every = intOption(arguments, "select-every", 25, 0, 10000000);
  if (model != "cdbn" && arguments.has("layer2-epochs"))
    throw UsageError("--layer2-epochs applies to cdbn models");
  const int layer2Epochs = intOption(arguments, "layer2-epochs", 50, 1, 10000000);
  options.batchSize = intOption(arguments, "batch", 100, 1, 1000000);
  options.seed = static_cast<std::uint64_t>(intOption(arguments, "seed", 1, 0, 2147483647));
  options.learningRate = arguments.number("learning-rate", 1e-3);
  if (!(options.learningRate > 0.0) || !std::isfinite(options.learningRate))
    throw UsageError("--learning-rate must be positive");
  options.autoregressiveLearningRateScale = arguments.number("ar-scale", 1.0);
  if (!(options.autoregressiveLearningRateScale >= 0.0) ||
      !std::isfinite(options.autoregressiveLearningRateScale))
    throw UsageError("--ar-scale must be >= 0");
  if (model == "rbm" && arguments.has("ar-scale"))
    throw UsageError("--ar-scale applies to crbm and cdbn models, not rbm");
  if (arguments.has("fast-weights"))
    options.method = CdMethod::FastPersistent;
  else if (arguments.has("persistent"))
    options.method = CdMethod::Persistent;
  if (model == "rbm" && arguments.has("order"))
    throw UsageError("--order applies to crbm and cdbn models, not rbm");
  // Checked before the (slow) data load so a bad directory fails at once.
  const fs::path parent = fs::path(out).parent_path();
  std::error_code error;
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw std::runtime_error(out + ": the folder '" + parent.string() + "' does not exist");

  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  const std::vector<Sequence> training =
      trials == "walks" ? sequencesLabelled(rows.train, benchmark.train, "walk")
                        : sequencesOf(rows.train);
  const Eigen::MatrixXd trainingFrames = stackedFrames(training);
  const std::vector<Sequence> heldOut = sequencesOf(rows.test);

  const auto start = std::chrono::steady_clock::now();
  TrainingReport report;
  bool cancelled = false;
  ProgressBar bar("train " + model);
  std::string checkpointLine;
  size_t savedEpoch = 0;  // 1-based, when a checkpoint other than the last was kept
  if (model == "crbm") {
    Crbm crbm = initCrbm(training, order, hidden, options);
    if (selection.every > 0) {
      const RolloutSelectionReport chosen =
          trainCrbmSelectingByRollout(crbm, training, options, selection, &bar, &heldOut);
      report = chosen.training;
      savedEpoch = static_cast<size_t>(chosen.chosenEpoch);
      std::ostringstream line;
      line << "Checkpoint       epoch " << chosen.chosenEpoch << " of " << report.epochs.size()
           << ", rollout error " << number(chosen.chosenError, 3) << " (every " << selection.every
           << " epochs:";
      for (const RolloutCheckpoint& c : chosen.checkpoints)
        line << " " << c.epoch << ":" << number(c.error, 3);
      line << ")\n";
      checkpointLine = line.str();
    } else {
      report = trainCrbm(crbm, training, options, &bar, &heldOut);
    }
    bar.finish();
    saveCrbmFile(out, crbm);
  } else if (model == "rbm") {
    // z-score with the same normalisation a CRBM would use, train a static RBM on the
    // frames, and store it as an order-1 CRBM with A = B = 0.
    Crbm crbm = initCrbm(training, 1, hidden, options);
    const Eigen::MatrixXd data = crbm.normalisation.normalise(trainingFrames);
    const Eigen::MatrixXd held = crbm.normalisation.normalise(rows.test.values);
    Rbm rbm;
    rbm.visible = VisibleUnits::Gaussian;
    report = trainRbm(rbm, data, options, hidden, &bar, &held);
    bar.finish();
    crbm.W = rbm.W;
    crbm.b = rbm.b;
    crbm.c = rbm.c;
    crbm.A.setZero();
    crbm.B.setZero();
    crbm.training = options;
    crbm.trainedEpochs = static_cast<int>(report.epochs.size());
    saveCrbmFile(out, crbm);
  } else {
    ConditionalDbn dbn;
    // Layer 2 trains for its own (short) count without a checkpoint choice: chosen by the
    // DBN's rollout it ran to 175-400 epochs and the walks slowed to 0.7-1.0 m/s; 50 epochs
    // keep them at 1.0-1.1 for two training seeds of three (docs/BENCHMARKS.md, gait).
    CdTrainingOptions options2 = options;
    options2.epochs = layer2Epochs;
    const ConditionalDbnTrainingReport two =
        trainConditionalDbn(dbn, training, order, hidden, order, hidden, options, options2, &bar,
                            selection.every > 0 ? &selection : nullptr);
    bar.finish();
    cancelled = two.cancelled;
    report = two.layer1;
    if (!two.layer2.epochs.empty()) report = two.layer2;
    saveConditionalDbnFile(out, dbn);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "Model            cdbn (order " << order << " + " << order << ", " << hidden
              << " + " << hidden << " hidden, " << toString(options.method) << "-"
              << options.cdSteps << ", " << training.size()
              << (trials == "walks" ? " walks)\n" : " trials)\n") << "Epochs           "
              << two.layer1.epochs.size() << " + " << two.layer2.epochs.size() << "\n"
              << "Reconstruction   layer 1 "
              << number(two.layer1.epochs.empty() ? std::nan("")
                                                  : two.layer1.epochs.back().reconstructionError)
              << ", layer 2 "
              << number(two.layer2.epochs.empty() ? std::nan("")
                                                  : two.layer2.epochs.back().reconstructionError)
              << "\n";
    if (selection.every > 0)
      std::cout << "Checkpoint       layer 1 epoch " << two.layer1Epoch << " (every "
                << selection.every << " epochs, by the rollout)\n";
    std::cout << "Free-energy gap  n/a (held-out frames are not monitored for the DBN)\n"
              << "Seconds          " << number(seconds, 2) << "\n"
              << "Saved            " << out << "\n";
    return cancelled ? 1 : 0;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The epoch the saved model ended: the chosen checkpoint's, or the last.
  const TrainingEpoch last = report.epochs.empty() ? TrainingEpoch{}
                             : savedEpoch > 0      ? report.epochs[savedEpoch - 1]
                                                   : report.epochs.back();
  std::cout << "Model            " << model;
  if (model == "crbm")
    std::cout << " (order " << order;
  else
    std::cout << " (static";
  std::cout << ", " << hidden << " hidden, " << toString(options.method) << "-" << options.cdSteps
            << ", data cmu35 gplvm59: " << trainingFrames.rows() << " frames in " << training.size()
            << (trials == "walks" ? " walks)\n" : " trials)\n") << "Epochs           "
            << report.epochs.size() << "\n"
            << checkpointLine << "Reconstruction   " << number(last.reconstructionError)
            << " (mean squared one-step error per frame, z-scored units)\n"
            << "Free-energy gap  " << number(last.freeEnergyGap)
            << " (held-out 35_29 minus training; growing = overfitting)\n"
            << "Seconds          " << number(seconds, 2) << "\n"
            << "Saved            " << out << "\n";
  return 0;
}

// ---- ais --------------------------------------------------------------------------------

const char* const kAisUsage =
    "usage: motionlab-cli ais --model MODEL --data cmu35 --split test|train [--chains C]\n"
    "                         [--betas K] [--seed S] [--threads T] [--precision P]\n"
    "\n"
    "Estimates the partition function of a CRBM (or RBM) model for every usable frame of the\n"
    "chosen CMU-35 split (59-dim representation) with annealed importance sampling\n"
    "(docs/MODELS.md section 2), and prints the mean held-out log-likelihood per frame\n"
    "log p(v_t | v_<t), with a band from each log Z's +/- 3 standard-error band.\n"
    "  --split test   trial 35_29 (default); train: the 31 training trials (slow)\n"
    "  --chains C     AIS chains per frame (default 100)\n"
    "  --betas K      number of temperature transitions, the MODELS.md three-piece shape\n"
    "                 (default 14500: the full schedule)\n"
    "  --seed S       sampling seed (default 1)\n"
    "  --threads T    worker threads (default: all cores; results do not depend on it)\n"
    "  --precision P  single (default) or double: the arithmetic of the AIS transitions; the\n"
    "                 log importance weights are accumulated in double either way\n"
    "Log-likelihoods are reported in the model's z-scored units and in the data's own units\n"
    "(radians etc.: z-scored minus the sum of the log scales). Beside the CRBM's estimate the\n"
    "same frames are scored, in the same units, by two baselines fitted to the 31 training\n"
    "trials: a Gaussian on single frames (full covariance, and diagonal) and a linear\n"
    "autoregressive model of the CRBM's order (least squares; Gaussian residuals with a full,\n"
    "and a diagonal, covariance); and the bound no CRBM can pass, -D/2 log(2 pi) (its visibles\n"
    "have unit variance given the hidden units). Conditional DBN files are refused: their\n"
    "likelihood is not a per-frame partition function.\n";

int ais(const std::vector<std::string>& args) {
  const Arguments arguments(
      args, {"model", "data", "split", "chains", "betas", "seed", "threads", "precision"}, {});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  if (!arguments.has("data")) throw UsageError("missing required option --data");
  requireCmu35(arguments);
  const std::string split = arguments.choice("split", {"test", "train"}, "test");
  AisOptions options;
  options.chains = intOption(arguments, "chains", 100, 1, 1000000);
  const int transitions = intOption(arguments, "betas", 14500, 3, 100000000);
  options.seed = static_cast<std::uint64_t>(intOption(arguments, "seed", 1, 0, 2147483647));
  options.threads = intOption(arguments, "threads", 0, 0, 1024);
  options.betas = transitions == 14500 ? defaultAisSchedule() : aisSchedule(transitions);
  options.precision =
      aisPrecisionFromString(arguments.choice("precision", {"single", "double"}, "single"));

  if (modelKindOf(path) == ModelKind::Cdbn)
    throw std::runtime_error(path +
                             ": a conditional DBN has no per-frame partition function; ais "
                             "needs a crbm or rbm model");
  const Crbm crbm = loadCrbmFile(path);
  if (crbm.visible != VisibleUnits::Gaussian)
    throw std::runtime_error(path + ": ais needs a Gaussian-visible model");
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  const std::vector<Sequence> training = sequencesOf(rows.train);
  const std::vector<Sequence> sequences = split == "test" ? sequencesOf(rows.test) : training;
  if (crbm.inputDimension() != kCmu35Gplvm59Columns)
    throw std::runtime_error(path + ": the model has " + std::to_string(crbm.inputDimension()) +
                             " inputs, the cmu35 representation " +
                             std::to_string(kCmu35Gplvm59Columns));

  const auto start = std::chrono::steady_clock::now();
  ProgressBar bar("ais");
  const CrbmLogLikelihood result = crbmLogLikelihood(crbm, sequences, options, &bar);
  bar.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (result.cancelled) throw std::runtime_error("AIS was cancelled");
  const auto& frames = result.partition.frames;
  const int n = static_cast<int>(frames.size());
  double meanLogZ = 0.0, maxWidth = 0.0, meanWidth = 0.0;
  int unbounded = 0;
  for (const AisEstimate& e : frames) {
    meanLogZ += e.logZ;
    if (std::isinf(e.logZLow)) {
      ++unbounded;
    } else {
      maxWidth = std::max(maxWidth, e.logZHigh - e.logZLow);
      meanWidth += e.logZHigh - e.logZLow;
    }
  }
  meanLogZ /= n;
  if (n > unbounded) meanWidth /= (n - unbounded);
  const double meanLow = result.low.mean(), meanHigh = result.high.mean();
  const CrbmBaselineLogLikelihoods baselines =
      crbmBaselineLogLikelihoods(crbm, training, sequences);
  const double J = result.logJacobian;
  std::cout << "Model            " << path << " (order " << crbm.order << ", " << crbm.hiddenCount()
            << " hidden)\n"
            << "Frames           " << n << " usable frames of the " << split << " split\n"
            << "AIS              " << options.chains << " chains x " << options.betas.size() - 1
            << " transitions, " << toString(options.precision) << " precision, "
            << number(seconds, 2) << " seconds\n"
            << "log Z            mean " << number(meanLogZ) << ", band width mean "
            << number(meanWidth) << " max " << number(maxWidth);
  if (unbounded > 0) std::cout << " (" << unbounded << " frames with no lower edge)";
  std::cout << "\n"
            << "Log-likelihood   " << number(result.meanLogLikelihood) << " per frame ["
            << number(meanLow) << ", " << number(meanHigh) << "] (z-scored units)\n"
            << "                 " << number(result.meanLogLikelihood + J) << " per frame ["
            << number(meanLow + J) << ", " << number(meanHigh + J) << "] (data units)\n";
  // The comparison table: every row on the same frames, z-scored and data units.
  const double bound = -0.5 * crbm.visibleCount() * 1.8378770664093454836;  // log(2 pi)
  struct Row {
    std::string name;
    double value;
  };
  const std::vector<Row> rowsOut{
      {"Gaussian, full covariance", baselines.meanGaussianFull},
      {"Gaussian, diagonal", baselines.meanGaussianDiagonal},
      {"linear AR(" + std::to_string(crbm.order) + "), full residual cov.", baselines.meanLinearAr},
      {"linear AR(" + std::to_string(crbm.order) + "), diagonal residuals",
       baselines.meanLinearArDiagonal}};
  auto line = [](const std::string& name, double z, double data, const std::string& note) {
    std::ostringstream text;
    text << "  " << std::left << std::setw(34) << name << std::right << std::setw(12) << number(z)
         << std::setw(12) << number(data) << (note.empty() ? "" : "  " + note) << "\n";
    return text.str();
  };
  std::cout << "Comparison       mean log-likelihood per frame on the same " << n
            << " frames (z-scored, data units)\n"
            << line("CRBM, AIS", result.meanLogLikelihood, result.meanLogLikelihood + J,
                    "band [" + number(meanLow) + ", " + number(meanHigh) + "]");
  for (const Row& row : rowsOut) std::cout << line(row.name, row.value, row.value + J, "");
  std::cout << line("bound for any such CRBM", bound, bound + J,
                    "-D/2 log(2 pi), D = " + std::to_string(crbm.visibleCount()));
  std::string above, below, within;
  for (const Row& row : rowsOut) {
    std::string& list = meanLow > row.value ? above : meanHigh < row.value ? below : within;
    list += (list.empty() ? "" : "; ") + row.name;
  }
  std::cout << "Verdict          CRBM above: " << (above.empty() ? "none" : above)
            << " | below: " << (below.empty() ? "none" : below);
  if (!within.empty()) std::cout << " | within its band: " << within;
  std::cout << "\n";
  return 0;
}

// ---- generate ---------------------------------------------------------------------------

const char* const kGenerateUsage =
    "usage: motionlab-cli generate --model MODEL --seed-from cmu35:TRIAL[:ROW] --frames N\n"
    "                              --out FILE.bvh|FILE.amc|FILE.csv [--seed S] [--gibbs G]\n"
    "                              [--report FILE] [--detail] [--physics] [--free-root]\n"
    "\n"
    "Generates N frames from a crbm, rbm or cdbn model file. The model is seeded with the\n"
    "first frames of a CMU-35 trial (59-dim representation; a CRBM needs `order` frames, a\n"
    "conditional DBN order1 + order2), the generated rows are turned back into the 62 raw\n"
    "channels (root position integrated from the seed trial's first frame) and written as:\n"
    "  .bvh  BVH with the CMU-35 skeleton, 30 fps\n"
    "  .amc  Acclaim motion for 35.asf (in resources/data/cmu35)\n"
    "  .csv  the 62 raw channels, one row per frame\n"
    "  --seed-from cmu35:35_01   any trial name of the benchmark (35_01..35_34)\n"
    "  --seed-from cmu35:35_01:40  continue the trial onward from its row 40 (0-based in its\n"
    "             59-dim rows, as `author` counts them): the seed is the rows ending there\n"
    "             and the root continues from that frame (default: the first seed rows)\n"
    "  --seed S   sampling seed (default 1)\n"
    "  --gibbs G  alternating Gibbs steps per frame (default 30)\n"
    "  --report F write the range table to F instead of stdout\n"
    "  --detail   replace the motion's high band (above ~5 Hz) with that of the CMU-35\n"
    "             training walks, read where their low band matches (heel strikes, hand\n"
    "             shake: the DBN's and VGPDS's walks are 40-50% less jerky than captured\n"
    "             ones, with soft landings), before --physics (core/motion/motion_detail.h)\n"
    "  --physics  clean the motion up before it is written (foot skate, ground, joint\n"
    "             limits: `physics fix`) and show the physics report before and after\n"
    "  --free-root   keep the model's own root steps. By default the root's ground-plane\n"
    "             step follows the foot on the floor (the one that slides least), so the feet\n"
    "             do not glide and the legs set the pace, after the model made the frames (its\n"
    "             history keeps its own steps: fed back, the corrected steps are several\n"
    "             standard deviations off the training data and the walk diverges)\n"
    "Prints, for each of the 59 channels of the representation (50 joint angles in radians,\n"
    "the root's ground-plane steps, height and rotation sines/cosines), the training range\n"
    "(31 training trials) beside the generated range and the generated standard deviation over\n"
    "the last half, flagging channels that FREEZE (that deviation below 1% of the training one)\n"
    "or DIVERGE (a value outside 1.5x the training range about its centre), and a summary line;\n"
    "then the physics report and the gait report of the written motion against the real walks\n"
    "(`physics report`).\n";

int generate(const std::vector<std::string>& args) {
  const Arguments arguments(args,
                            {"model", "seed-from", "frames", "out", "seed", "gibbs", "report"},
                            {"physics", "free-root", "detail"});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  const std::string seedFrom = arguments.required("seed-from");
  if (!arguments.has("frames")) throw UsageError("missing required option --frames");
  const int count = intOption(arguments, "frames", 600, 1, 10000000);
  const std::string out = arguments.required("out");
  const std::string type = lowerExtension(out);
  if (type != ".bvh" && type != ".amc" && type != ".csv")
    throw UsageError("--out must end in .bvh, .amc or .csv, got '" + out + "'");
  if (seedFrom.rfind("cmu35:", 0) != 0)
    throw UsageError("--seed-from must look like cmu35:35_01 or cmu35:35_01:40, got '" + seedFrom +
                     "'");
  std::string trial = seedFrom.substr(6);
  // An optional row to continue from: cmu35:35_01:40.
  int fromRow = -1;
  if (const size_t colon = trial.find(':'); colon != std::string::npos) {
    const std::string row = trial.substr(colon + 1);
    trial = trial.substr(0, colon);
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(row.c_str(), &end, 10);
    if (row.empty() || *end != '\0' || errno != 0 || value < 0 || value > 10000000)
      throw UsageError("--seed-from: the row after '" + trial +
                       ":' must be a whole number >= 0, got '" + row + "'");
    fromRow = static_cast<int>(value);
  }
  if (arguments.has("report")) {
    const fs::path reportParent = fs::path(arguments.required("report")).parent_path();
    std::error_code error;
    if (!reportParent.empty() && !fs::is_directory(reportParent, error))
      throw std::runtime_error(arguments.required("report") + ": the folder '" +
                               reportParent.string() + "' does not exist");
  }
  CrbmGenerationOptions options;
  options.seed = static_cast<std::uint64_t>(intOption(arguments, "seed", 1, 0, 2147483647));
  options.gibbsSteps = intOption(arguments, "gibbs", 30, 1, 100000);

  const ModelKind kind = modelKindOf(path);
  Crbm crbm;
  ConditionalDbn dbn;
  int seedLength = 0, inputs = 0;
  if (kind == ModelKind::Crbm) {
    crbm = loadCrbmFile(path);
    seedLength = crbm.order;
    inputs = crbm.inputDimension();
  } else {
    dbn = loadConditionalDbnFile(path);
    seedLength = dbn.seedLength();
    inputs = dbn.layer1.inputDimension();
  }
  if (inputs != kCmu35Gplvm59Columns)
    throw std::runtime_error(path + ": the model has " + std::to_string(inputs) +
                             " inputs, the cmu35 representation " +
                             std::to_string(kCmu35Gplvm59Columns));

  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  // The trial's 59-dim rows (train or test split) and its raw frames.
  Cmu35Trial found;
  try {
    found = findCmu35Trial(benchmark, rows, trial);
  } catch (const std::invalid_argument& error) {
    throw UsageError(std::string("--seed-from: ") + error.what());
  }
  const RowRange range = found.range;
  if (range.size() < seedLength)
    throw std::runtime_error("trial " + trial + " has " + std::to_string(range.size()) +
                             " frames, the model needs " + std::to_string(seedLength) +
                             " seed frames");
  if (fromRow < 0) fromRow = seedLength - 1;  // the trial's first seed rows
  if (fromRow >= range.size() || fromRow < seedLength - 1)
    throw UsageError("--seed-from: row " + std::to_string(fromRow) + " of " + trial +
                     " cannot seed the model: it needs " + std::to_string(seedLength) +
                     " rows ending there, and the trial has rows 0.." +
                     std::to_string(range.size() - 1));
  // The trial's rows up to the chosen one: the root is integrated through them, the model is
  // seeded with the last seedLength of them.
  const Eigen::MatrixXd preceding = found.split->values.middleRows(range.start, fromRow + 1);
  const Eigen::MatrixXd seed = preceding.bottomRows(seedLength);

  ProgressBar bar("generate");
  Eigen::MatrixXd generated = kind == ModelKind::Crbm
                                  ? generateCrbm(crbm, seed, count, options, &bar)
                                  : generateConditionalDbn(dbn, seed, count, options, &bar);
  bar.finish();
  if (!arguments.has("free-root"))
    motionlab::cli::plantFeet(benchmark, found, fromRow + 1, generated, std::cout);
  // Only the generated frames are written.
  writeCmu35Motion(out, benchmark, found, preceding, generated);
  std::cerr << "wrote " << count << " generated frames (seeded with rows "
            << fromRow - seedLength + 1 << ".." << fromRow << " of " << trial << ") to " << out
            << "\n";
  if (count < 2) {
    std::cout << "Range report     needs at least 2 generated frames\n";
    return 0;
  }
  const GenerationRangeReport report =
      generationRangeReport(rows.train.values, generated, rows.train.columnNames);
  const std::string table = formatGenerationRangeReport(report);
  std::cout << "Generated        " << count << " frames (" << number(count / 30.0, 1)
            << " s at 30 fps) from " << path << ", seeded with " << trial << "\n";
  if (arguments.has("report")) {
    const std::string reportPath = arguments.required("report");
    writeFileAtomically(reportPath, [&](std::ostream& file) { file << table; });
    std::cout << "Range report     " << reportPath << "\n";
  } else {
    std::cout << table;
  }
  std::cout << "Channels         " << report.frozen << " frozen, " << report.diverged
            << " diverged of " << report.channels.size() << "\n";
  // The physics and gait reports of the motion as written (FK of the file itself).
  motionlab::cli::reportGeneratedMotion(out, {arguments.has("detail"), arguments.has("physics")},
                                        std::cout);
  return 0;
}

// ---- reconstruct ------------------------------------------------------------------------

// A Gaussian-visible CRBM (or rbm) over the 59 cmu35 columns, or a runtime_error naming the file.
Crbm loadCmu35Crbm(const std::string& path) {
  Crbm crbm = loadCrbmFile(path);
  if (crbm.visible != VisibleUnits::Gaussian || crbm.inputDimension() != kCmu35Gplvm59Columns)
    throw std::runtime_error(path + ": the model has " + std::to_string(crbm.inputDimension()) +
                             " inputs, the cmu35 representation " +
                             std::to_string(kCmu35Gplvm59Columns));
  return crbm;
}

const char* const kReconstructUsage =
    "usage: motionlab-cli reconstruct --model CRBM_MODEL --data cmu35 --missing leg|body\n"
    "                                 --out PRED.csv [--iters N] [--gibbs] [--seed S]\n"
    "\n"
    "Reconstructs frames 63..124 of test trial 35_29 with the right leg (7 columns) or the upper\n"
    "body (30 columns) missing, with a CRBM (or rbm) model saved by 'train': frames are filled in\n"
    "time order, each conditioned on its already completed history, with the observed columns\n"
    "clamped (the CRBM row of 'reproduce cmu35'). Writes the predicted block in the GP models'\n"
    "format (a header naming the missing 59-dim columns, one row per frame 63..124, radians)\n"
    "and prints SC and RA.\n"
    "  --iters N   inference iterations per frame (default 30)\n"
    "  --gibbs     sample the hidden units in every iteration but the last (default: mean field)\n"
    "  --seed S    sampling seed for --gibbs (default 1)\n"
    "  --by-column each missing column's share of SC (constant offset and the rest)\n";

int reconstruct(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"model", "data", "missing", "out", "iters", "seed"},
                            {"gibbs", "by-column"});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  if (!arguments.has("data")) throw UsageError("missing required option --data");
  requireCmu35(arguments);
  const std::string block = arguments.choice("missing", {"leg", "body"});
  const std::string out = arguments.required("out");
  CrbmReconstructionOptions options;
  options.iterations = intOption(arguments, "iters", 30, 1, 1000000);
  options.meanField = !arguments.has("gibbs");
  options.seed = static_cast<std::uint64_t>(intOption(arguments, "seed", 1, 0, 2147483647));
  const fs::path parent = fs::path(out).parent_path();
  std::error_code error;
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw std::runtime_error(out + ": the folder '" + parent.string() + "' does not exist");
  ModelKind kind;
  try {
    kind = modelKindOf(path);
  } catch (const ParseError&) {
    std::error_code missing;
    if (!fs::is_regular_file(path, missing)) throw;  // "cannot open the file"
    throw ParseError(path, 1, "not a MotionLab CRBM, conditional-DBN or GP model file");
  }
  if (kind == ModelKind::Cdbn)
    throw std::runtime_error(path +
                             ": reconstruct needs a crbm or rbm model (conditional DBN files are "
                             "not supported)");
  const Crbm crbm = loadCmu35Crbm(path);
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  const Cmu35Problem problem{rows.train, rows.test, benchmark.taylorScale};
  const std::vector<int> columns = cmu35MissingColumns(block);
  const Eigen::MatrixXd filled =
      reconstructMissingCrbm(crbm, cmu35MaskedTest(problem, columns), options);
  const Cmu35BlockResult score = cmu35Score(problem, columns, filled);
  writeCmu35BlockPrediction(out, problem.test, columns, score.predicted);
  std::cout << std::fixed << "SC " << std::setprecision(4) << score.sc << "\nRA " << score.ra
            << "\n";
  if (arguments.has("by-column")) motionlab::cli::printColumnErrors(std::cout, score.columns);
  return 0;
}

// ---- predict ----------------------------------------------------------------------------

const char* const kPredictUsage =
    "usage: motionlab-cli predict --model CRBM_MODEL --data cmu35 [--split test|train]\n"
    "                             [--steps N] [--gibbs G]\n"
    "\n"
    "N-step-ahead prediction error of a CRBM (or rbm) model on the CMU-35 test trial 35_29\n"
    "(59-dim representation): from every frame with `order` frames of history and N frames\n"
    "ahead, the model predicts N frames in turn, each from its own earlier predictions (G\n"
    "mean-field iterations per frame, started from the last frame). Beside it, the two trivial\n"
    "baselines: repeat the last frame, and a linear autoregressive model of the same order\n"
    "fitted by least squares on the 31 training trials. Errors are mean squared errors per\n"
    "dimension in the model's z-scored units, one row per step.\n"
    "  --split S   test (default) or train (the training trials themselves)\n"
    "  --steps N   frames ahead (default 10)\n"
    "  --gibbs G   mean-field iterations per predicted frame (default 30)\n";

int predict(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"model", "data", "split", "steps", "gibbs"}, {});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  if (!arguments.has("data")) throw UsageError("missing required option --data");
  requireCmu35(arguments);
  const std::string split = arguments.choice("split", {"test", "train"}, "test");
  const int steps = intOption(arguments, "steps", 10, 1, 100000);
  CrbmGenerationOptions options;
  options.gibbsSteps = intOption(arguments, "gibbs", 30, 1, 100000);
  if (modelKindOf(path) == ModelKind::Cdbn)
    throw std::runtime_error(path + ": predict needs a crbm or rbm model");
  const Crbm crbm = loadCmu35Crbm(path);
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  const std::vector<Sequence> training = sequencesOf(rows.train);
  const std::vector<Sequence> test = split == "test" ? sequencesOf(rows.test) : training;
  PredictionErrors errors;
  try {
    errors = crbmPredictionErrors(crbm, training, test, steps, options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--steps ") + std::to_string(steps) + ": " + e.what());
  }
  std::cout << "Model            " << path << " (order " << crbm.order << ", " << crbm.hiddenCount()
            << " hidden)\n"
            << "Positions        " << errors.positions << " start frames of the " << split
            << " split, " << steps << " steps ahead, " << options.gibbsSteps
            << " mean-field iterations per frame\n"
            << "MSE per dimension (z-scored units)\n"
            << std::setw(6) << "step" << std::setw(12) << "crbm" << std::setw(14) << "repeat-last"
            << std::setw(12) << "linear-ar"
            << "\n";
  for (int s = 0; s < steps; ++s)
    std::cout << std::setw(6) << s + 1 << std::setw(12)
              << number(errors.crbm[static_cast<size_t>(s)]) << std::setw(14)
              << number(errors.repeatLast[static_cast<size_t>(s)]) << std::setw(12)
              << number(errors.linearAr[static_cast<size_t>(s)]) << "\n";
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };
  std::cout << std::setw(6) << "mean" << std::setw(12) << number(mean(errors.crbm)) << std::setw(14)
            << number(mean(errors.repeatLast)) << std::setw(12) << number(mean(errors.linearAr))
            << "\n";
  return 0;
}

}  // namespace

const bool kCrbmVerbsRegistered = registerVerbs({
    {"train", "train an RBM, CRBM or conditional DBN on cmu35 (contrastive divergence)",
     kTrainUsage, train},
    {"ais", "held-out log-likelihood of a CRBM by annealed importance sampling", kAisUsage, ais},
    {"generate", "generate motion from a CRBM / DBN model to BVH, AMC or CSV", kGenerateUsage,
     generate},
    // No `accepts`: the fallback for model files that are not GP models (verbs_gp.cpp accepts
    // those), so a damaged or foreign file gets the CRBM loader's message.
    {"reconstruct", "CMU-35 missing-data reconstruction with a saved CRBM", kReconstructUsage,
     reconstruct},
    {"predict", "N-step-ahead prediction error of a CRBM vs repeat-last and linear AR",
     kPredictUsage, predict},
});
