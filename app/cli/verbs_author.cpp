// motionlab-cli author: motion made by editing in a GP model's latent space (issue 17's CLI).
// `author --path PATH.json` decodes a latent path (control points with times, interpolated by
// Catmull-Rom, linearly, or for VGPDS by the temporal GP through the points) into a motion;
// `author --transition A:f,B:g` makes the motion from frame f of trial A to frame g of trial B
// through the confident region of the latent space. Optionally a CRBM continues the result.
// The path file (JSON) is read here; its format is in kAuthorUsage and README.md.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "arguments.h"
#include "core/authoring/latent_decoder.h"
#include "core/authoring/latent_path.h"
#include "core/authoring/transitions.h"
#include "core/gp/gp_latent_model.h"
#include "io/atomic_file.h"
#include "io/cmu35.h"
#include "io/cmu35_export.h"
#include "io/crbm_file.h"
#include "io/gp_model_file.h"
#include "io/number_format.h"
#include "io/parse_error.h"
#include "physics_summary.h"
#include "verbs.h"

namespace fs = std::filesystem;
using namespace motionlab;
using motionlab::cli::Arguments;
using motionlab::cli::plantFeet;
using motionlab::cli::registerVerbs;
using motionlab::cli::UsageError;

namespace {

const char* const kAuthorUsage =
    "usage: motionlab-cli author --model GP_MODEL --path PATH.json --out FILE.bvh|.amc|.csv\n"
    "       motionlab-cli author --model GP_MODEL --transition TRIAL:FRAME,TRIAL:FRAME --out FILE\n"
    "       motionlab-cli author --model VGPDS_MODEL --prior SECONDS [--seed S] --out FILE\n"
    "                            [--latent LATENT.csv] [--crbm CRBM_MODEL --continue N [--seed "
    "S]]\n"
    "                            [--detail] [--physics] [--plant-feet]\n"
    "\n"
    "Makes motion in the latent space of a GP model (gplvm, bgplvm or vgpds) trained on cmu35:\n"
    "every frame is a latent point decoded to the posterior mean pose, written on the\n"
    "subject-35 skeleton (.bvh 30 fps, .amc or .csv of the 62 raw channels).\n"
    "  --path F          a latent path: JSON of the form\n"
    "                      {\"format\": \"motionlab-latent-path\", \"version\": 1,\n"
    "                       \"interpolation\": \"catmull-rom\",   (or \"linear\"; \"gp\": vgpds "
    "only,\n"
    "                                                     the temporal GP through the points)\n"
    "                       \"frameRate\": 30,                  (optional: path samples per "
    "second;\n"
    "                                                     files play at the data's 30 fps)\n"
    "                       \"start\": \"35_01\",                 (optional: the trial whose "
    "first\n"
    "                                                     frame places the root; default 35_01)\n"
    "                       \"controlPoints\": [{\"time\": 0, \"frame\": \"35_01:40\"},\n"
    "                                         {\"time\": 1.5, \"latent\": [0.3, -1.2, ...]}]}\n"
    "                    times in seconds, increasing; a point is a training frame (TRIAL:ROW,\n"
    "                    ROW 0-based in the trial's 59-dim rows) or Q latent coordinates\n"
    "  --transition A:f,B:g  from row f of training trial A to row g of training trial B through\n"
    "                    the confident region (a cheapest route over the training latents, edges\n"
    "                    weighted by predictive variance), played at the data's latent speed;\n"
    "                    the root continues from trial A's row f\n"
    "  --prior T         vgpds: a new T-second (T <= 60) path drawn from the temporal prior (the "
    "GP over\n"
    "                    time of every latent dimension, at the training latents' centre and\n"
    "                    spread); --seed S picks the draw (default 1)\n"
    "  --latent F        also write the latent path as CSV (frame, time, x0.., variance)\n"
    "  --crbm M --continue N  a CRBM (59 inputs) continues the motion N frames from its last\n"
    "  --seed S          the CRBM's (and the prior draw's) seed (default 1)\n"
    "  --plant-feet      the root's ground-plane step follows the foot on the floor, as\n"
    "                    `generate` does by default (off here: an authored path need not walk)\n"
    "  --detail          the high band of the CMU-35 training walks instead of the motion's own\n"
    "                    (as `generate --detail`), before --physics\n"
    "  --physics         clean the written motion up (foot skate, ground, joint limits: `physics\n"
    "                    fix`) and show the physics and gait reports before and after\n"
    "Prints the frames, the predictive variance along the path and how it compares with the\n"
    "variance at the training frames (their 95th percentile); with --detail or --physics the\n"
    "reports.\n";

struct Cmu35Context {
  Cmu35Benchmark benchmark;
  Cmu35Gplvm59Split split;
};

// Row index (in the training rows) of "TRIAL:ROW".
struct FrameReference {
  Cmu35Trial trial;
  int row = 0;  // within the trial
  int trainingRow = 0;
};

FrameReference parseFrameReference(const Cmu35Context& data, const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("'" + text + "' is not TRIAL:ROW (e.g. 35_01:40)");
  FrameReference reference;
  try {
    reference.trial = findCmu35Trial(data.benchmark, data.split, text.substr(0, colon));
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("'" + text + "': " + error.what());
  }
  if (reference.trial.split != &data.split.train)
    throw std::invalid_argument("'" + text + "': " + reference.trial.name +
                                " is a test trial; only training trials have latent points");
  const std::string number = text.substr(colon + 1);
  size_t used = 0;
  long row = -1;
  try {
    row = std::stol(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != number.size() || row < 0 || row >= reference.trial.range.size())
    throw std::invalid_argument("'" + text + "': row '" + number + "' is not one of 0.." +
                                std::to_string(reference.trial.range.size() - 1) + " of " +
                                reference.trial.name);
  reference.row = static_cast<int>(row);
  reference.trainingRow = reference.trial.range.start + reference.row;
  return reference;
}

struct PathFile {
  std::vector<LatentControlPoint> controls;  // latent points filled in by resolvePathFile
  std::vector<std::string> frames;           // per control point: TRIAL:ROW, or "" for latent
  std::string interpolation = "catmull-rom";
  double frameRate = 30.0;
  std::string start = "35_01";
};

// Reads and checks a latent path file (all that needs no model); every error names the file
// and what is wrong.
PathFile readPathFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot open the file");
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& error) {
    // Its message names the line and column ("parse error at line 3, column 5: ...").
    throw ParseError(path, 0, std::string("not valid JSON: ") + error.what());
  }
  auto fail = [&](const std::string& message) -> void { throw ParseError(path, 0, message); };
  if (!json.is_object()) fail("the top level must be an object");
  if (!json.contains("format") || json["format"] != "motionlab-latent-path")
    fail("\"format\" must be \"motionlab-latent-path\"");
  if (!json.contains("version") || !json["version"].is_number_integer())
    fail("\"version\" must be an integer");
  if (json["version"].get<long long>() != 1)
    fail("version " + json["version"].dump() + " is not supported (this build reads version 1)");
  for (const auto& item : json.items())
    if (item.key() != "format" && item.key() != "version" && item.key() != "interpolation" &&
        item.key() != "frameRate" && item.key() != "start" && item.key() != "controlPoints")
      fail("unknown key \"" + item.key() + "\"");
  PathFile file;
  if (json.contains("interpolation")) {
    if (!json["interpolation"].is_string()) fail("\"interpolation\" must be a string");
    file.interpolation = json["interpolation"].get<std::string>();
    if (file.interpolation != "catmull-rom" && file.interpolation != "linear" &&
        file.interpolation != "gp")
      fail("interpolation \"" + file.interpolation + "\" is not one of catmull-rom, linear, gp");
  }
  if (json.contains("frameRate")) {
    if (!json["frameRate"].is_number()) fail("\"frameRate\" must be a number");
    file.frameRate = json["frameRate"].get<double>();
    if (!(file.frameRate > 0.0 && file.frameRate <= 1000.0))
      fail("frameRate " + json["frameRate"].dump() + " must lie in (0, 1000]");
  }
  if (json.contains("start")) {
    if (!json["start"].is_string()) fail("\"start\" must be a trial name");
    file.start = json["start"].get<std::string>();
  }
  if (!json.contains("controlPoints") || !json["controlPoints"].is_array() ||
      json["controlPoints"].empty())
    fail("\"controlPoints\" must be a non-empty array");
  const auto& points = json["controlPoints"];
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string where = "controlPoints[" + std::to_string(i) + "]";
    const auto& point = points[i];
    if (!point.is_object()) fail(where + " must be an object");
    for (const auto& item : point.items())
      if (item.key() != "time" && item.key() != "frame" && item.key() != "latent")
        fail(where + ": unknown key \"" + item.key() + "\"");
    if (!point.contains("time") || !point["time"].is_number())
      fail(where + " needs a numeric \"time\" (seconds)");
    LatentControlPoint control;
    control.time = point["time"].get<double>();
    if (!std::isfinite(control.time)) fail(where + ": the time is not finite");
    if (i > 0 && !(control.time > file.controls.back().time))
      fail(where + ": time " + point["time"].dump() + " is not after the previous point's " +
           formatShortest(file.controls.back().time));
    const bool hasFrame = point.contains("frame"), hasLatent = point.contains("latent");
    if (hasFrame == hasLatent) fail(where + " needs exactly one of \"frame\" and \"latent\"");
    std::string frame;
    if (hasFrame) {
      if (!point["frame"].is_string()) fail(where + ": \"frame\" must be a string TRIAL:ROW");
      frame = point["frame"].get<std::string>();
    } else {
      const auto& latent = point["latent"];
      if (!latent.is_array() || latent.empty() || latent.size() > 1000)
        fail(where + ": \"latent\" must be an array of numbers (the latent coordinates)");
      control.point.resize(static_cast<Eigen::Index>(latent.size()));
      for (size_t k = 0; k < latent.size(); ++k) {
        if (!latent[k].is_number())
          fail(where + ": latent[" + std::to_string(k) + "] is not a number");
        control.point(static_cast<Eigen::Index>(k)) = latent[k].get<double>();
      }
      if (!control.point.allFinite()) fail(where + ": a latent coordinate is not finite");
    }
    file.controls.push_back(std::move(control));
    file.frames.push_back(frame);
  }
  const double duration = file.controls.back().time - file.controls.front().time;
  if (duration * file.frameRate > 1e6)
    fail("the path lasts " + formatShortest(duration) + " s, more than 10^6 frames at " +
         formatShortest(file.frameRate) + " fps");
  return file;
}

