// motionlab-cli verbs for raw-pixel video: `dataset info` / `dataset export` for a video
// source (io/video.h), and `reproduce video`, the survey's Table 2 (core/experiments/
// video_table2.h) on the bundled clips, beside the published figures.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "arguments.h"
#include "core/experiments/video_table2.h"
#include "io/atomic_file.h"
#include "io/datasets.h"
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
    "  The survey's Table 2: missing pixels of test frames (a fixed mask), MAE per missing\n"
    "  pixel in grey levels 0-255 (MSE beside it), VGPDS (present pixels; time only) and k-NN\n"
    "  k = 1..5 on the present pixels, beside the published figures.\n"
    "  --quick          frames downsized (missa 32x32, ocean 44x36, dog 80x45), 60 iterations\n"
    "  --iters N        training iterations (default 300, 50 of them with the noise fixed)\n"
    "  --test-iters N   test-time iterations (default 100)\n"
    "  --optimiser M    lbfgs (default) or scg, the toolbox's, for training\n"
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
      args, {"data", "seeds", "json", "predictions", "iters", "test-iters", "optimiser"},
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
  schedule.iterations = integer("iters", quick ? 60 : 300);
  schedule.fixedBetaIterations = std::min(schedule.iterations / 3, quick ? 20 : 50);
  schedule.testIterations = integer("test-iters", quick ? 30 : 100);
  schedule.optimiser =
      parseOptimiserMethod(arguments.choice("optimiser", {"lbfgs", "scg"}, "lbfgs"));
  const std::string predictions = arguments.value("predictions", "");
  if (!predictions.empty()) fs::create_directories(predictions);

  const auto wallStart = std::chrono::steady_clock::now();
  std::ostringstream json;
  json << "{\n  \"benchmark\": \"video\",\n  \"quick\": " << (quick ? "true" : "false")
       << ",\n  \"iterations\": " << schedule.iterations
       << ",\n  \"fixed_noise_iterations\": " << schedule.fixedBetaIterations
       << ",\n  \"test_iterations\": " << schedule.testIterations << ",\n  \"optimiser\": \""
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
              << protocol.initialLatentDim << "; survey: VGPDS " << std::fixed
              << std::setprecision(2) << protocol.surveyVgpds << " (Q " << protocol.surveyQ
              << ") vs NN " << protocol.surveyNn << std::defaultfloat << "\n";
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
      ProgressBar bar(name + " seed " + std::to_string(seed));
      const VideoRunResult run = runVideoTable2(clip, protocol, schedule, &bar);
      bar.finish();
      traces << (traces.tellp() > 0 ? ", " : "") << "{\"seed\": " << seed << ", \"bound\": [";
      for (size_t i = 0; i < run.boundTrace.size(); ++i)
        traces << (i ? "," : "") << jsonNumber(run.boundTrace[i]);
      traces << "]}";
      std::cout << "   seed " << seed << ": bound " << std::setprecision(8)
                << run.boundTrace.front() << " -> " << run.boundTrace.back() << " in "
                << run.boundTrace.size() << " evaluations (" << run.stopReason << "), "
                << std::setprecision(3) << run.trainingSeconds << " s training\n";
      for (const VideoMethodResult& m : run.methods) {
        if (!byMethod.count(m.method)) order.push_back(m.method);
        if (!predictions.empty() && seed == seeds.front()) {
          const std::string file =
              predictions + "/" + name + "_" + methodFileName(m.method) + "_test.f32";
          writeRawFloat32(file, m.prediction);
        }
        VideoMethodResult kept = m;
        kept.prediction.resize(0, 0);
        byMethod[m.method].push_back(std::move(kept));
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
      const bool isNn = order[i] == "nn k=1";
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
    double bestNn = 1e300;
    std::string bestK;
    for (const std::string& m : order)
      if (m.rfind("nn", 0) == 0) {
        double mean = 0;
        for (const VideoMethodResult& r : byMethod[m]) mean += r.errors.mae;
        mean /= static_cast<double>(byMethod[m].size());
        if (mean < bestNn) bestNn = mean, bestK = m;
      }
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

}  // namespace

const bool kVideoVerbsRegistered = registerVerbs({
    {"dataset info", "a video: frames, size, frame rate, codec", kInfoUsage, videoInfo,
     firstPositionalIsVideo},
    {"dataset export", "a video as MP4 / AVI, PNG frames or raw float32", kExportUsage, videoExport,
     firstPositionalIsVideo},
    {"reproduce", "the survey's Table 2 (raw-pixel video) beside the published figures",
     kReproduceUsage, reproduceVideo, isVideoBenchmark},
});
