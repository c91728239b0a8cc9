// motionlab-cli verbs for the Gaussian-process family: train (gplvm, bgplvm, vgpds),
// reconstruct (the CMU-35 missing-data task with a saved model) and reproduce (the survey's
// Table 1, every method side by side with the published figures).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "arguments.h"
#include "bound_trace.h"
#include "column_errors.h"
#include "core/experiments/cmu35_experiment.h"
#include "core/gp/gp_latent_model.h"
#include "core/motion/rotation.h"
#include "core/physics/walk_gait.h"
#include "io/atomic_file.h"
#include "io/cmu35.h"
#include "io/cmu35_export.h"
#include "io/csv.h"
#include "io/gp_model_file.h"
#include "io/number_format.h"
#include "physics_summary.h"
#include "progress_bar.h"
#include "verbs.h"

namespace fs = std::filesystem;
using namespace motionlab;
using motionlab::cli::Arguments;
using motionlab::cli::plantFeet;
using motionlab::cli::ProgressBar;
using motionlab::cli::registerVerbs;
using motionlab::cli::reportGeneratedMotion;
using motionlab::cli::UsageError;

namespace {

const std::set<std::string> kGpModels = {"gplvm", "bgplvm", "vgpds"};

Cmu35Problem cmu35Problem() {
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  return Cmu35Problem{split.train, split.test, benchmark.taylorScale};
}

// The names of the training trials labelled "walk" (22 of the 31), in the split's order.
std::vector<std::string> cmu35WalkNames(const Cmu35Benchmark& benchmark,
                                        const Cmu35Gplvm59& train) {
  std::vector<std::string> names;
  for (const Sequence& walk : sequencesLabelled(train, benchmark.train, "walk"))
    names.push_back(walk.name);
  return names;
}

int integerOption(const Arguments& arguments, const std::string& name, int fallback, int low,
                  int high) {
  const double value = arguments.number(name, fallback);
  if (value != std::floor(value) || value < low || value > high)
    throw UsageError("--" + name + " " + arguments.value(name, "") + " must be an integer in [" +
                     std::to_string(low) + ", " + std::to_string(high) + "]");
  return static_cast<int>(value);
}

// ---- train ------------------------------------------------------------------------------

const char* const kTrainUsage =
    "usage: motionlab-cli train --model gplvm|bgplvm|vgpds --data cmu35 --out MODEL\n"
    "                           [--latent Q] [--inducing M] [--kernel K] [--time-kernel T]\n"
    "                           [--iters N] [--seed S] [--trace BOUND.csv] [--sequence-offsets]\n"
    "                           [--optimiser lbfgs|scg] [--trials all|walks] [--period P]\n"
    "\n"
    "Fits a GP latent variable model to the 2613 x 59 CMU-35 training matrix (31 sequences,\n"
    "time stamps 0.05 s apart restarting per sequence); progress on stderr, summary on stdout.\n"
    "  --latent Q        latent dimensions before ARD (default 9)\n"
    "  --inducing M      inducing points, 1 <= M <= 2613 (default 100)\n"
    "  --kernel K        mapping kernel: a sum of rbf, linear, bias, white (default rbf+white)\n"
    "  --time-kernel T   vgpds: rbf, matern32, matern52, periodic or rbf+periodic; bias and white\n"
    "                    are added (default rbf; rbf+periodic with --trials walks)\n"
    "  --period P        vgpds with a periodic time kernel: its starting period in time units\n"
    "                    (default 1 = 20 frames; with --trials walks the walks' mean stride,\n"
    "                    two steps at their cadence measured as `physics report` does: 1.59)\n"
    "  --trials T        all (default: the 31 training trials, Table 1's model) or walks (the\n"
    "                    22 training walks: a walk model for `sample`, whose draws continue\n"
    "                    the gait cycle)\n"
    "  --iters N         optimiser iterations (default 300; the first 50 hold beta fixed;\n"
    "                    reproduce cmu35 trains VGPDS for 2550, as the original demo did)\n"
    "  --seed S          seed of the inducing-point choice (default 1)\n"
    "  --trace F         the bound after every evaluation as CSV (evaluation, bound)\n"
    "  --sequence-offsets  also fit each training trial's own constant offset per column\n"
    "                    (random effects: y = f(x) + b_s + noise, b_s ~ N(0, v), v the spread\n"
    "                    of the trials' means), so the mapping models what the trials share;\n"
    "                    an extension, not the published models\n"
    "  --optimiser O     lbfgs (default) or scg, the scaled conjugate gradient the original\n"
    "                    toolboxes train with (two evaluations per iteration: ~2x the time)\n";

// The fitted training offsets against their prior: root mean square over trials and columns,
// in degrees (the CMU-35 columns are angles in radians).
std::string offsetSummary(const GpLatentModel& model) {
  const Eigen::MatrixXd offsets = model.trainingSequenceOffsets();
  const double fitted = std::sqrt(offsets.squaredNorm() / static_cast<double>(offsets.size()));
  const double prior = std::sqrt(model.sequenceOffsetPriorVariance().mean());
  std::ostringstream out;
  out << "trial offsets  " << offsets.rows() << " x " << offsets.cols() << ", rms "
      << std::setprecision(3) << radToDeg(fitted) << " deg (prior rms " << radToDeg(prior)
      << " deg)\n";
  return out.str();
}

int train(const std::vector<std::string>& args) {
  const Arguments arguments(args,
                            {"model", "data", "latent", "inducing", "kernel", "time-kernel",
                             "iters", "seed", "out", "trace", "optimiser", "trials", "period"},
                            {"sequence-offsets"});
  arguments.expectPositional(0, "");
  const std::string model = arguments.choice("model", {"gplvm", "bgplvm", "vgpds"});
  if (arguments.required("data") != "cmu35")
    throw UsageError("--data: the GP models train on 'cmu35'");
  const std::string out = arguments.required("out");
  GpTrainingOptions options;
  options.kind = parseLatentModelKind(model);
  options.latentDim = integerOption(arguments, "latent", 9, 1, 100);
  options.inducing = integerOption(arguments, "inducing", 100, 1, 1000000);
  options.kernel = arguments.value("kernel", "rbf+white");
  const std::string trials = arguments.choice("trials", {"all", "walks"}, "all");
  // A walk model continues a gait cycle: its time kernel has a periodic part by default.
  options.timeKernel = vgpdsTimeKernel(arguments.choice(
      "time-kernel", vgpdsTimeKernelChoices(), trials == "walks" ? "rbf+periodic" : "rbf"));
  options.iterations = integerOption(arguments, "iters", 300, 0, 1000000);
  options.fixedBetaIterations = std::min(50, options.iterations / 2);
  options.seed = static_cast<unsigned>(integerOption(arguments, "seed", 1, 0, 2147483647));
  options.sequenceOffsets = arguments.has("sequence-offsets");
  options.optimiser =
      parseOptimiserMethod(arguments.choice("optimiser", {"lbfgs", "scg"}, "lbfgs"));
  const bool periodic = options.kind == LatentModelKind::Vgpds &&
                        options.timeKernel.find("periodic") != std::string::npos;
  if (arguments.has("period")) {
    if (!periodic)
      throw UsageError("--period applies to a vgpds model with a periodic time kernel");
    options.timePeriod = arguments.number("period", 0.0);
    if (!(options.timePeriod > 0) || !std::isfinite(options.timePeriod))
      throw UsageError("--period must be a positive number of time units, got '" +
                       arguments.required("period") + "'");
  }
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59 allRows = cmu35Gplvm59Split(benchmark.train, benchmark.test).train;
  const Cmu35Gplvm59 rows =
      trials == "all" ? allRows : rowsOfSequences(allRows, cmu35WalkNames(benchmark, allRows));
  if (periodic && trials == "walks" && !arguments.has("period")) {
    // The walks' own stride: two steps at their mean cadence, in rows (30 per second) times
    // the time step per row. Started at the kernel's 1 (20 rows) the period stays near it and
    // the model switches its periodic part off (docs/BENCHMARKS.md, gait).
    options.timePeriod =
        strideTimePeriod(motionlab::cli::cmu35WalkCadence(), 30.0, rows.times(1) - rows.times(0));
  }
  std::unique_ptr<GpLatentModel> trained;
  try {
    trained = std::make_unique<GpLatentModel>(rows.values, rows.ranges, rows.times, options);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());  // an impossible option, named by the model
  }
  ProgressBar bar("train " + model);
  const FitReport report = trained->fit(&bar);
  bar.finish();
  std::ostringstream description;
  description << "cmu35 " << model << " Q=" << options.latentDim << " M=" << options.inducing
              << " kernel " << options.kernel
              << (options.kind == LatentModelKind::Vgpds ? " time " + options.timeKernel : "")
              << " iters " << options.iterations << " seed " << options.seed
              << (options.sequenceOffsets ? " sequence-offsets" : "")
              << (trials == "walks" ? " trials walks" : "")
              << (options.timePeriod > 0 ? " period " + formatShortest(options.timePeriod) : "")
              << (options.optimiser != OptimiserMethod::Lbfgs
                      ? " optimiser " + optimiserMethodName(options.optimiser)
                      : "");
  saveGpModelFile(out, *trained, description.str());
  const std::string trace = arguments.value("trace", "");
  if (!trace.empty()) motionlab::cli::writeBoundTraceCsv(trace, report.boundTrace);
  const Eigen::VectorXd ard = trained->ardWeights();
  std::cout << "model          " << description.str() << "\n"
            << "iterations     " << report.iterations << " (" << report.evaluations
            << " evaluations, stop: " << report.stopReason << ")\n"
            << "bound          " << std::setprecision(10) << report.finalBound << "\n"
            << "noise          beta " << std::setprecision(6) << trained->noisePrecision()
            << " (noise variance " << 1.0 / trained->noisePrecision() << ")\n"
            << "ARD weights   ";
  for (Eigen::Index q = 0; q < ard.size(); ++q) std::cout << " " << std::setprecision(4) << ard(q);
  std::cout << "\nactive dims    " << trained->activeDimensions().size() << " of "
            << options.latentDim << "\n"
            << (options.sequenceOffsets ? offsetSummary(*trained) : "") << "seconds        "
            << std::fixed << std::setprecision(1) << report.seconds << "\n"
            << "saved          " << out << "\n";
  for (const std::string& warning : report.warnings) std::cerr << "warning: " << warning << "\n";
  return 0;
}

