// motionlab-cli verbs for data: dataset info/export, convert, baseline (demo: verbs_demo.cpp).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "arguments.h"
#include "column_errors.h"
#include "core/experiments/nearest_neighbour.h"
#include "core/motion/cmu35_representation.h"
#include "core/motion/skeleton_conversion.h"
#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/cmu35.h"
#include "io/cmu35_export.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/parse_error.h"
#include "verbs.h"

namespace fs = std::filesystem;
using namespace motionlab;
using motionlab::cli::Arguments;
using motionlab::cli::registerVerbs;
using motionlab::cli::UsageError;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

std::string joined(const std::vector<std::string>& items, const std::string& separator = " ") {
  std::string result;
  for (const std::string& item : items) result += (result.empty() ? "" : separator) + item;
  return result;
}

// ---- dataset info / export ---------------------------------------------------------------

// Six significant digits (23.9998, 120, 0.5), and whole numbers in full above a million
// instead of an exponent (10000000, not 1e+07).
std::string frameRateText(double rate) {
  std::ostringstream text;
  if (rate >= 1e6)
    text << std::fixed << std::setprecision(0) << rate;
  else
    text << std::setprecision(6) << rate;
  return text.str();
}

const char* const kDatasetInfoUsage =
    "usage: motionlab-cli dataset info <file or built-in name> [--skeleton FILE.asf]\n"
    "\n"
    "Prints the sequences, frames, dimensions, frame rate and skeleton of a data set.\n"
    "Built-in: cmu35 (CMU subject 35 walks and jogs, raw 62 channels at 30 fps).\n"
    "Files: .bvh, .amc (its .asf is found beside it or given with --skeleton), .asf, .csv.\n";

int datasetInfo(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"skeleton"}, {});
  arguments.expectPositional(1, "data set (a file or 'cmu35')");
  const Dataset dataset = openDataset(arguments.positional()[0], arguments.value("skeleton", ""));
  std::cout << "Data set     " << dataset.name << "\n";
  if (!dataset.description.empty()) std::cout << "Description  " << dataset.description << "\n";
  std::cout << "Sequences    " << dataset.sequences.size() << "\n";
  std::cout << "Frames       " << dataset.totalFrames() << "\n";
  std::cout << "Dimensions   " << dataset.dimension() << "\n";
  std::cout << "Frame rate   "
            << (dataset.frameRate > 0 ? frameRateText(dataset.frameRate) + " fps" : "unknown")
            << "\n";
  std::cout << "Skeleton     " << dataset.skeletonSummary() << "\n";
  if (dataset.sequences.empty()) return 0;
  std::cout << "\n"
            << std::left << std::setw(16) << "sequence" << std::right << std::setw(8) << "frames"
            << std::setw(10) << "seconds"
            << "  labels\n";
  for (const Sequence& sequence : dataset.sequences) {
    std::cout << std::left << std::setw(16) << sequence.name << std::right << std::setw(8)
              << sequence.frames.rows();
    if (dataset.frameRate > 0)
      std::cout << std::setw(10) << std::fixed << std::setprecision(2)
                << sequence.frames.rows() / dataset.frameRate;
    else
      std::cout << std::setw(10) << "-";
    std::cout << "  " << joined(sequence.labels) << "\n";
  }
  return 0;
}

const char* const kDatasetExportUsage =
    "usage: motionlab-cli dataset export <file or cmu35> --out FILE.csv\n"
    "                                    [--representation raw|gplvm59] [--split train|test|all]\n"
    "\n"
    "Writes a CSV: one header line of column names, then one row per frame, full precision.\n"
    "  --representation raw      the data set's own channels (default), with a 'sequence' column\n"
    "  --representation gplvm59  CMU-35 only: the 59-dim GP-LVM/VGPDS representation (radians);\n"
    "                            --split train = 2613 rows of the 31 training trials,\n"
    "                            --split test = 124 rows of trial 35_29\n"
    "  --split                   cmu35: train, test or all (default all for raw, train for "
    "gplvm59)\n";

