// Gait benchmark (issue 16, not run by ctest): do generated walks walk like the data?
// Built by: ninja motionlab_bench_gait
//
//   motionlab_bench_gait [--model crbm|cdbn] [--data walks|all] [--order n] [--hidden H]
//                        [--epochs E] [--lr LR] [--ar-scale F] [--cd k] [--batch B]
//                        [--weight-decay W] [--momentum M] [--sample-visibles 0|1]
//                        [--method cd|pcd|fpcd]
//                        [--gibbs G] [--noise S] [--frames N] [--seeds 1,2,3]
//                        [--train-seeds same|1] [--model-file F] [--select-every K]
//                        [--planted-root 0|1]
//
// Trains a CRBM (or a two-layer conditional DBN, both layers with the same settings) on the
// CMU-35 training walks (or all 31 training trials) in the 59-dim representation, generates
// N frames (default 600, 20 s at 30 fps) seeded with 35_01 for each seed, turns them into the
// 62 raw channels (root integrated from 35_01's first frame, as `generate` writes them) and
// prints the gait report of the last 10 s (root speed, cadence, step length, knee range)
// against the mean of the 22 training walks, the relative differences, whether all four are
// within 25%, and the root speed per 2 s window (to see a walk slowing down). Unset options
// are the `train` / `generate` defaults. --train-seeds same (default) trains one model per
// seed with that seed; 1 trains once with seed 1 and generates with every seed. --model-file
// (CRBM, with --train-seeds 1): load the model from F when it exists, else train and save it.
// --select-every K (CRBM): train in chunks of K epochs (momentum restarts each chunk) up to E
// and keep the checkpoint whose 20 s rollout from 35_01 has per-channel standard deviations
// (second half) closest to the training walks' within-trial ones (mean |log ratio|).
// --planted-root 1: generate with core/physics/planted_root.h (the root steps with the planted
// foot, inside generation).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/motion/cmu35_representation.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/physics_report.h"
#include "core/physics/planted_root.h"
#include "core/physics/walk_gait.h"
#include "core/rbm/conditional_dbn.h"
#include "core/rbm/crbm.h"
#include "core/rbm/crbm_selection.h"
#include "io/cmu35.h"
#include "io/crbm_file.h"

using namespace motionlab;

namespace {

struct Settings {
  std::string model = "crbm", data = "walks", trainSeeds = "same", modelFile;
  int order = 6, hidden = 150, frames = 600, selectEvery = 0;  // `train`'s defaults
  int plantedRoot = 0;
  int epochs2 = 0, select2 = 1;  // conditional DBN layer 2: epochs (0: as layer 1), selection  //
                                 // 1: inside generation, 2: after it (the model never sees it)
  CdTrainingOptions training;
  CrbmGenerationOptions generation;
  std::vector<int> seeds{1, 2, 3};
};

Settings parse(int argc, char** argv) {
  Settings s;
  s.training.epochs = 200;  // `train`'s default
  for (int i = 1; i < argc; ++i) {
    const std::string name = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument("option " + name + " needs a value");
    const std::string value = argv[++i];
    if (name == "--model")
      s.model = value;
    else if (name == "--data")
      s.data = value;
    else if (name == "--order")
      s.order = std::stoi(value);
    else if (name == "--hidden")
      s.hidden = std::stoi(value);
    else if (name == "--epochs")
      s.training.epochs = std::stoi(value);
    else if (name == "--lr")
      s.training.learningRate = std::stod(value);
    else if (name == "--ar-scale")
      s.training.autoregressiveLearningRateScale = std::stod(value);
    else if (name == "--cd")
      s.training.cdSteps = std::stoi(value);
    else if (name == "--batch")
      s.training.batchSize = std::stoi(value);
    else if (name == "--weight-decay")
      s.training.weightDecay = std::stod(value);
    else if (name == "--momentum")
      s.training.finalMomentum = std::stod(value);
    else if (name == "--sample-visibles")
      s.training.sampleVisibles = value == "1";
    else if (name == "--method")
      s.training.method = cdMethodFromString(value);
    else if (name == "--gibbs")
      s.generation.gibbsSteps = std::stoi(value);
    else if (name == "--noise")
      s.generation.initialNoise = std::stod(value);
    else if (name == "--frames")
      s.frames = std::stoi(value);
    else if (name == "--train-seeds")
      s.trainSeeds = value;
    else if (name == "--planted-root")
      s.plantedRoot = std::stoi(value);
    else if (name == "--epochs2")
      s.epochs2 = std::stoi(value);
    else if (name == "--select2")
      s.select2 = std::stoi(value);
    else if (name == "--select-every")
      s.selectEvery = std::stoi(value);
    else if (name == "--model-file")
      s.modelFile = value;
    else if (name == "--seeds") {
      s.seeds.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) s.seeds.push_back(std::stoi(item));
    } else {
      throw std::invalid_argument("unknown option " + name);
    }
  }
  if (s.model != "crbm" && s.model != "cdbn") throw std::invalid_argument("--model crbm|cdbn");
  if (s.data != "walks" && s.data != "all") throw std::invalid_argument("--data walks|all");
  return s;
}