// ---- reconstruct ------------------------------------------------------------------------

const char* const kReconstructUsage =
    "usage: motionlab-cli reconstruct --model MODEL --data cmu35 --missing leg|body --out "
    "PRED.csv\n"
    "                                 [--variant joint|decoupled] [--iters N] "
    "[--sequence-offset]\n"
    "\n"
    "Reconstructs frames 63..124 of test trial 35_29 with the right leg (7 columns) or the upper\n"
    "body (30 columns) missing, with a model saved by 'train'. Writes the predicted block (a "
    "header\n"
    "naming the 59-dim columns, one row per frame, radians) and prints SC and RA.\n"
    "  --variant joint   optimise the test block's variational parameters on the joint bound with\n"
    "                    the training part fixed (default)\n"
    "  --variant decoupled\n"
    "                    q(X) q(X*): fit the test block to its observed entries under the trained\n"
    "                    posterior (faster: nothing of the training size is recomputed)\n"
    "  --iters N         test-time optimiser iterations (default 150; 0 = the start: each frame\n"
    "                    at the latent point of its nearest training frame on the present\n"
    "                    columns, for VGPDS smoothed in time by the temporal prior)\n"
    "  --sequence-offset also fit the test trial's own constant offset per column (its\n"
    "                    posture, say: y = f(x) + b + noise, b ~ N(0, v), v the spread of the\n"
    "                    training trials' means), seen in the frames that observe a column and\n"
    "                    added where it is missing; not in the published protocol\n"
    "  --by-column       also print each missing column's share of SC, split into a constant\n"
    "                    offset over the frames and the rest\n";