int datasetExport(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"out", "representation", "split", "skeleton"}, {});
  arguments.expectPositional(1, "data set (a file or 'cmu35')");
  const std::string source = arguments.positional()[0];
  const std::string out = arguments.required("out");
  const std::string representation = arguments.choice("representation", {"raw", "gplvm59"}, "raw");
  if (representation == "gplvm59") {
    if (source != "cmu35")
      throw UsageError("--representation gplvm59 exists for the cmu35 data set only");
    const std::string split = arguments.choice("split", {"train", "test"}, "train");
    const Cmu35Benchmark benchmark = loadCmu35();
    const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
    const Cmu35Gplvm59& chosen = split == "train" ? rows.train : rows.test;
    writeCsvFile(out, chosen.columnNames, chosen.values);
    std::cerr << "wrote " << chosen.values.rows() << " x " << chosen.values.cols() << " ("
              << chosen.sequenceNames.size() << " sequences) to " << out << "\n";
    return 0;
  }
  const Dataset dataset = openDataset(source, arguments.value("skeleton", ""));
  const std::string split = arguments.choice("split", {"train", "test", "all"}, "all");
  std::vector<const Sequence*> chosen;
  for (const Sequence& sequence : dataset.sequences) {
    if (split == "all" || sequence.hasLabel(split)) chosen.push_back(&sequence);
  }
  if (chosen.empty())
    throw UsageError("data set '" + dataset.name + "' has no sequence in split '" + split + "'");
  // A leading text column names each row's sequence, so the CSV reads back into sequences.
  std::vector<std::string> columns{"sequence"};
  columns.insert(columns.end(), dataset.channelNames.begin(), dataset.channelNames.end());
  Eigen::Index rows = 0;
  for (const Sequence* sequence : chosen) rows += sequence->frames.rows();
  Eigen::MatrixXd stacked(rows, dataset.dimension());
  std::vector<std::string> names;
  Eigen::Index row = 0;
  for (const Sequence* sequence : chosen) {
    stacked.middleRows(row, sequence->frames.rows()) = sequence->frames;
    row += sequence->frames.rows();
    names.insert(names.end(), static_cast<size_t>(sequence->frames.rows()), sequence->name);
  }
  writeCsvFile(out, columns, stacked, names);
  std::cerr << "wrote " << stacked.rows() << " x " << stacked.cols() << " (" << chosen.size()
            << " sequences) to " << out << "\n";
  return 0;
}

// ---- convert ----------------------------------------------------------------------------

const char* const kConvertUsage =
    "usage: motionlab-cli convert IN --out OUT [--skeleton FILE.asf] [--fps F] [--order ZYX] "
    "[--units asf|metres] [--force]\n"
    "\n"
    "Converts motion between Acclaim (.asf + .amc) and BVH, preserving every joint position.\n"
    "  IN.amc -> OUT.bvh   the skeleton is IN's .asf (found beside it, or --skeleton)\n"
    "  IN.bvh -> OUT.amc   also writes OUT.asf beside OUT.amc (refuses to replace an existing\n"
    "                      .asf unless --force)\n"
    "  .amc -> .amc and .bvh -> .bvh rewrite the file in MotionLab's standard layout.\n"
    "  --fps    frame rate written to a BVH made from an AMC (AMC stores none; default 120,\n"
    "           the CMU capture rate)\n"
    "  --order  BVH rotation channel order for converted joints (default ZYX, the order\n"
    "           Blender imports most exactly)\n"
    "  --units  lengths of a BVH made from an AMC: asf (as in the ASF, default) or metres\n"
    "           (Acclaim / CMU convention: inches times the ASF's ':units length' factor)\n"
    "Outputs are written atomically: on any error no partial file is left behind.\n";

