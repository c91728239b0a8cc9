#pragma once
// MotionLab project files (File > Save Project / Open Project, and the autosaved recovery
// file): the authoring work done in a GP model's latent space. A versioned JSON document
// (format "motionlab-project", version 1) holding the model file's path, the latent point
// being edited, the authored latent paths (control points with times), the joint pins and the
// view settings. Numbers are written with 17 significant digits, so a project reopens to the
// same doubles bit for bit. Reading checks everything before returning: a damaged file throws
// ParseError naming the file and the line (JSON syntax) or the field ("paths[0].controlPoints
// [2].time") that is wrong, and the caller's state is never touched by a failed read.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace motionlab {

struct ProjectControlPoint {
  double time = 0.0;          // seconds, strictly increasing along a path
  Eigen::RowVectorXd latent;  // 1 x Q
};

struct ProjectPath {
  std::string name;
  std::string interpolation = "catmull-rom";  // or "linear" (core/authoring/latent_path.h)
  double frameRate = 30.0;                    // samples per second when decoded
  std::vector<ProjectControlPoint> controlPoints;
};

// A joint held at a target by latent IK: an ASF bone's end point, in the body frame (root on
// the ground origin, heading 0), in the skeleton's length units.
struct ProjectPin {
  std::string bone;  // e.g. "lfoot"
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

struct ProjectView {
  int dimX = 0, dimY = 1;       // the latent dimensions of the edited slice (0-based)
  bool physicsCleanup = false;  // authored motion is cleaned up (core/physics) when decoded
  int gridSize = 150;           // confidence background samples per axis
};

struct Project {
  static constexpr int kVersion = 1;
  std::string modelPath;     // the GP model file the latent coordinates belong to
  int latentDim = 0;         // Q: every latent row below has this many columns
  Eigen::RowVectorXd probe;  // the latent point being edited (1 x Q)
  std::vector<ProjectPath> paths;
  std::vector<ProjectPin> pins;
  ProjectView view;
};

// Limits that keep a damaged or hostile file from asking for absurd allocations.
constexpr int kMaxProjectLatentDim = 1000;
constexpr int kMaxProjectPaths = 1000;
constexpr int kMaxProjectControlPoints = 100000;
constexpr int kMaxProjectPins = 100;

// Throws ParseError(path, line, message) as described above.
Project readProjectFile(const std::string& path);
// The same from text (`name` stands for the file in messages).
Project parseProject(const std::string& text, const std::string& name);
// Throws std::invalid_argument when the project is inconsistent (widths, times, non-finite
// numbers), before anything is written.
std::string projectToText(const Project& project);
// Atomic (io/atomic_file.h): the old file stays whole when anything fails.
void writeProjectFile(const std::string& path, const Project& project);
// Whether the file starts like a project (for telling projects from other files).
bool looksLikeProjectFile(const std::string& path);

}  // namespace motionlab