int reconstruct(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"model", "data", "missing", "variant", "iters", "out"},
                            {"by-column", "sequence-offset"});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  if (arguments.required("data") != "cmu35")
    throw UsageError("--data: the reconstruction task is defined on 'cmu35'");
  const std::string block = arguments.choice("missing", {"leg", "body"});
  const ReconstructionVariant variant =
      parseReconstructionVariant(arguments.choice("variant", {"joint", "decoupled"}, "joint"));
  const int iterations = integerOption(arguments, "iters", 150, 0, 1000000);
  const std::string out = arguments.required("out");
  const GpLatentModel model = loadGpModelFile(path);
  const Cmu35Problem problem = cmu35Problem();
  if (model.outputDim() != 59)
    throw UsageError("model '" + path + "' has " + std::to_string(model.outputDim()) +
                     " outputs, cmu35 needs 59");
  const std::vector<int> columns = cmu35MissingColumns(block);
  ProgressBar bar("reconstruct " + block);
  const bool fitOffset = arguments.has("sequence-offset");
  const Reconstruction r = model.reconstruct(cmu35MaskedTest(problem, columns), problem.test.times,
                                             iterations, &bar, {variant, fitOffset});
  bar.finish();
  const Cmu35BlockResult score = cmu35Score(problem, columns, r.filled);
  writeCmu35BlockPrediction(out, problem.test, columns, score.predicted);
  std::cout << std::fixed << "SC " << std::setprecision(4) << score.sc << "\nRA " << score.ra
            << "\nobjective " << std::setprecision(3) << r.report.finalBound << " after "
            << r.report.iterations << " iterations (stop: " << r.report.stopReason << ")\n";
  if (fitOffset) {
    // The largest fitted offsets among the missing columns, in degrees.
    std::vector<int> order(columns);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return std::abs(r.sequenceOffset(a)) > std::abs(r.sequenceOffset(b));
    });
    std::cout << "sequence offset (missing columns, largest first, degrees):";
    for (size_t k = 0; k < std::min<size_t>(5, order.size()); ++k)
      std::cout << " " << problem.test.columnNames[static_cast<size_t>(order[k])] << " "
                << std::setprecision(2) << radToDeg(r.sequenceOffset(order[k]));
    std::cout << "\n";
  }
  if (arguments.has("by-column")) motionlab::cli::printColumnErrors(std::cout, score.columns);
  return 0;
}

