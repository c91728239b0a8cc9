// motionlab-cli verbs for physical plausibility: `physics report` (contacts, foot skating,
// ground penetration / float, joint limits, jerk, balance, and the gait report against the
// CMU-35 real walks) and `physics fix` (foot-skate, ground and joint-limit cleanup, with a
// before / after report). The measurements and corrections live in core/physics/.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include "arguments.h"
#include "core/motion/cmu35_representation.h"
#include "core/motion/gait_report.h"
#include "core/motion/motion_detail.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/bvh_channels.h"
#include "core/physics/foot_cleanup.h"
#include "core/physics/physics_report.h"
#include "core/physics/planted_root.h"
#include "core/physics/walk_gait.h"
#include "io/asf_amc.h"
#include "io/atomic_file.h"
#include "io/bvh.h"
#include "io/cmu35.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/parse_error.h"
#include "physics_summary.h"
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

// How a motion was read, so that a corrected one can be written back the same way.
enum class Origin { Asf, BvhFromAsf, BvhGeneric };

struct LoadedMotion {
  PhysicsMotion motion;
  Origin origin = Origin::Asf;
  std::string bvhOrder = "ZXY";  // BvhFromAsf: the rotation order of the file
  BvhMotion bvh;                 // BvhGeneric: the file as read
  bool cmu35Skeleton = false;    // the motion is on 35.asf: its training ranges apply
  std::string description;
};

std::string bundledSkeletonPath() { return bundledDataDirectory() + "/cmu35/35.asf"; }

bool isCmu35Skeleton(const AsfSkeleton& skeleton) {
  return skeleton.channelNames() == cmu35RawChannelNames();
}

struct LoadOptions {
  std::string skeletonPath;
  std::optional<double> frameRate, metresPerUnit;
};

LoadedMotion loadMotion(const std::string& source, const LoadOptions& options) {
  LoadedMotion loaded;
  PhysicsMotion& motion = loaded.motion;
  auto asfUnits = [&] {
    motion.metresPerUnit = asfLengthToMetres(motion.skeleton);
    motion.unitsSource = "ASF ':units length' (inches / length)";
  };
  if (source.rfind("cmu35:", 0) == 0) {
    const std::string trial = source.substr(6);
    const Cmu35Benchmark benchmark = loadCmu35();
    const Sequence* found = nullptr;
    for (const auto* list : {&benchmark.train, &benchmark.test})
      for (const Sequence& sequence : *list)
        if (sequence.name == trial) found = &sequence;
    if (!found) throw UsageError("cmu35 has no trial '" + trial + "' (35_01 .. 35_34)");
    motion.skeleton = benchmark.skeleton;
    motion.frames = found->frames;
    motion.frameRate = 30.0;
    asfUnits();
    loaded.description = "cmu35 trial " + trial + " (benchmark rows, 30 fps)";
  } else {
    const std::string type = lowerExtension(source);
    if (type == ".bvh") {
      BvhMotion bvh = readBvh(source);
      motion.frameRate = 1.0 / bvh.frameTime;
      std::string skeletonPath = options.skeletonPath;
      if (skeletonPath.empty()) {
        // A BVH that MotionLab wrote from 35.asf (generate, dataset export) is read through it.
        try {
          const AsfSkeleton cmu = readAsf(bundledSkeletonPath());
          if (bvhMatchesAsf(bvh.skeleton, cmu)) skeletonPath = bundledSkeletonPath();
        } catch (const ParseError&) {
          // No bundled data: read the BVH through its own joints.
        }
      }
      if (!skeletonPath.empty()) {
        motion.skeleton = readAsf(skeletonPath);
        if (!bvhMatchesAsf(bvh.skeleton, motion.skeleton, &loaded.bvhOrder))
          throw std::runtime_error(source + ": its skeleton is not the BVH form of " +
                                   skeletonPath + " (joints, offsets or channels differ)");
        motion.frames = asfFramesFromBvh(motion.skeleton, bvh.skeleton, bvh.frames);
        loaded.origin = Origin::BvhFromAsf;
        asfUnits();
        loaded.description = source + " (BVH on " + skeletonPath + ")";
      } else {
        AsfConversion converted = bvhToAsf(bvh.skeleton, bvh.frames);
        motion.skeleton = std::move(converted.skeleton);
        motion.frames = std::move(converted.frames);
        loaded.origin = Origin::BvhGeneric;
        std::string unitName;
        motion.metresPerUnit = inferMetresPerUnit(motion.skeleton, &unitName);
        motion.unitsSource = unitName + " (inferred from the leg length)";
        loaded.description =
            source + " (BVH, " + std::to_string(bvh.skeleton.joints.size()) + " joints)";
      }
      loaded.bvh = std::move(bvh);
    } else if (type == ".amc" || type == ".csv") {
      const std::string skeletonPath = !options.skeletonPath.empty() ? options.skeletonPath
                                       : type == ".csv"              ? bundledSkeletonPath()
                                                                     : std::string();
      if (type == ".amc") {
        // openDataset finds the .asf beside the file when --skeleton is absent.
        const Dataset dataset = openDataset(source, skeletonPath);
        motion.skeleton = std::get<AsfSkeleton>(*dataset.skeleton);
        motion.frames = dataset.sequences.at(0).frames;
        motion.frameRate = 120.0;
      } else {
        motion.skeleton = readAsf(skeletonPath);
        const CsvTable table = readCsv(source);
        if (table.columns != motion.skeleton.channelNames())
          throw ParseError(source, 1, "the columns are not the channels of " + skeletonPath);
        motion.frames = table.values;
        motion.frameRate = 30.0;
      }
      asfUnits();
      loaded.description = source;
    } else {
      throw UsageError("MOTION must be a .bvh, .amc or .csv file or cmu35:TRIAL, got '" + source +
                       "'");
    }
  }
  if (options.frameRate) motion.frameRate = *options.frameRate;
  if (options.metresPerUnit) {
    motion.metresPerUnit = *options.metresPerUnit;
    motion.unitsSource = "--unit";
  }
  loaded.cmu35Skeleton = loaded.origin != Origin::BvhGeneric && isCmu35Skeleton(motion.skeleton);
  motion.validate();
  return loaded;
}