// Turns each control point's training frame into its latent point and checks the widths of
// the others against the model.
void resolvePathFile(const std::string& path, PathFile& file, const Cmu35Context& data,
                     const Eigen::MatrixXd& latents) {
  for (size_t i = 0; i < file.controls.size(); ++i) {
    const std::string where = "controlPoints[" + std::to_string(i) + "]";
    if (!file.frames[i].empty()) {
      try {
        file.controls[i].point = latents.row(parseFrameReference(data, file.frames[i]).trainingRow);
      } catch (const std::invalid_argument& error) {
        throw ParseError(path, 0, where + ": " + error.what());
      }
    } else if (file.controls[i].point.size() != latents.cols()) {
      throw ParseError(path, 0,
                       where + ": \"latent\" has " + std::to_string(file.controls[i].point.size()) +
                           " numbers, the model has " + std::to_string(latents.cols()) +
                           " latent dimensions");
    }
  }
}

void writeLatentCsv(const std::string& path, const Eigen::VectorXd& times,
                    const Eigen::MatrixXd& latent, const Eigen::VectorXd& variance) {
  std::ostringstream text;
  text << "frame,time";
  for (Eigen::Index q = 0; q < latent.cols(); ++q) text << ",x" << q;
  text << ",variance\n";
  for (Eigen::Index f = 0; f < latent.rows(); ++f) {
    text << f << "," << formatShortest(times(f));
    for (Eigen::Index q = 0; q < latent.cols(); ++q) text << "," << formatShortest(latent(f, q));
    text << "," << formatShortest(variance(f)) << "\n";
  }
  const std::string content = text.str();
  writeFileAtomically(path, [&](std::ostream& out) { out << content; });
}