// ---- sample -----------------------------------------------------------------------------

const char* const kSampleUsage =
    "usage: motionlab-cli sample --model VGPDS_MODEL --data cmu35 --sequence TRIAL --out "
    "FILE.bvh|.amc|.csv\n"
    "                            [--frames N] [--from continue|start] [--seed S]\n"
    "                            [--white-noise] [--free-root] [--detail] [--physics]\n"
    "\n"
    "Draws a new sequence from a VGPDS model trained on cmu35: one joint sample of the latent\n"
    "trajectories from the temporal posterior of training trial TRIAL (e.g. 35_01), mapped\n"
    "through the predictive mean of the 59 outputs, written on the subject-35 skeleton.\n"
    "A walk model (`train --model vgpds --data cmu35 --trials walks`: the 22 walks, a\n"
    "periodic time kernel) keeps walking; the 31-trial model's RBF prior wanders off the gait\n"
    "within a few seconds (docs/BENCHMARKS.md, gait).\n"
    "  --frames N        frames to draw (default 600, 20 s at 30 fps)\n"
    "  --from continue   time stamps after the trial's last frame: the sequence continues it\n"
    "                    (default; far beyond the data the draw follows the temporal prior)\n"
    "  --from start      time stamps from the trial's first frame: a variation of the trial\n"
    "  --seed S          random seed (default 1); the same seed gives the same file\n"
    "  --white-noise     draw the latent paths with the time kernel's white term (independent\n"
    "                    noise on every frame: jitter); by default only their smooth part\n"
    "  --free-root       keep the model's root steps (by default the root's ground-plane\n"
    "                    step follows the foot on the floor, as `generate` does)\n"
    "  --detail          the high band of the CMU-35 training walks instead of the draw's own\n"
    "                    (as `generate --detail`), before --physics\n"
    "  --physics         clean the motion up before it is written (as `physics fix`)\n"
    "Then prints the physics and gait reports of the written motion (`physics report`).\n";