void saveMotion(const std::string& path, const LoadedMotion& loaded,
                const Eigen::MatrixXd& frames) {
  const std::string type = lowerExtension(path);
  const PhysicsMotion& motion = loaded.motion;
  if (type == ".bvh") {
    if (loaded.origin == Origin::BvhGeneric) {
      BvhMotion out = loaded.bvh;
      out.frames = bvhFramesFromBvhToAsf(loaded.bvh.skeleton, loaded.bvh.frames, frames);
      writeBvhFile(path, out);
    } else {
      BvhConversion converted = asfToBvh(motion.skeleton, frames, loaded.bvhOrder);
      writeBvhFile(path, BvhMotion{std::move(converted.skeleton), std::move(converted.frames),
                                   1.0 / motion.frameRate});
    }
  } else if (type == ".amc" || type == ".csv") {
    if (loaded.origin == Origin::BvhGeneric)
      throw UsageError("a BVH read without an ASF skeleton can only be written as .bvh");
    if (type == ".amc")
      writeAmcFile(path, motion.skeleton, frames);
    else
      writeCsvFile(path, motion.skeleton.channelNames(), frames);
  } else {
    throw UsageError("--out must end in .bvh, .amc or .csv, got '" + path + "'");
  }
}

// ---- the CMU-35 references: training ranges and the real walks' gait ----------------------

struct References {
  std::vector<DofRange> ranges;  // 0.5-99.5% of the 31 training trials
  GaitReference walks;           // training walks, 30 fps, same code
  SwingProfile swing;            // the training walks' swing clearance (25% per phase bin)
  std::vector<Eigen::MatrixXd> walkFrames;  // the training walks' channels, 30 fps (--detail)
};

const References& cmu35References(const ContactOptions& contact) {
  static std::optional<References> cached;
  if (cached) return *cached;
  const Cmu35Benchmark benchmark = loadCmu35();
  References references;
  Eigen::Index rows = 0;
  for (const Sequence& s : benchmark.train) rows += s.frames.rows();
  Eigen::MatrixXd stacked(rows, benchmark.skeleton.channelCount());
  rows = 0;
  std::vector<GaitMeasures> walks;
  std::vector<PhysicsMotion> walkMotions;
  for (const Sequence& s : benchmark.train) {
    stacked.middleRows(rows, s.frames.rows()) = s.frames;
    rows += s.frames.rows();
    if (s.labels.empty() || s.labels.front() != "walk") continue;
    PhysicsMotion walk{benchmark.skeleton, s.frames, 30.0, asfLengthToMetres(benchmark.skeleton),
                       ""};
    std::array<FootTrack, 2> tracks;
    PhysicsReportOptions options;
    options.contact = contact;
    physicsReport(walk, options, &tracks);
    walks.push_back(gaitOfMotion(walk, tracks).tail);
    references.walkFrames.push_back(s.frames);
    walkMotions.push_back(std::move(walk));
  }
  references.swing = swingProfile(walkMotions, contact);
  references.ranges = empiricalRanges(benchmark.skeleton.channelNames(), stacked);
  references.walks = gaitReference(walks);
  cached = std::move(references);
  return *cached;
}

