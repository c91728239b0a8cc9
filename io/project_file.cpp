// MotionLab project files (project_file.h): JSON through nlohmann-json, checked field by
// field so that every message names the file and what is wrong.
#include "io/project_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/parse_error.h"

namespace motionlab {

namespace {

using Json = nlohmann::json;
constexpr const char* kFormat = "motionlab-project";
constexpr std::size_t kMaxProjectBytes = std::size_t(256) << 20;

// Reads one JSON document into a Project; `fail(message)` never returns.
class ProjectReader {
 public:
  explicit ProjectReader(std::string name) : name_(std::move(name)) {}

  [[noreturn]] void fail(const std::string& message) const { throw ParseError(name_, 0, message); }

  Project read(const Json& json) const {
    if (!json.is_object()) fail("the top level must be a JSON object");
    expectKeys(json, "",
               {"format", "version", "model", "latentDim", "probe", "paths", "pins", "view"});
    if (!json.contains("format") || !json["format"].is_string() || json["format"] != kFormat)
      fail("\"format\" must be \"" + std::string(kFormat) + "\" (this is not a MotionLab project)");
    const long long version = integer(json, "version", "version", 1, 1000000);
    if (version != Project::kVersion)
      fail("version " + std::to_string(version) + " is not supported (this build reads version " +
           std::to_string(Project::kVersion) + ")");
    Project project;
    project.modelPath = string(json, "model", "model");
    if (project.modelPath.empty()) fail("\"model\" must name the model file");
    project.latentDim =
        static_cast<int>(integer(json, "latentDim", "latentDim", 1, kMaxProjectLatentDim));
    project.probe = latent(member(json, "probe", "probe"), "probe", project.latentDim);

    const Json& paths = array(json, "paths", "paths", kMaxProjectPaths);
    for (std::size_t p = 0; p < paths.size(); ++p)
      project.paths.push_back(readPath(paths[p], "paths[" + std::to_string(p) + "]", project));
    const Json& pins = array(json, "pins", "pins", kMaxProjectPins);
    std::set<std::string> bones;
    for (std::size_t i = 0; i < pins.size(); ++i) {
      const std::string where = "pins[" + std::to_string(i) + "]";
      if (!pins[i].is_object()) fail(where + " must be an object");
      expectKeys(pins[i], where, {"bone", "target"});
      ProjectPin pin;
      pin.bone = string(pins[i], "bone", where + ".bone");
      if (pin.bone.empty()) fail(where + ".bone must name a bone");
      if (!bones.insert(pin.bone).second) fail(where + ": bone '" + pin.bone + "' is pinned twice");
      const Eigen::RowVectorXd target =
          latent(member(pins[i], "target", where + ".target"), where + ".target", 3);
      pin.target = target.transpose();
      project.pins.push_back(pin);
    }
    const Json& view = member(json, "view", "view");
    if (!view.is_object()) fail("\"view\" must be an object");
    expectKeys(view, "view", {"dimX", "dimY", "physicsCleanup", "gridSize"});
    const int last = project.latentDim - 1;
    project.view.dimX = static_cast<int>(integer(view, "dimX", "view.dimX", 0, last));
    project.view.dimY = static_cast<int>(integer(view, "dimY", "view.dimY", 0, last));
    if (project.view.dimX == project.view.dimY && project.latentDim > 1)
      fail("view.dimX and view.dimY are both " + std::to_string(project.view.dimX) +
           ": the slice needs two different dimensions");
    const Json& cleanup = member(view, "physicsCleanup", "view.physicsCleanup");
    if (!cleanup.is_boolean()) fail("view.physicsCleanup must be true or false");
    project.view.physicsCleanup = cleanup.get<bool>();
    project.view.gridSize = static_cast<int>(integer(view, "gridSize", "view.gridSize", 2, 4096));
    return project;
  }