int sample(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"model", "data", "sequence", "frames", "from", "seed", "out"},
                            {"white-noise", "free-root", "physics", "detail"});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  if (arguments.required("data") != "cmu35")
    throw UsageError("--data: sampling is available for models trained on 'cmu35'");
  const std::string trialName = arguments.required("sequence");
  const int frames = integerOption(arguments, "frames", 600, 1, 100000);
  const std::string from = arguments.choice("from", {"continue", "start"}, "continue");
  const int seed = integerOption(arguments, "seed", 1, 0, 2147483647);
  const std::string out = arguments.required("out");
  const std::string type = fs::path(out).extension().string();
  if (type != ".bvh" && type != ".amc" && type != ".csv")
    throw UsageError("--out must end in .bvh, .amc or .csv, got '" + out + "'");

  const GpLatentModel model = loadGpModelFile(path);
  if (model.kind() != LatentModelKind::Vgpds)
    throw UsageError("model '" + path + "' is a " + latentModelName(model.kind()) +
                     " model: sampling a sequence needs the dynamics of a vgpds model");
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split split = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  // The rows the model was trained on: all 31 training trials, or the 22 walks
  // (`train --trials walks`).
  const Cmu35Gplvm59 walks = rowsOfSequences(split.train, cmu35WalkNames(benchmark, split.train));
  auto trainedOn = [&](const Cmu35Gplvm59& rows) {
    return model.outputDim() == kCmu35Gplvm59Columns &&
           model.sequences().size() == rows.ranges.size() && model.rows() == rows.values.rows();
  };
  if (!trainedOn(split.train) && !trainedOn(walks))
    throw UsageError(
        "model '" + path + "' was not trained on the cmu35 training split or its walks (" +
        std::to_string(model.sequences().size()) + " sequences, " + std::to_string(model.rows()) +
        " x " + std::to_string(model.outputDim()) + ")");
  const Cmu35Gplvm59& rows = trainedOn(split.train) ? split.train : walks;
  Cmu35Trial trial;
  try {
    trial = findCmu35Trial(benchmark, split, trialName);
  } catch (const std::invalid_argument& error) {
    throw UsageError(std::string("--sequence: ") + error.what());
  }
  if (trial.split != &split.train)
    throw UsageError(
        "--sequence " + trialName +
        " is a test trial: the model has a temporal posterior for training trials only");

  const auto named = std::find(rows.sequenceNames.begin(), rows.sequenceNames.end(), trialName);
  if (named == rows.sequenceNames.end())
    throw UsageError("--sequence " + trialName + " is not one of the walks model '" + path +
                     "' was trained on");
  const size_t index = static_cast<size_t>(named - rows.sequenceNames.begin());
  const RowRange range = model.sequences()[index];
  const Eigen::VectorXd trialTimes = model.times().segment(range.start, range.size());
  const double step = range.size() > 1 ? trialTimes(1) - trialTimes(0) : 0.05;
  const double first =
      from == "continue" ? trialTimes(trialTimes.size() - 1) + step : trialTimes(0);
  const Eigen::VectorXd times =
      Eigen::VectorXd::LinSpaced(frames, first, first + step * (frames - 1));
  GpLatentModel::SampledSequence drawn =
      model.sampleSequence(index, times, static_cast<std::uint64_t>(seed),
                           arguments.has("white-noise") ? TemporalPrior::Draw::WithWhiteNoise
                                                        : TemporalPrior::Draw::Smooth);
  const Eigen::MatrixXd preceding =
      from == "continue" ? Eigen::MatrixXd(rows.values.middleRows(range.start, range.size()))
                         : Eigen::MatrixXd();
  if (!arguments.has("free-root"))
    plantFeet(benchmark, trial, static_cast<int>(preceding.rows()), drawn.frames, std::cout);
  writeCmu35Motion(out, benchmark, trial, preceding, drawn.frames);
  std::cout << "sampled        " << frames << " frames of " << trialName << " ("
            << (from == "continue" ? "continuing after its last frame" : "from its first frame")
            << ", seed " << seed << ")\n"
            << "latent range  ";
  for (int q : model.activeDimensions())
    std::cout << " x" << q << " [" << std::setprecision(3) << drawn.latent.col(q).minCoeff() << ", "
              << drawn.latent.col(q).maxCoeff() << "]";
  std::cout << "\nwrote          " << out << "\n";
  if (&rows == &split.train)
    std::cout << "note           this model was trained on all 31 trials (walks and jogs): its\n"
                 "               draws lose the gait within a few seconds (docs/BENCHMARKS.md);\n"
                 "               `train --model vgpds --data cmu35 --trials walks` makes a walk\n"
                 "               model whose draws keep walking\n";
  reportGeneratedMotion(out, {arguments.has("detail"), arguments.has("physics")}, std::cout);
  return 0;
}