// ---- options shared by report and fix ---------------------------------------------------

const std::set<std::string> kMeasureOptions = {
    "skeleton",      "json",           "fps",          "unit",       "floor", "contact-height",
    "contact-speed", "contact-window", "contact-exit", "contact-min"};

double positiveNumber(const Arguments& arguments, const std::string& option, double fallback) {
  const double value = arguments.number(option, fallback);
  if (!(value > 0.0) || !std::isfinite(value))
    throw UsageError("--" + option + " must be a positive number, got " +
                     arguments.value(option, ""));
  return value;
}

LoadOptions loadOptions(const Arguments& arguments) {
  LoadOptions options;
  options.skeletonPath = arguments.value("skeleton", "");
  if (arguments.has("fps")) options.frameRate = positiveNumber(arguments, "fps", 30.0);
  if (arguments.has("unit")) options.metresPerUnit = positiveNumber(arguments, "unit", 1.0);
  return options;
}

ContactOptions contactOptions(const Arguments& arguments) {
  ContactOptions contact;
  contact.heightThreshold = positiveNumber(arguments, "contact-height", contact.heightThreshold);
  contact.speedThreshold = positiveNumber(arguments, "contact-speed", contact.speedThreshold);
  const double window = positiveNumber(arguments, "contact-window", contact.speedWindow);
  if (window != std::floor(window) || window > 1000)
    throw UsageError("--contact-window must be a whole number of frames (1..1000)");
  contact.speedWindow = static_cast<int>(window);
  contact.exitFactor = arguments.number("contact-exit", contact.exitFactor);
  if (!(contact.exitFactor >= 1.0)) throw UsageError("--contact-exit must be at least 1");
  contact.minimumSeconds = arguments.number("contact-min", contact.minimumSeconds);
  if (!(contact.minimumSeconds >= 0.0)) throw UsageError("--contact-min must be >= 0 seconds");
  return contact;
}

void checkParent(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code error;
  if (!parent.empty() && !fs::is_directory(parent, error))
    throw std::runtime_error(path + ": the folder '" + parent.string() + "' does not exist");
}