int author(const std::vector<std::string>& args) {
  const Arguments arguments(
      args, {"model", "path", "transition", "prior", "out", "latent", "crbm", "continue", "seed"},
      {"physics", "plant-feet", "detail"});
  arguments.expectPositional(0, "");
  const std::string modelPath = arguments.required("model");
  const std::string out = arguments.required("out");
  if (int(arguments.has("path")) + int(arguments.has("transition")) + int(arguments.has("prior")) !=
      1)
    throw UsageError("give exactly one of --path, --transition and --prior");
  double priorSeconds = 0;
  if (arguments.has("prior")) {
    priorSeconds = arguments.number("prior", 0);
    if (!(priorSeconds > 0 && priorSeconds <= 60))
      throw UsageError("--prior " + arguments.value("prior", "") +
                       " must be a duration in (0, 60] seconds (a joint draw over all frames)");
  }
  const std::string type = fs::path(out).extension().string();
  if (type != ".bvh" && type != ".amc" && type != ".csv")
    throw UsageError("--out must end in .bvh, .amc or .csv, got '" + out + "'");
  if (arguments.has("crbm") != arguments.has("continue"))
    throw UsageError("--crbm and --continue go together");
  int continueFrames = 0;
  if (arguments.has("continue")) {
    const double value = arguments.number("continue", 0);
    if (value != std::floor(value) || value < 1 || value > 1000000)
      throw UsageError("--continue " + arguments.value("continue", "") +
                       " must be an integer in [1, 1000000]");
    continueFrames = static_cast<int>(value);
  }
  const double seedValue = arguments.number("seed", 1);
  if (seedValue != std::floor(seedValue) || seedValue < 0 || seedValue > 2147483647)
    throw UsageError("--seed " + arguments.value("seed", "") + " must be an integer >= 0");

  // A path file is checked before the (slower) model and data are loaded.
  PathFile file;
  if (arguments.has("path")) file = readPathFile(arguments.required("path"));
  const GpLatentModel model = loadGpModelFile(modelPath);
  Cmu35Context data{loadCmu35(), {}};
  data.split = cmu35Gplvm59Split(data.benchmark.train, data.benchmark.test);
  if (model.outputDim() != kCmu35Gplvm59Columns ||
      model.sequences().size() != data.split.train.ranges.size() ||
      model.rows() != data.split.train.values.rows())
    throw UsageError("model '" + modelPath + "' was not trained on the cmu35 training split (" +
                     std::to_string(model.sequences().size()) + " sequences, " +
                     std::to_string(model.rows()) + " x " + std::to_string(model.outputDim()) +
                     ")");
  const LatentDecoder decoder(model);

  Eigen::MatrixXd latent;
  Eigen::VectorXd times;
  Cmu35Trial rootTrial;
  Eigen::MatrixXd precedingRows;
  std::string description;
  if (arguments.has("path")) {
    const std::string pathFile = arguments.required("path");
    resolvePathFile(pathFile, file, data, decoder.trainingLatents());
    try {
      rootTrial = findCmu35Trial(data.benchmark, data.split, file.start);
    } catch (const std::invalid_argument& error) {
      throw ParseError(pathFile, 0, std::string("\"start\": ") + error.what());
    }
    if (file.interpolation == "gp") {
      if (model.kind() != LatentModelKind::Vgpds)
        throw ParseError(pathFile, 0,
                         "interpolation \"gp\" needs the temporal prior of a vgpds model; '" +
                             modelPath + "' is a " + latentModelName(model.kind()) + " model");
      const LatentPath spline(file.controls, PathInterpolation::Linear);  // for the frame times
      times = spline.frameTimes(file.frameRate);
      // Model time: the training time stamps advance by this much per frame.
      const RowRange first = model.sequences().front();
      const double step = first.size() > 1
                              ? model.times()(first.start + 1) - model.times()(first.start)
                              : kCmu35Gplvm59TimeStep;
      Eigen::VectorXd pinTimes(static_cast<Eigen::Index>(file.controls.size()));
      Eigen::MatrixXd pins(pinTimes.size(), model.latentDim());
      for (size_t i = 0; i < file.controls.size(); ++i) {
        pinTimes(static_cast<Eigen::Index>(i)) = file.controls[i].time * file.frameRate * step;
        pins.row(static_cast<Eigen::Index>(i)) = file.controls[i].point;
      }
      latent = conditionedPath(model, pinTimes, pins, times * file.frameRate * step).mean;
    } else {
      const LatentPath path(file.controls, parsePathInterpolation(file.interpolation));
      times = path.frameTimes(file.frameRate);
      latent = path.sample(times);
    }
    description = std::to_string(file.controls.size()) + " control points, " + file.interpolation;
  } else if (arguments.has("prior")) {
    if (model.kind() != LatentModelKind::Vgpds)
      throw UsageError("--prior needs the temporal prior of a vgpds model; '" + modelPath +
                       "' is a " + latentModelName(model.kind()) + " model");
    const int frames = static_cast<int>(std::floor(priorSeconds * 30.0 + 1e-6)) + 1;
    times = Eigen::VectorXd::LinSpaced(frames, 0.0, (frames - 1) / 30.0);
    const RowRange first = model.sequences().front();
    const double step = first.size() > 1
                            ? model.times()(first.start + 1) - model.times()(first.start)
                            : kCmu35Gplvm59TimeStep;
    latent = samplePriorPath(model, times * 30.0 * step, static_cast<std::uint64_t>(seedValue));
    rootTrial = findCmu35Trial(data.benchmark, data.split, "35_01");
    description = "a draw from the temporal prior, seed " + arguments.value("seed", "1");
  } else {
    const std::string spec = arguments.required("transition");
    const size_t comma = spec.find(',');
    if (comma == std::string::npos)
      throw UsageError("--transition must be TRIAL:ROW,TRIAL:ROW, got '" + spec + "'");
    FrameReference from, to;
    try {
      from = parseFrameReference(data, spec.substr(0, comma));
      to = parseFrameReference(data, spec.substr(comma + 1));
    } catch (const std::invalid_argument& error) {
      throw UsageError(std::string("--transition: ") + error.what());
    }
    const LatentTransition transition =
        latentTransition(decoder, model.sequences(), from.trainingRow, to.trainingRow);
    latent = transition.path;
    times = Eigen::VectorXd::LinSpaced(latent.rows(), 0.0, (latent.rows() - 1) / 30.0);
    rootTrial = from.trial;
    precedingRows = data.split.train.values.middleRows(from.trial.range.start, from.row);
    std::set<std::string> trials;
    for (int row : transition.route)
      for (size_t s = 0; s < model.sequences().size(); ++s)
        if (row >= model.sequences()[s].start && row < model.sequences()[s].end)
          trials.insert(data.split.train.sequenceNames[s]);
    description = "transition " + spec + " through " + std::to_string(transition.route.size()) +
                  " training frames of " + std::to_string(trials.size()) + " trials";
  }
  const DecodedPoints decoded = decoder.decode(latent);
  Eigen::MatrixXd rows = decoded.mean;
  if (continueFrames > 0) {
    const Crbm crbm = loadCrbmFile(arguments.required("crbm"));
    CrbmGenerationOptions options;
    options.seed = static_cast<std::uint64_t>(seedValue);
    // Its seed frames: the authored motion, preceded by the real rows where it is too short.
    Eigen::MatrixXd history(precedingRows.rows() + rows.rows(), kCmu35Gplvm59Columns);
    history.topRows(precedingRows.rows()) = precedingRows;
    history.bottomRows(rows.rows()) = rows;
    const Eigen::MatrixXd more = continueWithCrbm(
        crbm, history, static_cast<int>(history.rows()) - 1, continueFrames, options);
    Eigen::MatrixXd all(rows.rows() + more.rows(), rows.cols());
    all << rows, more;
    rows = std::move(all);
  }
  if (arguments.has("plant-feet"))
    plantFeet(data.benchmark, rootTrial, static_cast<int>(precedingRows.rows()), rows, std::cout);
  writeCmu35Motion(out, data.benchmark, rootTrial, precedingRows, rows);
  if (arguments.has("latent"))
    writeLatentCsv(arguments.required("latent"), times, latent, decoded.variance);

  const double p95 = decoder.trainingVarianceQuantile(0.95);
  const Eigen::Index above = (decoded.variance.array() > p95).count();
  std::cout << std::setprecision(4) << "authored       " << latent.rows() << " frames ("
            << description << ")\n"
            << "variance       mean " << decoded.variance.mean() << ", max "
            << decoded.variance.maxCoeff() << " (training frames: median "
            << decoder.trainingVarianceQuantile(0.5) << ", 95th percentile " << p95 << ")\n"
            << "above p95      " << above << " of " << latent.rows() << " frames\n";
  if (continueFrames > 0)
    std::cout << "continued      " << continueFrames << " frames with the CRBM "
              << arguments.required("crbm") << "\n";
  std::cout << "wrote          " << out << "\n";
  // The same detail, cleanup and reports as `generate` (the file is rewritten atomically).
  if (arguments.has("physics") || arguments.has("detail"))
    motionlab::cli::reportGeneratedMotion(out, {arguments.has("detail"), arguments.has("physics")},
                                          std::cout);
  return 0;
}

}  // namespace

const bool kAuthorVerbsRegistered = registerVerbs({
    {"author", "make motion in a GP model's latent space (a path of control points, a transition)",
     kAuthorUsage, author},
});