// ---- reproduce --------------------------------------------------------------------------

const char* const kReproduceUsage =
    "usage: motionlab-cli reproduce cmu35 [--methods LIST] [--quick] [--seeds LIST] [--json "
    "OUT.json]\n"
    "                                     [--predictions DIR] [--sequence-offset]\n"
    "                                     [--training-offsets] [--optimiser lbfgs|scg]\n"
    "\n"
    "Runs the survey's Table 1 experiment end to end and prints it beside the published figures:\n"
    "methods x (L SC, L RA, B SC, B RA), the latent dimensions ARD kept and the seconds each "
    "took.\n"
    "Training: VGPDS 2550 iterations (the original demo's 50 with beta fixed + 2500), the other\n"
    "GP rows 300; 150 test-time iterations per block. All methods take ~9 minutes on 2 cores.\n"
    "  --methods LIST    comma-separated, from nn, nn-scaled, gplvm3, gplvm4, gplvm5, bgplvm,\n"
    "                    vgpds-rbf, vgpds-matern, crbm (default: all)\n"
    "  --quick           short runs for tests (GP rows 200 + 50 iterations; not the real figures)\n"
    "  --seeds LIST      comma-separated seeds; with several, each figure is mean +- half-range\n"
    "  --json F          the results as JSON\n"
    "  --predictions D   each method's predictions as D/<method>_<leg|body>.csv (reconstruct "
    "format)\n"
    "  --sequence-offset the GP rows also fit the test trial's own offset per column (see\n"
    "                    'reconstruct --help'); an extension, not the published protocol\n"
    "  --training-offsets the GP rows train with each training trial's own offset (see\n"
    "                    'train --help', --sequence-offsets); an extension, not the published\n"
    "                    models\n"
    "  --optimiser O     the GP rows' training optimiser: lbfgs (default) or scg, the original\n"
    "                    toolboxes' scaled conjugate gradient (the VGPDS rows take ~2x longer)\n";

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

struct Spread {
  double mean = 0, low = 0, high = 0;
};
Spread spreadOf(const std::vector<double>& values) {
  Spread s;
  s.low = *std::min_element(values.begin(), values.end());
  s.high = *std::max_element(values.begin(), values.end());
  for (double v : values) s.mean += v / static_cast<double>(values.size());
  return s;
}

std::string cell(const Spread& s, int precision) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(precision) << s.mean;
  if (s.high > s.low) text << "±" << std::setprecision(precision) << 0.5 * (s.high - s.low);
  return text.str();
}

