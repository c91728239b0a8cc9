// Finding the bundled data and opening any supported source as a Dataset (see datasets.h).
#include "io/datasets.h"

#include <cstdlib>
#include <filesystem>

#include "io/asf_amc.h"
#include "io/bvh.h"
#include "io/cmu35.h"
#include "io/csv.h"
#include "io/install_prefix.h"
#include "io/parse_error.h"
#include "io/text_reader.h"

namespace motionlab {
namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const fs::path& path) {
  std::string extension = path.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

bool holdsBundledData(const fs::path& folder) {
  std::error_code error;
  return fs::is_regular_file(folder / "cmu35" / "35.asf", error);
}

// An AMC names no skeleton: look for "<subject>.asf" beside "<subject>_<trial>.amc", or
// the only .asf in the folder.
std::string findSkeletonFor(const fs::path& amc) {
  const std::string stem = amc.stem().string();
  const fs::path folder = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
  const size_t underscore = stem.find('_');
  if (underscore != std::string::npos) {
    const fs::path candidate = folder / (stem.substr(0, underscore) + ".asf");
    if (fs::is_regular_file(candidate)) return candidate.string();
  }
  std::vector<fs::path> found;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error))
    if (entry.is_regular_file() && lowerExtension(entry.path()) == ".asf")
      found.push_back(entry.path());
  if (found.size() == 1) return found.front().string();
  throw ParseError(
      amc.string(), 0,
      found.empty() ? "an AMC file needs its skeleton: no .asf beside it, give one with --skeleton"
                    : "an AMC file needs its skeleton: several .asf files beside it, choose one "
                      "with --skeleton");
}

// How many leading columns of a CSV are text (e.g. a "trial" column): those whose first
// data cell is not a number.
int leadingTextColumns(const std::string& path) {
  const TextReader reader(path);
  if (reader.lines().size() < 2) return 0;
  const std::string& firstRow = reader.lines()[1];
  int count = 0;
  size_t start = 0;
  while (start <= firstRow.size()) {
    const size_t comma = std::min(firstRow.find(',', start), firstRow.size());
    std::string cell = firstRow.substr(start, comma - start);
    char* end = nullptr;
    const char* text = cell.c_str();
    std::strtod(text, &end);
    const bool numeric = !cell.empty() && end != text && *end == '\0';
    if (numeric) break;
    ++count;
    start = comma + 1;
  }
  return count;
}

Dataset fromCsv(const std::string& path) {
  const int textColumns = leadingTextColumns(path);
  if (textColumns > 1)
    throw ParseError(path, 2, "only the first column may hold text (a sequence name)");
  const CsvTable table = readCsv(path, textColumns);
  if (table.values.cols() == 0)
    throw ParseError(path, 1,
                     "no numeric column (a data set needs at least one column of numbers)");
  Dataset dataset;
  dataset.name = fs::path(path).stem().string();
  dataset.channelNames = table.numericColumns();
  // With a text column, consecutive rows with the same name form one sequence.
  for (Eigen::Index row = 0; row < table.values.rows();) {
    Eigen::Index end = row + 1;
    const std::string name = textColumns ? table.text[static_cast<size_t>(row)][0] : dataset.name;
    while (textColumns && end < table.values.rows() &&
           table.text[static_cast<size_t>(end)][0] == name)
      ++end;
    if (!textColumns) end = table.values.rows();
    Sequence sequence;
    sequence.name = name;
    sequence.frames = table.values.middleRows(row, end - row);
    dataset.sequences.push_back(std::move(sequence));
    row = end;
  }
  dataset.description = "CSV table " + path;
  return dataset;
}

}  // namespace

std::string bundledDataDirectory() {
  if (const char* fromEnvironment = std::getenv("MOTIONLAB_DATA_DIR");
      fromEnvironment && *fromEnvironment) {
    if (!holdsBundledData(fromEnvironment))
      throw ParseError(fromEnvironment, 0,
                       "MOTIONLAB_DATA_DIR does not hold the bundled data (cmu35/35.asf missing)");
    return fromEnvironment;
  }
  std::vector<fs::path> candidates;
  // Next to an installed or relocated binary: <prefix>/bin/../share/motionlab/data.
  if (const std::optional<fs::path> prefix = executablePrefix())
    candidates.push_back(*prefix / "share" / "motionlab" / "data");
  candidates.emplace_back(MOTIONLAB_INSTALL_DATA_DIR);
  candidates.emplace_back(MOTIONLAB_SOURCE_DATA_DIR);
  for (const fs::path& candidate : candidates)
    if (holdsBundledData(candidate)) return candidate.string();
  throw ParseError(
      MOTIONLAB_SOURCE_DATA_DIR, 0,
      "cannot find the bundled data (set MOTIONLAB_DATA_DIR to the folder holding cmu35/)");
}

Dataset openDataset(const std::string& nameOrPath, const std::string& skeletonPath) {
  if (nameOrPath == "cmu35") return cmu35Dataset(loadCmu35());
  const fs::path path(nameOrPath);
  std::error_code error;
  if (!fs::exists(path, error))
    throw ParseError(nameOrPath, 0,
                     "no such file (and not a built-in data set; the built-in one is 'cmu35')");
  if (fs::is_directory(path, error))
    throw ParseError(nameOrPath, 0, "is a directory, not a data file");
  const std::string extension = lowerExtension(path);
  Dataset dataset;
  dataset.name = path.stem().string();
  if (extension == ".bvh") {
    BvhMotion motion = readBvh(nameOrPath);
    dataset.channelNames = motion.skeleton.channelNames();
    dataset.frameRate = 1.0 / motion.frameTime;
    dataset.sequences.push_back(Sequence{dataset.name, std::move(motion.frames), {}});
    dataset.skeleton = std::make_shared<const SkeletonVariant>(std::move(motion.skeleton));
    dataset.description = "BVH file " + nameOrPath;
  } else if (extension == ".amc") {
    const std::string asfPath = skeletonPath.empty() ? findSkeletonFor(path) : skeletonPath;
    AsfSkeleton skeleton = readAsf(asfPath);
    AmcMotion motion = readAmc(nameOrPath, skeleton);
    dataset.channelNames = skeleton.channelNames();
    dataset.frameRate = 120.0;  // AMC stores no rate; 120 fps is the CMU capture rate
    dataset.sequences.push_back(Sequence{dataset.name, std::move(motion.frames), {}});
    dataset.skeleton = std::make_shared<const SkeletonVariant>(std::move(skeleton));
    dataset.description =
        "AMC file " + nameOrPath + " with skeleton " + asfPath + " (frame rate assumed 120 fps)";
  } else if (extension == ".asf") {
    AsfSkeleton skeleton = readAsf(nameOrPath);
    dataset.channelNames = skeleton.channelNames();
    dataset.skeleton = std::make_shared<const SkeletonVariant>(std::move(skeleton));
    dataset.description = "ASF skeleton " + nameOrPath + " (no motion)";
  } else if (extension == ".csv") {
    dataset = fromCsv(nameOrPath);
  } else {
    throw ParseError(nameOrPath, 0,
                     "unknown file type '" + extension + "' (expected .bvh, .amc, .asf or .csv)");
  }
  return dataset;
}

}  // namespace motionlab