std::string fixedText(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

// The report of a loaded motion, with the training ranges when it is on 35.asf.
PhysicsReport reportOf(const LoadedMotion& loaded, const ContactOptions& contact,
                       const GroundModel* ground, const double* floor,
                       std::array<FootTrack, 2>* tracks, const PhysicsMotion* other = nullptr) {
  PhysicsReportOptions options;
  options.contact = contact;
  options.ground = ground;
  options.floorHeight = floor;
  if (loaded.cmu35Skeleton) options.empirical = &cmu35References(contact).ranges;
  return physicsReport(other ? *other : loaded.motion, options, tracks);
}

struct FixOutcome {
  std::vector<PhysicsReport> reports;  // before, after
  GaitReport gaitAfter;
  CleanupResult cleanup;
  double seconds = 0.0;  // report + cleanup + report
};

FixOutcome fixMotion(const LoadedMotion& loaded, const CleanupOptions& cleanupOptions,
                     const double* floor) {
  FixOutcome outcome;
  // The training ranges are loaded once, before the clock starts: the timing is per motion.
  if (loaded.cmu35Skeleton) cmu35References(cleanupOptions.contact);
  const auto start = std::chrono::steady_clock::now();
  outcome.reports.push_back(reportOf(loaded, cleanupOptions.contact, nullptr, floor, nullptr));
  outcome.cleanup = cleanupMotion(loaded.motion, cleanupOptions);
  PhysicsMotion fixedMotion = loaded.motion;
  fixedMotion.frames = outcome.cleanup.frames;
  std::array<FootTrack, 2> tracks;
  outcome.reports.push_back(reportOf(loaded, cleanupOptions.contact, &outcome.cleanup.ground,
                                     nullptr, &tracks, &fixedMotion));
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.gaitAfter = gaitOfMotion(fixedMotion, tracks);
  return outcome;
}

void printCleanup(std::ostream& out, const FixOutcome& o, int frames) {
  out << "Cleanup          " << o.cleanup.framesChanged << " of " << frames << " frames changed, "
      << o.cleanup.clampedValues << " values clamped to ASF limits, " << o.cleanup.framesRaised
      << " frames raised, " << o.cleanup.legValuesOutsideLimits
      << " femur/tibia values left past a limit by the IK, root shifted at most "
      << fixedText(1000.0 * o.cleanup.maxRootShift, 1) << " mm, largest planted residual "
      << fixedText(1000.0 * o.cleanup.maxResidual, 2) << " mm, " << o.cleanup.framesLifted
      << " frames with a swing foot lifted to the CMU-35 walks' clearance (at most "
      << fixedText(1000.0 * o.cleanup.maxLift, 1) << " mm)\n"
      << "Timing           report + cleanup + report " << fixedText(1000.0 * o.seconds / frames, 3)
      << " ms per frame (" << fixedText(o.seconds, 3) << " s)\n";
}

// ---- physics report ---------------------------------------------------------------------

const char* const kReportUsage =
    "usage: motionlab-cli physics report MOTION [--skeleton F.asf] [--json OUT] [--fps R]\n"
    "                                    [--unit M] [--floor H] [--contact-height H]\n"
    "                                    [--contact-speed V] [--contact-window N]\n"
    "                                    [--contact-exit F] [--contact-min S]\n"
    "\n"
    "The physics report of a motion (core/physics): per foot the contacts (planted while the\n"
    "lowest sole point is below H m and the ball's horizontal speed, averaged over N frames, is\n"
    "below V m/s; leaving at F x either; at least S s), the largest horizontal drift within a\n"
    "planted span (mm), the skating ratio (frames with a foot below H moving faster than V),\n"
    "ground penetration and float (mm beyond 5 mm, mean over frames), joint values outside the\n"
    "ASF limits and outside the 0.5-99.5% range of the CMU-35 training trials (motions on\n"
    "35.asf), mean jerk of the joint positions (m/s^3) and where it lies (the root, the feet's\n"
    "ankle / ball / toe, the other bone ends such as head and hands, the rest) and balance (de\n"
    "Leva 1996 centre of mass over the planted feet in slow frames); then the gait report (root\n"
    "speed, cadence, step length, knee and hip flexion ranges) per 2 s window against the\n"
    "CMU-35 training walks.\n"
    "  MOTION          .amc (120 fps; its .asf beside it or --skeleton), .bvh (MotionLab BVHs of\n"
    "                  35.asf are read through it; others through their own joints, units\n"
    "                  inferred from the leg length), .csv (35.asf channels, 30 fps) or\n"
    "                  cmu35:TRIAL (the benchmark's raw rows, 30 fps)\n"
    "  --skeleton F    the ASF of an .amc / .csv, or the ASF a .bvh was written from\n"
    "  --fps R         frame rate (generated .amc files are 30 fps)\n"
    "  --unit M        metres per skeleton unit (ASF default: 0.0254 / ':units length')\n"
    "  --floor H       floor height in metres (default: fitted to the lowest foot points)\n"
    "  --contact-*     thresholds above (defaults 0.05 m, 0.5 m/s, 5 frames, 1.5, 0.1 s)\n"
    "  --json OUT      also write the report as JSON\n";

int physicsReportVerb(const std::vector<std::string>& args) {
  const Arguments arguments(args, kMeasureOptions, {});
  arguments.expectPositional(1, "MOTION");
  const ContactOptions contact = contactOptions(arguments);
  std::optional<double> floor;
  if (arguments.has("floor")) floor = arguments.number("floor", 0.0);
  if (arguments.has("json")) checkParent(arguments.required("json"));
  const LoadedMotion loaded = loadMotion(arguments.positional()[0], loadOptions(arguments));
  std::array<FootTrack, 2> tracks;
  const PhysicsReport report =
      reportOf(loaded, contact, nullptr, floor ? &*floor : nullptr, &tracks);
  std::cout << "Motion           " << loaded.description << "\n"
            << formatPhysicsReports({"motion"}, {report});
  const GaitReport gait = gaitOfMotion(loaded.motion, tracks);
  std::cout << formatGaitReport(gait, &cmu35References(contact).walks);
  if (arguments.has("json")) {
    const std::string path = arguments.required("json");
    writeFileAtomically(path, [&](std::ostream& file) { file << physicsReportJson(report); });
    std::cout << "JSON             " << path << "\n";
  }
  return 0;
}

// ---- physics fix ------------------------------------------------------------------------

const char* const kFixUsage =
    "usage: motionlab-cli physics fix MOTION --out FIXED.bvh|amc|csv [--no-skate] [--no-ground]\n"
    "                                 [--no-limits] [--no-clearance] [--blend N]\n"
    "                                 [--skeleton F.asf] [--json OUT]\n"
    "                                 [--fps R] [--unit M] [--floor H] [--contact-* ...]\n"
    "\n"
    "Cleans up a motion (core/physics/foot_cleanup.h) and prints the physics report before and\n"
    "after, on the same floor: joint values clamped to the ASF limits; the root raised where a\n"
    "foot point is below the floor (blended); foot skating removed in the manner of Kovar et al.\n"
    "2002 (one target per planted span, the root moved only as far as a target needs, analytic\n"
    "two-bone leg IK keeping the bone lengths and the knee's side, the foot's orientation kept,\n"
    "the change faded over N frames either side, default 4); on the CMU-35 skeleton, each swing\n"
    "between two planted spans lifted to at least the CMU-35 walks' swing clearance (the 25%\n"
    "ball height per phase of the swing; --no-clearance leaves it). The result is the same "
    "skeleton\n"
    "with new channels (a BVH without --skeleton keeps its own joints and can only be written\n"
    "as .bvh). MOTION and the other options as for `physics report`; --json writes the after\n"
    "report.\n";

int physicsFixVerb(const std::vector<std::string>& args) {
  std::set<std::string> valueOptions = kMeasureOptions;
  valueOptions.insert({"out", "blend"});
  const Arguments arguments(args, valueOptions,
                            {"no-skate", "no-ground", "no-limits", "no-clearance"});
  arguments.expectPositional(1, "MOTION");
  const std::string out = arguments.required("out");
  const std::string type = lowerExtension(out);
  if (type != ".bvh" && type != ".amc" && type != ".csv")
    throw UsageError("--out must end in .bvh, .amc or .csv, got '" + out + "'");
  checkParent(out);
  if (arguments.has("json")) checkParent(arguments.required("json"));
  CleanupOptions options;
  options.contact = contactOptions(arguments);
  options.skate = !arguments.has("no-skate");
  options.ground = !arguments.has("no-ground");
  options.limits = !arguments.has("no-limits");
  const double blend = arguments.number("blend", options.blendFrames);
  if (!(blend >= 0.0 && blend <= 100.0) || blend != std::floor(blend))
    throw UsageError("--blend must be a whole number of frames (0..100)");
  options.blendFrames = static_cast<int>(blend);
  std::optional<double> floor;
  if (arguments.has("floor")) floor = arguments.number("floor", 0.0);
  options.floorHeight = floor ? &*floor : nullptr;
  const LoadedMotion loaded = loadMotion(arguments.positional()[0], loadOptions(arguments));
  // The swing clearance comes from the CMU-35 walks: for motion on their skeleton.
  if (!arguments.has("no-clearance") && loaded.cmu35Skeleton)
    options.swingClearance = &cmu35References(options.contact).swing;
  if (loaded.origin == Origin::BvhGeneric && type != ".bvh")
    throw UsageError("a BVH read without an ASF skeleton can only be written as .bvh");
  const FixOutcome outcome = fixMotion(loaded, options, floor ? &*floor : nullptr);
  saveMotion(out, loaded, outcome.cleanup.frames);
  std::cout << "Motion           " << loaded.description << "\n"
            << formatPhysicsReports({"before", "after"}, outcome.reports);
  printCleanup(std::cout, outcome, static_cast<int>(loaded.motion.frames.rows()));
  std::cout << formatGaitReport(outcome.gaitAfter, &cmu35References(options.contact).walks)
            << "Saved            " << out << "\n";
  if (arguments.has("json")) {
    const std::string path = arguments.required("json");
    writeFileAtomically(path,
                        [&](std::ostream& file) { file << physicsReportJson(outcome.reports[1]); });
    std::cout << "JSON             " << path << "\n";
  }
  return 0;
}

}  // namespace

