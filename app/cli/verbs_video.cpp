// motionlab-cli verbs for raw-pixel video: `dataset info` / `dataset export` for a video
// source (io/video.h), and `reproduce video`, the survey's Table 2 (core/experiments/
// video_table2.h) on the bundled clips, beside the published figures.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "arguments.h"
#include "bound_trace.h"
#include "core/experiments/video_table2.h"
#include "core/gp/gp_latent_model.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/gp_model_file.h"
#include "io/number_format.h"
#include "io/video.h"
#include "progress_bar.h"
#include "verbs.h"

namespace fs = std::filesystem;
using namespace motionlab;
using motionlab::cli::Arguments;
using motionlab::cli::ProgressBar;
using motionlab::cli::registerVerbs;
using motionlab::cli::UsageError;

namespace {

const char* const kVideoSourceHelp =
    "VIDEO is video:PATH or a path ending in .avi .mp4 .mkv .mov .gray .yuv: a video file, a\n"
    "folder of PNG/JPEG frames, a printf pattern (frames/%05d.png) or raw 8-bit grey / YUV\n"
    "4:2:0 (--raw-size WxH and --raw-frames N when the file name does not say them)\n"
    "  --size WxH      resize every frame (INTER_AREA)     --frames A:B  1-based, inclusive\n"
    "  --crop X,Y,W,H  crop before resizing                --colour      B,G,R per pixel\n";

bool isVideoSource(const std::string& text) {
  if (text.rfind("video:", 0) == 0) return true;
  std::string e = fs::path(text).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".avi" || e == ".mp4" || e == ".mkv" || e == ".mov" || e == ".gray" || e == ".yuv";
}
std::string sourcePath(const std::string& text) {
  return text.rfind("video:", 0) == 0 ? text.substr(6) : text;
}
bool firstPositionalIsVideo(const std::vector<std::string>& args) {
  return !args.empty() && isVideoSource(args[0]);
}

const std::set<std::string> kReadOptions = {"size", "frames", "crop", "raw-size", "raw-frames"};

std::set<std::string> with(std::set<std::string> base, const std::set<std::string>& more) {
  base.insert(more.begin(), more.end());
  return base;
}

VideoReadOptions readOptionsOrThrow(const Arguments& arguments) {
  VideoReadOptions options;
  options.colour = arguments.has("colour");
  if (arguments.has("size"))
    parseFrameSize(arguments.required("size"), options.width, options.height, "--size");
  if (arguments.has("raw-size"))
    parseFrameSize(arguments.required("raw-size"), options.rawWidth, options.rawHeight,
                   "--raw-size");
  if (arguments.has("raw-frames")) {
    const double frames = arguments.number("raw-frames", 0);
    if (frames < 1 || frames > 1e7 || frames != std::floor(frames))
      throw UsageError("--raw-frames must be a positive integer");
    options.rawFrames = static_cast<int>(frames);
  }
  if (arguments.has("frames"))
    parseFrameRange(arguments.required("frames"), options.firstFrame, options.lastFrame);
  if (arguments.has("crop")) {
    const std::string text = arguments.required("crop");
    int x, y, w, h;
    char c1, c2, c3;
    std::istringstream in(text);
    if (!(in >> x >> c1 >> y >> c2 >> w >> c3 >> h) || c1 != ',' || c2 != ',' || c3 != ',' ||
        !in.eof() || w < 1 || h < 1 || x < 0 || y < 0)
      throw UsageError("--crop '" + text + "' is not X,Y,W,H (non-negative, positive size)");
    options.cropX = x, options.cropY = y, options.cropWidth = w, options.cropHeight = h;
  }
  return options;
}

// Bad sizes and ranges on the command line are usage errors (exit code 2).
VideoReadOptions readOptions(const Arguments& arguments) {
  try {
    return readOptionsOrThrow(arguments);
  } catch (const VideoError& error) {
    throw UsageError(error.what());
  }
}

// ---- dataset info / export --------------------------------------------------------------

const std::string kInfoUsage =
    std::string("usage: motionlab-cli dataset info VIDEO [--raw-size WxH] [--raw-frames N]\n") +
    "  frames, size, frame rate and codec of a video source\n" + kVideoSourceHelp;

int videoInfo(const std::vector<std::string>& args) {
  const Arguments arguments(args, kReadOptions, {"colour"});
  arguments.expectPositional(1, "video source");
  const std::string path = sourcePath(arguments.positional()[0]);
  const VideoInfo info = probeVideo(path, readOptions(arguments));
  std::cout << "source   " << path << "\nkind     " << info.kind << "\ncodec    " << info.codec
            << "\nframes   " << info.frames << "\nsize     " << info.width << "x" << info.height
            << "\npixels   " << static_cast<long long>(info.width) * info.height << "\nfps      "
            << (info.fps > 0 ? std::to_string(info.fps) : std::string("unknown")) << "\n";
  return 0;
}

const std::string kExportUsage =
    std::string(
        "usage: motionlab-cli dataset export VIDEO --out OUT [--size WxH] [--frames A:B] ...\n") +
    "  OUT ending in .mp4 / .avi (video), .f32 (raw little-endian float32, frames x rows x\n"
    "  cols [x channels]) or a PNG pattern such as frames/%04d.png\n" +
    kVideoSourceHelp;

int videoExport(const std::vector<std::string>& args) {
  const Arguments arguments(args, with(kReadOptions, {"out"}), {"colour"});
  arguments.expectPositional(1, "video source");
  const std::string out = arguments.required("out");
  const VideoFrames frames =
      readVideo(sourcePath(arguments.positional()[0]), readOptions(arguments));
  const std::string e = fs::path(out).extension().string();
  if (e == ".f32")
    writeRawFloat32(out, frames.values);
  else if (out.find('%') != std::string::npos)
    writePngFrames(out, frames);
  else
    writeVideoFile(out, frames);
  std::cout << "frames   " << frames.frames() << "\nsize     " << frames.width << "x"
            << frames.height << "\nsaved    " << out << "\n";
  return 0;
}

// ---- reproduce video --------------------------------------------------------------------

const char* const kReproduceUsage =
    "usage: motionlab-cli reproduce video [--data missa,ocean,dog] [--quick] [--seeds 1,2,3]\n"
    "                                     [--json OUT] [--predictions DIR] [--iters N]\n"
    "                                     [--test-iters N] [--optimiser lbfgs|scg]\n"
    "                                     [--fixed-iters N] [--snr R] [--init-jitter S]\n"
    "                                     [--time-width W] [--latent Q]\n"
    "  The survey's Table 2: missing pixels of test frames (a fixed mask), MAE per missing\n"
    "  pixel in grey levels 0-255 (MSE beside it), VGPDS (present pixels: decoupled, the table's\n"
    "  row; joint with training fixed; re-optimised, the toolbox's: training latents, time\n"
    "  kernel and inducing inputs optimised with the test block; time only) and k-NN\n"
    "  k = 1..5 on the present pixels, beside the published figures.\n"
    "  --quick          frames downsized (missa 32x32, ocean 44x36, dog 80x45), 60 iterations\n"
    "  --iters N        training iterations (default 3000, 300 of them with the noise fixed)\n"
    "  --test-iters N   test-time iterations (default 100)\n"
    "  --optimiser M    lbfgs (default) or scg, the toolbox's, for training\n"
    "  --fixed-iters N  of the training iterations, those with the noise fixed (default\n"
    "                   30%, rounded, at most 300)\n"
    "  --snr R          initial signal-to-noise var(Y) beta (default 20; the toolbox's 100\n"
    "                   lets the Dog model explain its frames as noise)\n"
    "  --init-jitter S  sd of the seeded noise on the PCA start and the inducing inputs\n"
    "                   (default 0.1; latent dimensions have unit variance)\n"
    "  --latent Q       initial latent dimensions for every clip (default: the protocol's,\n"
    "                   missa 25, ocean 20, dog 35)\n"
    "  --time-width W   time kernel's initial inverse width W / range(t)^2 (default 100, the\n"
    "                   video demo's; 0: the CMU-35 default)\n"
    "  --predictions D  writes <data>_<method>_test.f32 (test frames x rows x cols, grey\n"
    "                   levels, little-endian float32) and <data>_split.json\n";

struct ClipSource {
  std::string path;
  int fullWidth, fullHeight, quickWidth, quickHeight;
  int lastFrame;  // 0-based inclusive, -1 all
};

const std::map<std::string, ClipSource>& clipSources() {
  static const std::map<std::string, ClipSource> sources = {
      {"missa",
       {"video/missa-shearlab/derived_missamericaseq_128f_128x128_u8.gray", 128, 128, 32, 32, -1}},
      {"ocean", {"video/ocean-dyntex-seawave/seawave.avi", 352, 288, 44, 36, 149}},
      {"dog", {"video/dog-davis", 640, 360, 80, 45, -1}},
  };
  return sources;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

std::string methodFileName(const std::string& method) {
  if (method == "vgpds") return "vgpds";
  if (method == "vgpds (time only)") return "vgpds-time";
  if (method == "vgpds (joint)") return "vgpds-joint";
  if (method == "vgpds (re-optimised)") return "vgpds-reoptimised";
  return "nn-k" + method.substr(method.size() - 1);  // "nn k=3"
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

std::string indexList(const std::vector<int>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) s += (i ? "," : "") + std::to_string(values[i]);
  return s;
}

double peakResidentMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

int reproduceVideo(const std::vector<std::string>& args) {
  const Arguments arguments(
      args,
      {"data", "seeds", "json", "predictions", "iters", "test-iters", "optimiser", "fixed-iters",
       "snr", "init-jitter", "time-width", "latent"},
      {"quick"});
  arguments.expectPositional(1, "benchmark name (video)");
  const bool quick = arguments.has("quick");
  const std::vector<std::string> data = splitList(arguments.value("data", "missa,ocean,dog"));
  for (const std::string& name : data)
    if (!clipSources().count(name))
      throw UsageError("unknown video data set '" + name + "' (known: missa, ocean, dog)");
  std::vector<unsigned> seeds;
  for (const std::string& item : splitList(arguments.value("seeds", "1"))) {
    if (item.find_first_not_of("0123456789") != std::string::npos || item.size() > 9)
      throw UsageError("--seeds '" + item + "' is not a non-negative integer");
    seeds.push_back(static_cast<unsigned>(std::stoul(item)));
  }
  if (seeds.empty()) throw UsageError("--seeds needs at least one seed");
  auto integer = [&](const std::string& name, int fallback) {
    const double v = arguments.number(name, fallback);
    if (v < 1 || v > 100000 || v != std::floor(v))
      throw UsageError("--" + name + " must be an integer in [1, 100000]");
    return static_cast<int>(v);
  };
  VideoSchedule schedule;
  schedule.iterations = integer("iters", quick ? 60 : schedule.iterations);
  schedule.fixedBetaIterations = quick ? std::min(schedule.iterations / 3, 20)
                                       : videoFixedNoiseIterations(schedule.iterations);
  if (arguments.has("fixed-iters")) {
    const double v = arguments.number("fixed-iters", 0);
    if (v < 0 || v > schedule.iterations || v != std::floor(v))
      throw UsageError("--fixed-iters must be an integer in [0, --iters]");
    schedule.fixedBetaIterations = static_cast<int>(v);
  }
  schedule.signalToNoise = arguments.number("snr", schedule.signalToNoise);
  if (!(schedule.signalToNoise > 0) || !std::isfinite(schedule.signalToNoise))
    throw UsageError("--snr must be a positive number");
  schedule.initialJitter = arguments.number("init-jitter", schedule.initialJitter);
  if (!(schedule.initialJitter >= 0) || !std::isfinite(schedule.initialJitter))
    throw UsageError("--init-jitter must be a non-negative number");
  if (arguments.has("latent")) schedule.latentDim = integer("latent", 0);
  schedule.timeInverseWidthMultiplier =
      arguments.number("time-width", schedule.timeInverseWidthMultiplier);
  if (!(schedule.timeInverseWidthMultiplier >= 0) ||
      !std::isfinite(schedule.timeInverseWidthMultiplier))
    throw UsageError("--time-width must be a non-negative number");
  schedule.testIterations = integer("test-iters", quick ? 30 : 100);
  schedule.optimiser =
      parseOptimiserMethod(arguments.choice("optimiser", {"lbfgs", "scg"}, "lbfgs"));
  const std::string predictions = arguments.value("predictions", "");
  if (!predictions.empty()) fs::create_directories(predictions);

  const auto wallStart = std::chrono::steady_clock::now();
  std::cout << "schedule: " << schedule.iterations << " training iterations ("
            << schedule.fixedBetaIterations << " with the noise fixed, "
            << optimiserMethodName(schedule.optimiser) << "), " << schedule.testIterations
            << " test iterations, initial SNR " << schedule.signalToNoise
            << ", seeded initial jitter " << schedule.initialJitter << ", time inverse width "
            << schedule.timeInverseWidthMultiplier << " / range(t)^2, seeds "
            << arguments.value("seeds", "1") << "\n";
  std::ostringstream json;
  json << "{\n  \"benchmark\": \"video\",\n  \"quick\": " << (quick ? "true" : "false")
       << ",\n  \"iterations\": " << schedule.iterations
       << ",\n  \"fixed_noise_iterations\": " << schedule.fixedBetaIterations
       << ",\n  \"test_iterations\": " << schedule.testIterations
       << ",\n  \"signal_to_noise\": " << jsonNumber(schedule.signalToNoise)
       << ",\n  \"initial_jitter\": " << jsonNumber(schedule.initialJitter)
       << ",\n  \"time_inverse_width_multiplier\": "
       << jsonNumber(schedule.timeInverseWidthMultiplier) << ",\n  \"optimiser\": \""
       << optimiserMethodName(schedule.optimiser) << "\""
       << ",\n  \"data\": [";
  bool firstData = true;
  for (const std::string& name : data) {
    const ClipSource& source = clipSources().at(name);
    VideoReadOptions options;
    options.width = quick ? source.quickWidth : source.fullWidth;
    options.height = quick ? source.quickHeight : source.fullHeight;
    options.lastFrame = source.lastFrame;
    const std::string path = bundledDataDirectory() + "/" + source.path;
    const VideoFrames clip = readVideo(path, options);
    const VideoProtocol protocol = videoProtocol(name, clip.frames(), clip.height, clip.width, 1);
    std::cout << "== " << name << ": " << clip.frames() << " frames of " << clip.width << "x"
              << clip.height << " (D = " << clip.values.cols() << "), " << protocol.train.size()
              << " train / " << protocol.test.size() << " test, missing: " << protocol.missingRule
              << (protocol.splitSeed ? ", split seed " + std::to_string(protocol.splitSeed) : "")
              << "\n   time kernel " << protocol.timeKernel << ", initial Q "
              << (schedule.latentDim > 0 ? schedule.latentDim : protocol.initialLatentDim)
              << "; survey: VGPDS " << std::fixed << std::setprecision(2) << protocol.surveyVgpds
              << " (Q " << protocol.surveyQ << ") vs NN " << protocol.surveyNn << std::defaultfloat
              << "\n";
    if (!predictions.empty())
      writeFileAtomically(predictions + "/" + name + "_split.json", [&](std::ostream& out) {
        out << "{\n  \"data\": \"" << name << "\",\n  \"rows\": " << clip.height
            << ",\n  \"cols\": " << clip.width << ",\n  \"test_frames_0based\": ["
            << indexList(protocol.test) << "],\n  \"train_frames_0based\": ["
            << indexList(protocol.train) << "],\n  \"missing\": \"" << protocol.missingRule
            << "\",\n  \"format\": \"little-endian float32, test frames x rows x cols, row-major, "
               "grey levels 0-255\"\n}\n";
      });
    std::map<std::string, std::vector<VideoMethodResult>> byMethod;
    std::vector<std::string> order;
    std::ostringstream traces;
    for (unsigned seed : seeds) {
      schedule.seed = seed;
      // Predictions are written for the first seed only; otherwise scored and dropped.
      schedule.keepPredictions = !predictions.empty() && seed == seeds.front();
      ProgressBar bar(name + " seed " + std::to_string(seed));
      VideoRunResult run = runVideoTable2(clip, protocol, schedule, &bar);
      bar.finish();
      traces << (traces.tellp() > 0 ? ", " : "") << "{\"seed\": " << seed << ", \"bound\": [";
      for (size_t i = 0; i < run.boundTrace.size(); ++i)
        traces << (i ? "," : "") << jsonNumber(run.boundTrace[i]);
      traces << "]}";
      std::cout << "   seed " << seed << ": bound " << std::setprecision(8)
                << run.boundTrace.front() << " -> " << run.boundTrace.back() << " in "
                << run.boundTrace.size() << " evaluations (" << run.stopReason << ", "
                << run.restarts << " restarts after a failed line search), " << std::setprecision(3)
                << run.trainingSeconds << " s training\n";
      for (VideoMethodResult& m : run.methods) {
        if (!byMethod.count(m.method)) order.push_back(m.method);
        if (schedule.keepPredictions) {
          const std::string file =
              predictions + "/" + name + "_" + methodFileName(m.method) + "_test.f32";
          writeRawFloat32(file, m.prediction);
          m.prediction.resize(0, 0);
        }
        byMethod[m.method].push_back(std::move(m));
      }
    }
    std::cout << "   " << std::left << std::setw(20) << "method" << std::right << std::setw(9)
              << "MAE" << std::setw(9) << "sd" << std::setw(10) << "MSE" << std::setw(7) << "Q"
              << std::setw(9) << "seconds"
              << "   survey MAE\n";
    if (!firstData) json << ",";
    firstData = false;
    json << "\n    {\"name\": \"" << name << "\", \"frames\": " << clip.frames()
         << ", \"width\": " << clip.width << ", \"height\": " << clip.height
         << ", \"train\": " << protocol.train.size() << ", \"test\": " << protocol.test.size()
         << ", \"missing\": \"" << protocol.missingRule
         << "\", \"split_seed\": " << protocol.splitSeed
         << ", \"survey_vgpds\": " << protocol.surveyVgpds
         << ", \"survey_nn\": " << protocol.surveyNn << ", \"survey_q\": " << protocol.surveyQ
         << ",\n     \"traces\": [" << traces.str() << "],\n     \"methods\": [";
    // The best k (mean MAE over seeds): the survey's NN figure is printed beside it.
    double bestNn = 1e300;
    std::string bestK;
    for (const std::string& m : order)
      if (m.rfind("nn", 0) == 0) {
        double mean = 0;
        for (const VideoMethodResult& r : byMethod[m]) mean += r.errors.mae;
        mean /= static_cast<double>(byMethod[m].size());
        if (mean < bestNn) bestNn = mean, bestK = m;
      }
    for (size_t i = 0; i < order.size(); ++i) {
      const std::vector<VideoMethodResult>& runs = byMethod[order[i]];
      double mae = 0, mse = 0, seconds = 0, q = 0;
      for (const VideoMethodResult& r : runs)
        mae += r.errors.mae, mse += r.errors.mse, seconds += r.seconds, q += r.latentKept;
      const double n = static_cast<double>(runs.size());
      mae /= n, mse /= n, seconds /= n, q /= n;
      double spread = 0;
      for (const VideoMethodResult& r : runs) spread += (r.errors.mae - mae) * (r.errors.mae - mae);
      spread = runs.size() > 1 ? std::sqrt(spread / (n - 1)) : 0.0;
      const bool isVgpds = order[i] == "vgpds";
      const bool isNn = order[i] == bestK;
      std::cout << "   " << std::left << std::setw(20) << order[i] << std::right << std::fixed
                << std::setprecision(3) << std::setw(9) << mae << std::setw(9) << spread
                << std::setw(10) << std::setprecision(2) << mse << std::setw(7)
                << std::setprecision(1) << q << std::setw(9) << std::setprecision(2) << seconds
                << "   "
                << (isVgpds ? std::to_string(protocol.surveyVgpds).substr(0, 4)
                    : isNn  ? std::to_string(protocol.surveyNn).substr(0, 4) + " (best k)"
                            : "")
                << std::defaultfloat << "\n";
      json << (i ? "," : "") << "\n       {\"method\": \"" << order[i] << "\", \"mae\": [" <<
          [&] {
            std::string s;
            for (size_t k = 0; k < runs.size(); ++k)
              s += (k ? "," : "") + jsonNumber(runs[k].errors.mae);
            return s;
          }()
           << "], \"mse\": [" <<
          [&] {
            std::string s;
            for (size_t k = 0; k < runs.size(); ++k)
              s += (k ? "," : "") + jsonNumber(runs[k].errors.mse);
            return s;
          }()
           << "], \"q_kept\": " << jsonNumber(q) << ", \"seconds\": " << jsonNumber(seconds) << "}";
    }
    json << "]}";
    double vgpds = 0;
    for (const VideoMethodResult& r : byMethod["vgpds"]) vgpds += r.errors.mae;
    vgpds /= static_cast<double>(byMethod["vgpds"].size());
    std::cout << "   VGPDS " << (vgpds < bestNn ? "below" : "NOT below") << " the best k-NN ("
              << bestK << ")\n";
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  json << "\n  ],\n  \"seconds\": " << jsonNumber(seconds)
       << ",\n  \"peak_resident_mb\": " << jsonNumber(peakResidentMegabytes()) << "\n}\n";
  std::cout << "total " << std::setprecision(3) << seconds << " s, peak resident memory "
            << std::setprecision(4) << peakResidentMegabytes() << " MB\n";
  if (arguments.has("json"))
    writeFileAtomically(arguments.required("json"), [&](std::ostream& out) { out << json.str(); });
  return 0;
}

bool isVideoBenchmark(const std::vector<std::string>& args) {
  return !args.empty() && args[0] == "video";
}

// ---- train / sample on a video ----------------------------------------------------------

const std::string kTrainUsage =
    std::string(
        "usage: motionlab-cli train --model gplvm|bgplvm|vgpds --data video:PATH --out MODEL\n"
        "                           [--size WxH] [--frames A:B] [--crop X,Y,W,H] [--latent Q]\n"
        "                           [--inducing M] [--time-kernel T] [--iters N] [--seed S]\n"
        "                           [--optimiser lbfgs|scg] [--trace BOUND.csv]\n"
        "\n"
        "Fits a GP latent variable model to the frames of a video, raw grey pixels (one frame per\n"
        "row; each pixel centred, one global scale, as Table 2 does); the bound reads the data\n"
        "through Y Y^T. Time stamps 2 pi (f + 1) / F for frame f of F (the toolbox's).\n"
        "  --latent Q        latent dimensions before ARD (default 10)\n"
        "  --inducing M      inducing points (default: one per frame)\n"
        "  --time-kernel T   vgpds: rbf (default), matern32, matern52, periodic, rbf+periodic\n"
        "  --iters N         optimiser iterations (default 3000, the first 30% (at most 300) with\n"
        "                    the noise fixed at an initial signal-to-noise ratio of 20, as\n"
        "                    reproduce video)\n"
        "  --seed S          seed of the initial jitter and the inducing choice (default 1)\n"
        "The model file records the frame size, frame rate and scale, for `sample`.\n") +
    kVideoSourceHelp;

bool isVideoTrainRequest(const std::vector<std::string>& args) {
  // The prefix, not the extension: verbs_gp.cpp's train leaves exactly these to this one.
  return motionlab::cli::optionValue(args, "data").rfind("video:", 0) == 0;
}

int trainOnVideo(const std::vector<std::string>& args) {
  const Arguments arguments(
      args,
      with(kReadOptions, {"model", "data", "out", "latent", "inducing", "time-kernel", "iters",
                          "seed", "optimiser", "trace"}),
      {"colour"});
  arguments.expectPositional(0, "");
  const std::string kind = arguments.choice("model", {"gplvm", "bgplvm", "vgpds"});
  const std::string source = sourcePath(arguments.required("data"));
  const std::string out = arguments.required("out");
  auto integer = [&](const std::string& name, int fallback, int low, int high) {
    const double v = arguments.number(name, fallback);
    if (v < low || v > high || v != std::floor(v))
      throw UsageError("--" + name + " must be an integer in [" + std::to_string(low) + ", " +
                       std::to_string(high) + "]");
    return static_cast<int>(v);
  };
  const VideoFrames clip = readVideo(source, readOptions(arguments));
  if (clip.frames() < 3)
    throw UsageError(source + ": " + std::to_string(clip.frames()) +
                     " frames; a model needs at least 3");
  GpTrainingOptions options;
  options.kind = parseLatentModelKind(kind);
  options.latentDim = integer("latent", std::min(10, clip.frames() - 1), 1, clip.frames() - 1);
  options.inducing = integer("inducing", clip.frames(), 1, clip.frames());
  options.kernel = "rbf+bias+white";
  options.timeKernel =
      vgpdsTimeKernel(arguments.choice("time-kernel", vgpdsTimeKernelChoices(), "rbf"));
  // The Table 2 schedule's defaults (VideoSchedule): 1000 iterations, 30% of them a
  // warm-up with the noise fixed at an initial signal-to-noise ratio of 20.
  const VideoSchedule schedule;
  options.iterations = integer("iters", schedule.iterations, 0, 1000000);
  options.fixedBetaIterations = videoFixedNoiseIterations(options.iterations);
  options.signalToNoise = schedule.signalToNoise;
  options.seed = static_cast<unsigned>(integer("seed", 1, 0, 2147483647));
  options.initialJitter = schedule.initialJitter;
  options.optimiser =
      parseOptimiserMethod(arguments.choice("optimiser", {"lbfgs", "scg"}, "lbfgs"));
  // One global scale (the toolbox's scaleVal): the model's initial white and bias variances
  // are absolute, so the data enter with unit overall variance.
  Eigen::MatrixXd values = clip.values;
  const Eigen::RowVectorXd mean = values.colwise().mean();
  double squares = 0;
  for (Eigen::Index c = 0; c < values.cols(); ++c)
    squares += (values.col(c).array() - mean(c)).square().sum();
  const double scale = std::max(std::sqrt(squares / static_cast<double>(values.size())), 1e-9);
  values /= scale;
  std::unique_ptr<GpLatentModel> model;
  try {
    model = std::make_unique<GpLatentModel>(values, std::vector<RowRange>{},
                                            videoTimeStamps(clip.frames()), options);
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
  values.resize(0, 0);
  ProgressBar bar("train " + kind + " on " + fs::path(source).filename().string());
  const FitReport report = model->fit(&bar);
  bar.finish();
  std::ostringstream description;
  description << "video " << clip.width << "x" << clip.height << " channels " << clip.channels
              << " fps " << formatShortest(clip.fps) << " scale " << formatShortest(scale)
              << " frames " << clip.frames() << " source " << source << " model " << kind
              << " Q=" << options.latentDim << " M=" << options.inducing
              << (options.kind == LatentModelKind::Vgpds ? " time " + options.timeKernel : "")
              << " iters " << options.iterations << " seed " << options.seed;
  saveGpModelFile(out, *model, description.str());
  const std::string trace = arguments.value("trace", "");
  if (!trace.empty()) motionlab::cli::writeBoundTraceCsv(trace, report.boundTrace);
  std::cout << "model          " << description.str() << "\n"
            << "data           " << clip.frames() << " frames x " << clip.values.cols()
            << " values (Y Y^T bound: " << (model->usesDataGram() ? "yes" : "no") << ")\n"
            << "iterations     " << report.iterations << " (" << report.evaluations
            << " evaluations, stop: " << report.stopReason << ")\n"
            << "bound          " << std::setprecision(10) << report.finalBound << "\n"
            << "active dims    " << model->activeDimensions().size() << " of " << options.latentDim
            << "\n"
            << "seconds        " << std::fixed << std::setprecision(1) << report.seconds << "\n"
            << "saved          " << out << "\n";
  for (const std::string& warning : report.warnings) std::cerr << "warning: " << warning << "\n";
  return 0;
}

const std::string kSampleUsage =
    "usage: motionlab-cli sample --model VIDEO_MODEL --frames N --out OUT [--from continue|start]\n"
    "                            [--seed S]\n"
    "\n"
    "Draws a new video from a VGPDS model trained on a video (train --data video:PATH): one\n"
    "joint draw of the latent paths from the temporal posterior, each frame the predictive\n"
    "mean of the pixels at its latent point, in grey levels.\n"
    "  --frames N        frames to draw (default 100)\n"
    "  --from continue   time stamps after the last training frame (default)\n"
    "  --from start      time stamps from the first training frame: a variation of the clip\n"
    "  --seed S          random seed (default 1); the same seed gives the same frames\n"
    "  OUT               .mp4 / .avi, .f32 (raw float32) or a PNG pattern (frames/%04d.png)\n";

// The frame layout a video model was trained on, from its file's description line.
struct VideoModelLayout {
  int width = 0, height = 0, channels = 1;
  double fps = 25.0, scale = 1.0;
};

bool readVideoModelLayout(const std::string& path, VideoModelLayout* layout) {
  std::ifstream in(path);
  std::string magic, line;
  std::getline(in, magic);
  if (magic.rfind("motionlab-gp-model", 0) != 0 || !std::getline(in, line)) return false;
  std::istringstream words(line);
  std::string key, tag, size;
  if (!(words >> key >> tag) || key != "description" || tag != "video") return false;
  if (!layout) return true;
  std::string channelsKey, fpsKey, scaleKey;
  char x = 0;
  std::istringstream sizeText;
  if (!(words >> size >> channelsKey >> layout->channels >> fpsKey >> layout->fps >> scaleKey >>
        layout->scale) ||
      channelsKey != "channels" || fpsKey != "fps" || scaleKey != "scale")
    throw std::runtime_error(path + ": line 2: not a video model description");
  sizeText.str(size);
  if (!(sizeText >> layout->width >> x >> layout->height) || x != 'x' || layout->width < 1 ||
      layout->height < 1 || !(layout->scale > 0) || !(layout->fps > 0))
    throw std::runtime_error(path + ": line 2: bad frame size, frame rate or scale");
  return true;
}

bool isVideoModelFile(const std::vector<std::string>& args) {
  return readVideoModelLayout(motionlab::cli::optionValue(args, "model"), nullptr);
}

int sampleVideo(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"model", "frames", "out", "from", "seed"}, {});
  arguments.expectPositional(0, "");
  const std::string path = arguments.required("model");
  const std::string out = arguments.required("out");
  const double framesValue = arguments.number("frames", 100);
  if (framesValue < 1 || framesValue > 100000 || framesValue != std::floor(framesValue))
    throw UsageError("--frames must be an integer in [1, 100000]");
  const int frames = static_cast<int>(framesValue);
  const double seedValue = arguments.number("seed", 1);
  if (seedValue < 0 || seedValue > 2147483647 || seedValue != std::floor(seedValue))
    throw UsageError("--seed must be a non-negative integer");
  const std::string from = arguments.choice("from", {"continue", "start"}, "continue");
  const std::string type = fs::path(out).extension().string();
  if (type != ".mp4" && type != ".avi" && type != ".f32" && out.find('%') == std::string::npos)
    throw UsageError("--out must end in .mp4, .avi or .f32 or be a PNG pattern, got '" + out + "'");
  VideoModelLayout layout;
  readVideoModelLayout(path, &layout);
  const GpLatentModel model = loadGpModelFile(path);
  if (model.kind() != LatentModelKind::Vgpds)
    throw UsageError("model '" + path + "' is a " + latentModelName(model.kind()) +
                     " model: sampling a video needs the dynamics of a vgpds model");
  if (static_cast<Eigen::Index>(layout.width) * layout.height * layout.channels !=
      model.outputDim())
    throw UsageError("model '" + path + "' has " + std::to_string(model.outputDim()) +
                     " outputs, its description says " + std::to_string(layout.width) + "x" +
                     std::to_string(layout.height) + "x" + std::to_string(layout.channels));
  const Eigen::VectorXd& trained = model.times();
  const double step = trained.size() > 1 ? trained(1) - trained(0) : 1.0;
  const double first = from == "continue" ? trained(trained.size() - 1) + step : trained(0);
  const Eigen::VectorXd times =
      Eigen::VectorXd::LinSpaced(frames, first, first + step * (frames - 1));
  const GpLatentModel::SampledSequence drawn =
      model.sampleSequence(0, times, static_cast<std::uint64_t>(seedValue));
  VideoFrames video;
  video.values = drawn.frames * layout.scale;
  video.width = layout.width, video.height = layout.height, video.channels = layout.channels;
  video.fps = layout.fps;
  if (type == ".f32")
    writeRawFloat32(out, video.values);
  else if (out.find('%') != std::string::npos)
    writePngFrames(out, video);
  else
    writeVideoFile(out, video);
  std::cout << "frames   " << frames << " (" << from << ", seed " << seedValue << ")\nsize     "
            << video.width << "x" << video.height << "\nrange    " << std::setprecision(4)
            << video.values.minCoeff() << " .. " << video.values.maxCoeff()
            << " grey levels\nsaved    " << out << "\n";
  return 0;
}

}  // namespace

const bool kVideoVerbsRegistered = registerVerbs({
    {"dataset info", "a video: frames, size, frame rate, codec", kInfoUsage, videoInfo,
     firstPositionalIsVideo},
    {"dataset export", "a video as MP4 / AVI, PNG frames or raw float32", kExportUsage, videoExport,
     firstPositionalIsVideo},
    {"reproduce", "the survey's Table 2 (raw-pixel video) beside the published figures",
     kReproduceUsage, reproduceVideo, isVideoBenchmark},
    {"train", "train a GP model (gplvm, bgplvm, vgpds) on the frames of a video", kTrainUsage,
     trainOnVideo, isVideoTrainRequest},
    {"sample", "draw a new video from a VGPDS model trained on a video", kSampleUsage, sampleVideo,
     isVideoModelFile},
});
