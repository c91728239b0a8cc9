// The Authoring dock's work as a project (authoring_panel.h): what Save Project writes and
// what Open Project gives back, checked against the bound model before anything changes.
#include <QComboBox>
#include <QUndoStack>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "app/gui/authoring/authoring_panel.h"
#include "io/project_file.h"

namespace motionlab {

Project AuthoringPanel::project() const {
  if (!model_) throw std::invalid_argument("no GP model is open for authoring");
  Project project;
  project.modelPath = modelPath_.toStdString();
  project.latentDim = model_->latentDim();
  project.probe = state_.point;
  ProjectPath path;
  path.name = "path 1";
  path.interpolation = pathInterpolationName(state_.interpolation);
  path.frameRate = model_->frameRate();
  for (const LatentControlPoint& c : state_.controls)
    path.controlPoints.push_back({c.time, c.point});
  project.paths.push_back(std::move(path));
  for (const AuthoringPin& pin : state_.pins) project.pins.push_back({pin.bone, pin.target});
  project.view.dimX = dimX();
  project.view.dimY = dimY();
  project.view.physicsCleanup = physicsCleanup();
  project.view.gridSize = gridSize_;
  return project;
}

void AuthoringPanel::applyProject(const Project& project) {
  if (!model_) throw std::invalid_argument("no GP model is open for authoring");
  const int q = model_->latentDim();
  if (project.latentDim != q)
    throw std::invalid_argument("its latent points have " + std::to_string(project.latentDim) +
                                " dimensions, the model has " + std::to_string(q));
  if (project.paths.size() > 1)
    throw std::invalid_argument("it holds " + std::to_string(project.paths.size()) +
                                " paths; this version edits one path per project");
  AuthoringState next;
  next.point = project.probe;
  if (!project.paths.empty()) {
    next.interpolation = parsePathInterpolation(project.paths.front().interpolation);
    for (const ProjectControlPoint& c : project.paths.front().controlPoints)
      next.controls.push_back({c.time, c.latent});
  }
  const std::vector<AuthoringModel::Effector> effectors = model_->effectors();
  for (const ProjectPin& pin : project.pins) {
    const bool known = std::any_of(effectors.begin(), effectors.end(),
                                   [&pin](const auto& e) { return e.bone == pin.bone; });
    if (!known || !model_->canPin())
      throw std::invalid_argument("it pins '" + pin.bone +
                                  "', which this model's skeleton cannot pin");
    next.pins.push_back({pin.bone, pin.target});
  }
  next.validate(q);
  if (project.view.dimX >= q || project.view.dimY >= q)
    throw std::invalid_argument("its slice dimensions are beyond the model's");
  gridSize_ = project.view.gridSize;
  setPhysicsCleanup(project.view.physicsCleanup);
  modelPath_ = QString::fromStdString(project.modelPath);
  undo_->clear();
  backgroundFresh_ = false;
  updating_ = true;
  sliceX_->setCurrentIndex(project.view.dimX);
  sliceY_->setCurrentIndex(project.view.dimY);
  updating_ = false;
  applyState(next);
  fillJointTarget();
  undo_->setClean();
}

}  // namespace motionlab