int convert(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"out", "skeleton", "fps", "order", "units"}, {"force"});
  arguments.expectPositional(1, "input file");
  const std::string in = arguments.positional()[0];
  const std::string out = arguments.required("out");
  const std::string inType = lowerExtension(in), outType = lowerExtension(out);
  if ((inType != ".amc" && inType != ".bvh") || (outType != ".amc" && outType != ".bvh"))
    throw UsageError("convert reads and writes .amc or .bvh files");
  std::error_code error;
  if (fs::exists(out, error) && fs::equivalent(in, out, error))
    throw UsageError("output would overwrite the input");
  const double fps = arguments.number("fps", 120.0);
  if (fps <= 0 || fps > 100000) throw UsageError("--fps must be positive and at most 100000");
  const std::string order = arguments.value("order", "ZYX");
  try {
    parseRotationOrder(order);
  } catch (const std::invalid_argument&) {
    throw UsageError("--order '" + order + "' is not a permutation of XYZ");
  }

  const std::string units = arguments.choice("units", {"asf", "metres"}, "asf");
  if (units != "asf" && (inType != ".amc" || outType != ".bvh"))
    throw UsageError("--units applies to AMC -> BVH conversions");
  if (inType == ".amc") {
    const Dataset dataset = openDataset(in, arguments.value("skeleton", ""));
    const AsfSkeleton& skeleton = std::get<AsfSkeleton>(*dataset.skeleton);
    const Eigen::MatrixXd& frames = dataset.sequences.front().frames;
    try {
      if (outType == ".amc") {
        writeAmcFile(out, skeleton, frames);
      } else {
        BvhConversion converted = asfToBvh(skeleton, frames, order);
        if (units == "metres")
          scaleBvhLengths(converted.skeleton, converted.frames, asfLengthToMetres(skeleton));
        writeBvhFile(
            out, BvhMotion{std::move(converted.skeleton), std::move(converted.frames), 1.0 / fps});
      }
    } catch (const std::invalid_argument& failure) {  // what the writers refuse, named by input
      throw ParseError(in, 0, std::string("cannot convert: ") + failure.what());
    }
    std::cerr << "wrote " << frames.rows() << " frames to " << out << "\n";
    return 0;
  }
  BvhMotion motion = readBvh(in);
  if (outType == ".bvh") {
    try {
      writeBvhFile(out, motion);
    } catch (const std::invalid_argument& failure) {
      throw ParseError(in, 0, std::string("cannot convert: ") + failure.what());
    }
    std::cerr << "wrote " << motion.frames.rows() << " frames to " << out << "\n";
    return 0;
  }
  AsfConversion converted;
  try {
    converted = bvhToAsf(motion.skeleton, motion.frames);
  } catch (const std::invalid_argument& failure) {
    throw ParseError(in, 0, failure.what());
  }
  const std::string asfPath =
      (fs::path(out).parent_path() / (fs::path(out).stem().string() + ".asf")).string();
  const bool asfExisted = fs::exists(asfPath, error);
  if (asfExisted && !arguments.has("force"))
    throw UsageError("'" + asfPath +
                     "' exists; the AMC needs its own skeleton there (use --force to replace it)");
  try {
    writeAsfAmcFiles(asfPath, out, converted.skeleton, converted.frames);  // both or neither
  } catch (const std::invalid_argument& failure) {
    throw ParseError(in, 0, std::string("cannot convert: ") + failure.what());
  }
  std::cerr << "wrote " << converted.frames.rows() << " frames to " << out
            << " and the skeleton to " << asfPath << " (the BVH's " << std::setprecision(6)
            << 1.0 / motion.frameTime << " fps is not stored in AMC)\n";
  return 0;
}

// ---- baseline -----------------------------------------------------------------------------

// The survey's figures as it prints them (its precision, not ours).
struct PublishedRow {
  std::string legSc, legRa, bodySc, bodyRa;
};
// The survey's Table 1 prints the normalised-distance figures under "NN sc." and the
// centred-units ones under "NN" (see PREPROCESSING.md section 6); we name them by what
// they compute and show the survey's label beside them.
const std::map<std::string, PublishedRow> kPublished = {
    {"nn", {"13.5", "4.44", "20.8", "2.62"}}, {"nn-scaled", {"14.0", "4.11", "30.9", "3.20"}}};