namespace motionlab::cli {

void reportGeneratedMotion(const std::string& path, const GeneratedMotionSteps& steps,
                           std::ostream& out) {
  LoadOptions options;
  options.frameRate = 30.0;
  if (lowerExtension(path) != ".bvh") options.skeletonPath = bundledSkeletonPath();
  LoadedMotion loaded = loadMotion(path, options);
  const ContactOptions contact;
  if (steps.detail) {
    if (!loaded.cmu35Skeleton)
      throw std::runtime_error(path + ": --detail needs a motion on the CMU-35 skeleton");
    const References& references = cmu35References(contact);
    const double before = meanJerk(computePositions(loaded.motion), loaded.motion.frameRate);
    const auto start = std::chrono::steady_clock::now();
    const DetailResult detail = transferDetail(loaded.motion.frames, references.walkFrames,
                                               detailChannels(loaded.motion.skeleton));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    saveMotion(path, loaded, detail.frames);
    loaded.motion.frames = detail.frames;
    const double after = meanJerk(computePositions(loaded.motion), loaded.motion.frameRate);
    out << "Detail           the high band (above ~5 Hz) of the " << references.walkFrames.size()
        << " CMU-35 training walks, " << detail.segments << " runs of real frames, match "
        << fixedText(detail.meanMatchDistance, 2) << " deviations; mean jerk "
        << fixedText(before, 1) << " -> " << fixedText(after, 1) << " m/s^3 ("
        << fixedText(1000.0 * seconds, 0) << " ms)\n";
    if (detail.meanMatchDistance > kPoorDetailMatch)
      out << "note             the walks match this motion poorly (walks match at 0.6-0.9): its\n"
             "                 detail is a walk's, not this motion's own kind\n";
  }
  if (!steps.fix) {
    // The motion is written already: a report that cannot be made is said, not fatal.
    try {
      std::array<FootTrack, 2> tracks;
      const PhysicsReport report = reportOf(loaded, contact, nullptr, nullptr, &tracks);
      out << formatPhysicsReports({"generated"}, {report})
          << formatGaitReport(gaitOfMotion(loaded.motion, tracks), &cmu35References(contact).walks);
    } catch (const std::invalid_argument& error) {
      out << "Physics          no report: " << error.what() << "\n";
    }
    return;
  }
  CleanupOptions cleanup;
  cleanup.swingClearance = &cmu35References(contact).swing;
  const FixOutcome outcome = fixMotion(loaded, cleanup, nullptr);
  saveMotion(path, loaded, outcome.cleanup.frames);
  out << formatPhysicsReports({"generated", "cleaned"}, outcome.reports);
  printCleanup(out, outcome, static_cast<int>(loaded.motion.frames.rows()));
  out << formatGaitReport(outcome.gaitAfter, &cmu35References(contact).walks)
      << "Physics          cleaned motion written to " << path << "\n";
}

double cmu35WalkCadence() { return cmu35References(ContactOptions{}).walks.cadence.mean; }

void plantFeet(const Cmu35Benchmark& benchmark, const Cmu35Trial& trial, int precedingRows,
               Eigen::MatrixXd& rows, std::ostream& out) {
  PlantedRoot planted(benchmark.skeleton, asfLengthToMetres(benchmark.skeleton),
                      trial.split->constantChannelValues, cmu35RootBefore(trial),
                      trial.split->values.middleRows(trial.range.start, trial.range.size()),
                      precedingRows);
  applyPlantedRoot(planted, rows);
  out << "Planted feet     the root followed a planted foot in " << planted.framesFollowingAFoot()
      << " of " << planted.framesSeen() << " frames, moved " << std::fixed << std::setprecision(1)
      << 1000 * planted.meanShiftMetres() << " mm per frame on average\n";
  out.unsetf(std::ios::fixed);
  out << std::setprecision(6);
}

}  // namespace motionlab::cli

const bool kPhysicsVerbsRegistered = registerVerbs({
    {"physics report", "physics and gait report of a motion (skating, ground, limits, jerk)",
     kReportUsage, physicsReportVerb},
    {"physics fix", "foot-skate, ground and joint-limit cleanup with a before/after report",
     kFixUsage, physicsFixVerb},
});