// Over the last `frames` frames of each foot: the share of frames with the sole below h_c
// (5 cm) and the mean horizontal ball speed in those frames (m/s).
std::string lowFootSummary(const std::array<FootTrack, 2>& tracks, int frames) {
  std::ostringstream out;
  for (size_t side = 0; side < 2; ++side) {
    const FootTrack& t = tracks[side];
    const Eigen::Index n = t.height.size(), first = std::max<Eigen::Index>(0, n - frames);
    int low = 0;
    double speed = 0.0;
    for (Eigen::Index f = first; f < n; ++f)
      if (t.height(f) < 0.05) {
        ++low;
        speed += t.speed(f);
      }
    out << (side == 0 ? "L" : " R") << " low " << static_cast<int>(100.0 * low / (n - first))
        << "% at " << (low ? speed / low : 0.0) << " m/s";
  }
  return out.str();
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Settings settings = parse(argc, argv);
    const Cmu35Benchmark benchmark = loadCmu35();
    const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
    const double unit = asfLengthToMetres(benchmark.skeleton);

    // Training sequences (59-dim rows) and the reference: the training walks' last 10 s.
    std::vector<GaitMeasures> walks;
    for (const Sequence& raw : benchmark.train)
      if (!raw.labels.empty() && raw.labels.front() == "walk")
        walks.push_back(
            gaitOfMotion(PhysicsMotion{benchmark.skeleton, raw.frames, 30.0, unit, ""}).tail);
    const std::vector<Sequence> training =
        settings.data == "all" ? sequencesOf(rows.train)
                               : sequencesLabelled(rows.train, benchmark.train, "walk");
    const GaitReference reference = gaitReference(walks);
    std::printf(
        "reference: %d training walks, mean speed %.2f m/s, cadence %.1f /min, step %.2f m, "
        "knee %.1f deg\n",
        reference.walks, reference.rootSpeed.mean, reference.cadence.mean,
        reference.stepLength.mean, reference.kneeRange.mean);
    std::printf(
        "settings: %s on %s (%zu trials), order %d, %d hidden, CD-%d, %d epochs, lr %g, "
        "ar-scale %g, batch %d; %d Gibbs steps, noise %g, %d frames\n",
        settings.model.c_str(), settings.data.c_str(), training.size(), settings.order,
        settings.hidden, settings.training.cdSteps, settings.training.epochs,
        settings.training.learningRate, settings.training.autoregressiveLearningRateScale,
        settings.training.batchSize, settings.generation.gibbsSteps,
        settings.generation.initialNoise, settings.frames);

    // The seed trial 35_01: its first rows and the root state before them.
    const Sequence& seedRaw = benchmark.train.front();
    const Eigen::MatrixXd seedRows = rows.train.values.topRows(rows.train.ranges.front().size());
    const std::vector<std::string>& names = cmu35RawChannelNames();
    auto channel = [&](const std::string& name) {
      for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<Eigen::Index>(i);
      throw std::logic_error("no channel " + name);
    };
    const Cmu35RootState initial{seedRaw.frames(0, channel("root.TX")),
                                 seedRaw.frames(0, channel("root.TZ")),
                                 seedRaw.frames(0, channel("root.RY"))};

    {
      // The pipeline on real rows: 35_01 through the 59-dim round trip, measured the same way.
      Eigen::MatrixXd realRows = seedRows;
      if (settings.plantedRoot != 0) {
        PlantedRoot planted(benchmark.skeleton, unit, rows.train.constantChannelValues, initial,
                            seedRows, 1);
        for (Eigen::Index t = 1; t < realRows.rows(); ++t) planted.correct(realRows.row(t));
        std::printf("35_01 with the planted root: mean shift %.1f mm per frame\n",
                    1000 * planted.meanShiftMetres());
      }
      const Eigen::MatrixXd raw = fromGplvm59(realRows, rows.train.constantChannelValues, initial);
      const PhysicsMotion motion{benchmark.skeleton, raw, 30.0, unit, ""};
      std::array<FootTrack, 2> tracks;
      const PhysicsReport physics = physicsReport(motion, PhysicsReportOptions{}, &tracks);
      const GaitMeasures m = gaitOfMotion(motion, tracks).tail;
      std::printf(
          "35_01 rows round trip: speed %.2f cadence %.1f step %.2f knee %.1f hip %.1f, "
          "skating ratio %.2f, float %.1f mm, feet %s\n",
          m.rootSpeed, m.cadence, m.stepLength, m.kneeRange, m.hipRange, physics.skatingRatio,
          physics.floatMean, lowFootSummary(tracks, 300).c_str());
    }

    Crbm crbm;
    ConditionalDbn dbn;
    int passed = 0;
    for (size_t i = 0; i < settings.seeds.size(); ++i) {
      const int seed = settings.seeds[i];
      if (i == 0 || settings.trainSeeds == "same") {
        CdTrainingOptions options = settings.training;
        options.seed = static_cast<std::uint64_t>(settings.trainSeeds == "same" ? seed : 1);
        const auto start = std::chrono::steady_clock::now();
        const bool cached = !settings.modelFile.empty() && settings.trainSeeds != "same";
        if (settings.model == "crbm" && cached && std::filesystem::exists(settings.modelFile)) {
          crbm = loadCrbmFile(settings.modelFile);
        } else if (settings.model == "crbm" && settings.selectEvery > 0) {
          crbm = initCrbm(training, settings.order, settings.hidden, options);
          RolloutSelectionOptions selection;
          selection.every = settings.selectEvery;
          const RolloutSelectionReport chosen =
              trainCrbmSelectingByRollout(crbm, training, options, selection);
          std::printf("rollout error:");
          for (const RolloutCheckpoint& c : chosen.checkpoints)
            std::printf(" %d:%.3f", c.epoch, c.error);
          std::printf(" -> epoch %d\n", chosen.chosenEpoch);
        } else if (settings.model == "crbm") {
          crbm = initCrbm(training, settings.order, settings.hidden, options);
          trainCrbm(crbm, training, options);
          if (cached) saveCrbmFile(settings.modelFile, crbm);
        } else {
          RolloutSelectionOptions selection;
          selection.every = settings.selectEvery;
          CdTrainingOptions options2 = options;
          if (settings.epochs2 > 0) options2.epochs = settings.epochs2;
          const ConditionalDbnTrainingReport r = trainConditionalDbn(
              dbn, training, settings.order, settings.hidden, settings.order, settings.hidden,
              options, options2, nullptr, settings.selectEvery > 0 ? &selection : nullptr,
              settings.selectEvery > 0 && settings.select2 != 0 ? &selection : nullptr);
          if (settings.selectEvery > 0)
            std::printf("checkpoints: layer 1 epoch %d, layer 2 epoch %d\n", r.layer1Epoch,
                        r.layer2Epoch);
        }
        std::printf("trained (seed %llu) in %.1f s\n",
                    static_cast<unsigned long long>(options.seed), secondsSince(start));
      }
      CrbmGenerationOptions generation = settings.generation;
      generation.seed = static_cast<std::uint64_t>(seed);
      const int seedLength = settings.model == "crbm" ? crbm.order : dbn.seedLength();
      const Eigen::MatrixXd seedFrames = seedRows.topRows(seedLength);
      std::unique_ptr<PlantedRoot> planted;
      if (settings.plantedRoot) {
        planted = std::make_unique<PlantedRoot>(benchmark.skeleton, unit,
                                                rows.train.constantChannelValues, initial, seedRows,
                                                seedLength);
        if (settings.plantedRoot == 1)
          generation.correctFrame = [&planted](FrameRef row) { planted->correct(row); };
      }
      Eigen::MatrixXd generated =
          settings.model == "crbm"
              ? generateCrbm(crbm, seedFrames, settings.frames, generation)
              : generateConditionalDbn(dbn, seedFrames, settings.frames, generation);
      if (settings.plantedRoot == 2) applyPlantedRoot(*planted, generated);
      if (planted)
        std::printf("planted root: %d of %d frames follow a foot, mean shift %.1f mm\n",
                    planted->framesFollowingAFoot(), planted->framesSeen(),
                    1000 * planted->meanShiftMetres());
      Eigen::MatrixXd all(seedLength + generated.rows(), generated.cols());
      all << seedFrames, generated;
      const Eigen::MatrixXd raw =
          fromGplvm59(all, rows.train.constantChannelValues, initial).bottomRows(generated.rows());
      const PhysicsMotion motion{benchmark.skeleton, raw, 30.0, unit, ""};
      std::array<FootTrack, 2> tracks;
      const PhysicsReport physics = physicsReport(motion, PhysicsReportOptions{}, &tracks);
      const GaitReport gait = gaitOfMotion(motion, tracks);
      int strikes[2] = {0, 0};
      for (int side = 0; side < 2; ++side)
        for (const ContactSpan& span : tracks[static_cast<size_t>(side)].spans)
          strikes[side] += span.start >= raw.rows() - 300 ? 1 : 0;
      const GaitVerdict verdict = compareGait(gait.tail, reference);
      passed += verdict.within ? 1 : 0;
      std::printf(
          "seed %d: last 10 s speed %.2f cadence %.1f step %.2f knee %.1f | %+.0f%% %+.0f%% "
          "%+.0f%% %+.0f%% -> %s | window speeds",
          seed, gait.tail.rootSpeed, gait.tail.cadence, gait.tail.stepLength, gait.tail.kneeRange,
          100 * verdict.relative[0], 100 * verdict.relative[1], 100 * verdict.relative[2],
          100 * verdict.relative[3], verdict.within ? "within 25%" : "NOT within");
      for (const GaitMeasures& w : gait.windows) std::printf(" %.2f", w.rootSpeed);
      std::printf(" | knee");
      for (const GaitMeasures& w : gait.windows) std::printf(" %.0f", w.kneeRange);
      std::printf(" | hip");
      for (const GaitMeasures& w : gait.windows) std::printf(" %.0f", w.hipRange);
      std::printf(
          " | last 10 s strikes L/R %d/%d, hip %.1f, feet %s | whole clip: skating ratio "
          "%.2f, float %.1f mm, penetration %.1f mm\n",
          strikes[0], strikes[1], gait.tail.hipRange, lowFootSummary(tracks, 300).c_str(),
          physics.skatingRatio, physics.floatMean, physics.penetrationMean);
      std::fflush(stdout);
    }
    std::printf("within 25%% on all four: %d of %zu seeds\n", passed, settings.seeds.size());
    return passed == static_cast<int>(settings.seeds.size()) ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "motionlab_bench_gait: %s\n", error.what());
    return 2;
  }
}