NeighbourSpace spaceOf(const std::string& method) {
  return method == "nn" ? NeighbourSpace::Normalised : NeighbourSpace::CentredOriginal;
}

std::string describe(const std::string& method) {
  return method == "nn" ? "distances on normalised data; the survey's 'NN sc.' row"
                        : "distances on centred original units; the survey's 'NN' row";
}

const char* const kBaselineUsage =
    "usage: motionlab-cli baseline cmu35 --missing leg|body --method nn|nn-scaled [--predictions "
    "FILE.csv]\n"
    "\n"
    "Nearest-neighbour reconstruction of frames 63..124 of test trial 35_29 with the right leg\n"
    "(7 columns) or the upper body (30 columns) missing, scored with Taylor's scaled-space\n"
    "error (SC) and the RMS angle error in degrees (RA).\n"
    "  --method nn         distances on normalised data (the survey prints it as 'NN sc.')\n"
    "  --method nn-scaled  distances on centred original units (the survey's 'NN')\n"
    "  --predictions F     write the predicted block (62 frames x missing columns, radians) as "
    "CSV\n"
    "  --by-column         each missing column's share of SC (constant offset and the rest)\n";

int baseline(const std::vector<std::string>& args) {
  const Arguments arguments(args, {"missing", "method", "predictions"}, {"by-column"});
  arguments.expectPositional(1, "benchmark name (cmu35)");
  if (arguments.positional()[0] != "cmu35") throw UsageError("the only benchmark is 'cmu35'");
  const std::string missing = arguments.choice("missing", {"leg", "body"});
  const std::string method = arguments.choice("method", {"nn", "nn-scaled"});
  const Cmu35Benchmark benchmark = loadCmu35();
  const Cmu35Gplvm59Split rows = cmu35Gplvm59Split(benchmark.train, benchmark.test);
  const std::vector<int> columns = missing == "leg" ? legIndices() : bodyIndices();
  const NearestNeighbourReconstruction result = nearestNeighbourReconstruction(
      rows.train.values, rows.test.values, columns, benchmark.taylorScale, spaceOf(method));
  const PublishedRow& published = kPublished.at(method);
  std::cout << "CMU-35 " << missing << " reconstruction, method " << method << " ("
            << describe(method) << ")\n";
  std::cout << std::fixed << std::setprecision(4) << "SC " << result.errors.taylorScaled
            << "   (published " << std::setprecision(2)
            << (missing == "leg" ? published.legSc : published.bodySc) << ")\n"
            << std::setprecision(4) << "RA " << result.errors.rmsAngleDegrees << "   (published "
            << std::setprecision(2) << (missing == "leg" ? published.legRa : published.bodyRa)
            << ")\n";
  if (arguments.has("predictions"))
    writeCmu35BlockPrediction(arguments.required("predictions"), rows.test, columns,
                              result.predicted);
  if (arguments.has("by-column"))
    motionlab::cli::printColumnErrors(std::cout, result.errors.columns);
  return 0;
}

// ---- dispatch ---------------------------------------------------------------------------

}  // namespace

// Registered at start-up; main() dispatches on the names.
const bool kDataVerbsRegistered = registerVerbs({
    {"dataset info", "sequences, frames, dimensions, frame rate, skeleton", kDatasetInfoUsage,
     datasetInfo},
    {"dataset export", "CSV export (raw channels or the 59-dim GP-LVM representation)",
     kDatasetExportUsage, datasetExport},
    {"convert", "ASF/AMC <-> BVH conversion preserving joint positions", kConvertUsage, convert},
    {"baseline", "nearest-neighbour reconstruction baselines on cmu35 (SC and RA)", kBaselineUsage,
     baseline},
});