 private:
  ProjectPath readPath(const Json& json, const std::string& where, const Project& project) const {
    if (!json.is_object()) fail(where + " must be an object");
    expectKeys(json, where, {"name", "interpolation", "frameRate", "controlPoints"});
    ProjectPath path;
    path.name = string(json, "name", where + ".name");
    path.interpolation = string(json, "interpolation", where + ".interpolation");
    if (path.interpolation != "catmull-rom" && path.interpolation != "linear")
      fail(where + ".interpolation \"" + path.interpolation +
           "\" is not one of catmull-rom, linear");
    path.frameRate = number(json, "frameRate", where + ".frameRate");
    if (!(path.frameRate > 0.0 && path.frameRate <= 1000.0))
      fail(where + ".frameRate " + std::to_string(path.frameRate) + " must lie in (0, 1000]");
    const Json& points =
        array(json, "controlPoints", where + ".controlPoints", kMaxProjectControlPoints);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::string at = where + ".controlPoints[" + std::to_string(i) + "]";
      if (!points[i].is_object()) fail(at + " must be an object");
      expectKeys(points[i], at, {"time", "latent"});
      ProjectControlPoint point;
      point.time = number(points[i], "time", at + ".time");
      if (i > 0 && !(point.time > path.controlPoints.back().time))
        fail(at + ".time " + points[i]["time"].dump() + " is not after the previous point's");
      point.latent =
          latent(member(points[i], "latent", at + ".latent"), at + ".latent", project.latentDim);
      path.controlPoints.push_back(std::move(point));
    }
    if (!path.controlPoints.empty() &&
        (path.controlPoints.back().time - path.controlPoints.front().time) * path.frameRate > 1e6)
      fail(where + " lasts more than 10^6 frames");
    return path;
  }

  void expectKeys(const Json& json, const std::string& where,
                  std::initializer_list<const char*> keys) const {
    for (const auto& item : json.items()) {
      bool known = false;
      for (const char* key : keys) known = known || item.key() == key;
      if (!known)
        fail((where.empty() ? std::string() : where + ": ") + "unknown key \"" + item.key() + "\"");
    }
  }
  const Json& member(const Json& json, const char* key, const std::string& where) const {
    if (!json.contains(key)) fail(where + " is missing");
    return json[key];
  }
  std::string string(const Json& json, const char* key, const std::string& where) const {
    const Json& value = member(json, key, where);
    if (!value.is_string()) fail(where + " must be a string");
    return value.get<std::string>();
  }
  double number(const Json& json, const char* key, const std::string& where) const {
    const Json& value = member(json, key, where);
    if (!value.is_number()) fail(where + " must be a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(where + " is not finite");
    return x;
  }
  long long integer(const Json& json, const char* key, const std::string& where, long long low,
                    long long high) const {
    const Json& value = member(json, key, where);
    if (!value.is_number_integer()) fail(where + " must be an integer");
    const long long x = value.get<long long>();
    if (x < low || x > high)
      fail(where + " " + std::to_string(x) + " must lie in [" + std::to_string(low) + ", " +
           std::to_string(high) + "]");
    return x;
  }
  const Json& array(const Json& json, const char* key, const std::string& where,
                    std::size_t maxSize) const {
    const Json& value = member(json, key, where);
    if (!value.is_array()) fail(where + " must be an array");
    if (value.size() > maxSize)
      fail(where + " has " + std::to_string(value.size()) + " entries, at most " +
           std::to_string(maxSize) + " are allowed");
    return value;
  }
  Eigen::RowVectorXd latent(const Json& value, const std::string& where, int width) const {
    if (!value.is_array()) fail(where + " must be an array of numbers");
    if (value.size() != static_cast<std::size_t>(width))
      fail(where + " has " + std::to_string(value.size()) + " numbers, " + std::to_string(width) +
           " expected");
    Eigen::RowVectorXd row(width);
    for (int k = 0; k < width; ++k) {
      const Json& x = value[static_cast<std::size_t>(k)];
      if (!x.is_number()) fail(where + "[" + std::to_string(k) + "] is not a number");
      row(k) = x.get<double>();
      if (!std::isfinite(row(k))) fail(where + "[" + std::to_string(k) + "] is not finite");
    }
    return row;
  }

  std::string name_;
};

Json latentJson(const Eigen::RowVectorXd& row) {
  Json array = Json::array();
  for (Eigen::Index k = 0; k < row.size(); ++k) array.push_back(row(k));
  return array;
}

}  // namespace

Project parseProject(const std::string& text, const std::string& name) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& error) {
    // nlohmann names the line and column ("parse error at line 3, column 5: ...").
    throw ParseError(name, 0, std::string("not valid JSON: ") + error.what());
  }
  return ProjectReader(name).read(json);
}