int reproduce(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"methods", "seeds", "json", "predictions", "optimiser"},
                            {"quick", "sequence-offset", "training-offsets"});
  arguments.expectPositional(1, "benchmark name (cmu35)");
  if (arguments.positional()[0] != "cmu35") throw UsageError("the only benchmark is 'cmu35'");
  const auto& methods = cmu35Methods();
  std::vector<std::string> chosen;
  if (arguments.has("methods")) {
    chosen = splitList(arguments.required("methods"));
    for (const std::string& name : chosen)
      if (!methods.count(name)) {
        std::string list;
        for (const auto& [known, unused] : methods) list += (list.empty() ? "" : ", ") + known;
        throw UsageError("unknown method '" + name + "' (known: " + list + ")");
      }
  } else {
    for (const std::string name : {"nn", "nn-scaled", "gplvm3", "gplvm4", "gplvm5", "bgplvm",
                                   "vgpds-rbf", "vgpds-matern", "crbm"})
      chosen.push_back(name);
  }
  std::vector<unsigned> seeds;
  for (const std::string& item : splitList(arguments.value("seeds", "1"))) {
    char* end = nullptr;
    const long value = std::strtol(item.c_str(), &end, 10);
    if (*end != '\0' || value < 0) throw UsageError("--seeds: '" + item + "' is not a seed");
    seeds.push_back(static_cast<unsigned>(value));
  }
  if (seeds.empty()) throw UsageError("--seeds needs at least one seed");
  const std::string predictions = arguments.value("predictions", "");
  if (!predictions.empty()) {
    std::error_code error;
    fs::create_directories(predictions, error);
    if (error) throw std::runtime_error(predictions + ": cannot create folder: " + error.message());
  }
  const Cmu35Problem problem = cmu35Problem();
  Cmu35RunOptions options;
  options.quick = arguments.has("quick");
  options.sequenceOffset = arguments.has("sequence-offset");
  options.trainingOffsets = arguments.has("training-offsets");
  options.optimiser =
      parseOptimiserMethod(arguments.choice("optimiser", {"lbfgs", "scg"}, "lbfgs"));

  std::ostringstream table, json;
  table << std::left << std::setw(14) << "method" << std::right << std::setw(16) << "L SC"
        << std::setw(16) << "L RA" << std::setw(16) << "B SC" << std::setw(16) << "B RA"
        << std::setw(8) << "ARD" << std::setw(9) << "seconds"
        << "   published (L SC, L RA, B SC, B RA; ARD)\n";
  json << "{\n  \"benchmark\": \"cmu35\",\n  \"quick\": " << (options.quick ? "true" : "false")
       << ",\n  \"sequenceOffset\": " << (options.sequenceOffset ? "true" : "false")
       << ",\n  \"trainingOffsets\": " << (options.trainingOffsets ? "true" : "false")
       << ",\n  \"optimiser\": \"" << optimiserMethodName(options.optimiser) << "\""
       << ",\n  \"methods\": [";
  for (size_t m = 0; m < chosen.size(); ++m) {
    const std::string& name = chosen[m];
    std::vector<double> legSc, legRa, bodySc, bodyRa, seconds;
    std::string ard = "-";
    // The nearest-neighbour rows are deterministic: one run is enough.
    const bool seeded = name.rfind("nn", 0) != 0;
    for (unsigned seed : seeded ? seeds : std::vector<unsigned>{seeds.front()}) {
      options.seed = seed;
      ProgressBar bar(name + " (seed " + std::to_string(seed) + ")");
      const Cmu35MethodResult r = methods.at(name)(problem, options, &bar);
      bar.finish();
      legSc.push_back(r.leg.sc);
      legRa.push_back(r.leg.ra);
      bodySc.push_back(r.body.sc);
      bodyRa.push_back(r.body.ra);
      seconds.push_back(r.seconds);
      if (r.latentDim > 0)
        ard = std::to_string(r.activeDims.size()) + "/" + std::to_string(r.latentDim);
      if (!predictions.empty()) {
        const std::string stem =
            predictions + "/" + name + (seeds.size() > 1 ? "_seed" + std::to_string(seed) : "");
        writeCmu35BlockPrediction(stem + "_leg.csv", problem.test, cmu35MissingColumns("leg"),
                                  r.leg.predicted);
        writeCmu35BlockPrediction(stem + "_body.csv", problem.test, cmu35MissingColumns("body"),
                                  r.body.predicted);
      }
    }
    const auto published = cmu35PublishedFigures().find(name);
    table << std::left << std::setw(14) << name << std::right << std::setw(16)
          << cell(spreadOf(legSc), 3) << std::setw(16) << cell(spreadOf(legRa), 3) << std::setw(16)
          << cell(spreadOf(bodySc), 3) << std::setw(16) << cell(spreadOf(bodyRa), 3) << std::setw(8)
          << ard << std::setw(9) << std::fixed << std::setprecision(1) << spreadOf(seconds).mean;
    if (published != cmu35PublishedFigures().end()) {
      const Cmu35Published& p = published->second;
      table << "   " << p.legSc << ", " << p.legRa << ", " << p.bodySc << ", " << p.bodyRa
            << (p.keptDims.empty() ? "" : "; " + p.keptDims);
    } else {
      table << "   (no published row)";
    }
    table << "\n";
    auto list = [](const std::vector<double>& values) {
      std::string text = "[";
      for (size_t i = 0; i < values.size(); ++i)
        text += (i ? ", " : "") + formatShortest(values[i]);
      return text + "]";
    };
    json << (m ? "," : "") << "\n    {\"method\": \"" << name << "\", \"legSC\": " << list(legSc)
         << ", \"legRA\": " << list(legRa) << ", \"bodySC\": " << list(bodySc)
         << ", \"bodyRA\": " << list(bodyRa) << ", \"ard\": \"" << ard
         << "\", \"seconds\": " << list(seconds) << "}";
    std::cerr << name << " done\n";
  }
  json << "\n  ]\n}\n";
  std::cout << "CMU-35 missing-data reconstruction (frames 63-124 of 35_29), SC: Taylor "
               "scaled-space error, "
               "RA: RMS angle error (degrees)"
            << (options.quick ? " -- QUICK RUN, not the real figures" : "") << "\n"
            << (options.sequenceOffset
                    ? "GP rows with the test trial's own offset per column fitted "
                      "(--sequence-offset; not the published protocol)\n"
                    : "")
            << (options.trainingOffsets
                    ? "GP rows trained with each training trial's own offset per column "
                      "(--training-offsets; not the published models)\n"
                    : "")
            << (options.optimiser != OptimiserMethod::Lbfgs
                    ? "GP rows trained with " + optimiserMethodName(options.optimiser) +
                          " (--optimiser) instead of L-BFGS\n"
                    : "")
            << table.str();
  if (arguments.has("json")) {
    const std::string text = json.str();
    writeFileAtomically(arguments.required("json"), [&](std::ostream& out) { out << text; });
  }
  return 0;
}

// A GP model on anything but a video (verbs_video.cpp trains on --data video:PATH).
bool isGpModelRequest(const std::vector<std::string>& args) {
  return kGpModels.count(motionlab::cli::optionValue(args, "model")) > 0 &&
         motionlab::cli::optionValue(args, "data").rfind("video:", 0) != 0;
}

// A saved GP model file starts with its magic word.
bool isGpModelFile(const std::vector<std::string>& args) {
  std::ifstream in(motionlab::cli::optionValue(args, "model"));
  std::string magic;
  in >> magic;
  return magic == "motionlab-gp-model";
}

}  // namespace

const bool kGpVerbsRegistered = registerVerbs({
    {"train", "train a GP model (gplvm, bgplvm, vgpds) on cmu35", kTrainUsage, train,
     isGpModelRequest},
    {"reconstruct", "CMU-35 missing-data reconstruction with a saved GP model", kReconstructUsage,
     reconstruct, isGpModelFile},
    {"reproduce", "the survey's Table 1 on cmu35, side by side with the published figures",
     kReproduceUsage, reproduce},
    {"sample", "draw a new motion sequence from a VGPDS model (continue or vary a trial)",
     kSampleUsage, sample},
});