Project readProjectFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw ParseError(path, 0, "cannot read the file (not a regular file?)");
  if (size == 0) throw ParseError(path, 0, "the file is empty");
  if (static_cast<std::size_t>(size) > kMaxProjectBytes)
    throw ParseError(path, 0,
                     "the file is " + std::to_string(size) + " bytes, larger than any project");
  in.seekg(0);
  std::ostringstream text;
  text << in.rdbuf();
  return parseProject(text.str(), path);
}

std::string projectToText(const Project& project) {
  // The writer refuses what the reader would refuse: a saved project always reopens.
  const Eigen::Index q = project.latentDim;
  auto check = [](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument("cannot save the project: " + message);
  };
  check(!project.modelPath.empty(), "it names no model file");
  check(q >= 1 && q <= kMaxProjectLatentDim, "latent dimension " + std::to_string(q));
  check(project.probe.size() == q && project.probe.allFinite(), "the latent point");
  check(project.view.dimX >= 0 && project.view.dimX < q && project.view.dimY >= 0 &&
            project.view.dimY < q && (project.view.dimX != project.view.dimY || q == 1),
        "the slice's dimensions");
  check(project.view.gridSize >= 2 && project.view.gridSize <= 4096, "the grid size");
  check(project.paths.size() <= static_cast<std::size_t>(kMaxProjectPaths), "too many paths");
  check(project.pins.size() <= static_cast<std::size_t>(kMaxProjectPins), "too many pins");
  Json json;
  json["format"] = kFormat;
  json["version"] = Project::kVersion;
  json["model"] = project.modelPath;
  json["latentDim"] = q;
  json["probe"] = latentJson(project.probe);
  json["paths"] = Json::array();
  for (const ProjectPath& path : project.paths) {
    check(path.interpolation == "catmull-rom" || path.interpolation == "linear",
          "interpolation '" + path.interpolation + "'");
    check(path.frameRate > 0.0 && path.frameRate <= 1000.0, "a path's frame rate");
    Json points = Json::array();
    for (std::size_t i = 0; i < path.controlPoints.size(); ++i) {
      const ProjectControlPoint& point = path.controlPoints[i];
      check(std::isfinite(point.time) && point.latent.size() == q && point.latent.allFinite(),
            "control point " + std::to_string(i + 1) + " of path '" + path.name + "'");
      check(i == 0 || point.time > path.controlPoints[i - 1].time,
            "the times of path '" + path.name + "' do not increase");
      points.push_back({{"time", point.time}, {"latent", latentJson(point.latent)}});
    }
    json["paths"].push_back({{"name", path.name},
                             {"interpolation", path.interpolation},
                             {"frameRate", path.frameRate},
                             {"controlPoints", points}});
  }
  json["pins"] = Json::array();
  for (const ProjectPin& pin : project.pins) {
    check(!pin.bone.empty() && pin.target.allFinite(), "pin '" + pin.bone + "'");
    json["pins"].push_back({{"bone", pin.bone}, {"target", latentJson(pin.target.transpose())}});
  }
  json["view"] = {{"dimX", project.view.dimX},
                  {"dimY", project.view.dimY},
                  {"physicsCleanup", project.view.physicsCleanup},
                  {"gridSize", project.view.gridSize}};
  return json.dump(2) + "\n";
}

void writeProjectFile(const std::string& path, const Project& project) {
  const std::string text = projectToText(project);  // throws before anything is written
  writeFileAtomically(path, [&text](std::ostream& out) { out << text; });
}

bool looksLikeProjectFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(512, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head.find(std::string("\"") + kFormat + "\"") != std::string::npos;
}

}  // namespace motionlab
