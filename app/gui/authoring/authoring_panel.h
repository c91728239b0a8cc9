#pragma once
// The Authoring dock: motion made by editing in a GP model's latent space (issue 17's GUI).
// The latent editor (widgets/latent_editor.h) shows one 2-D slice with the model's confidence
// field behind it; dragging the edited point shows its decoded pose on the skeleton view at
// once; in Path mode clicks place control points, which can be dragged, removed, and retimed
// in the table; a foot or hand can be pinned at a target and the point follows by latent IK;
// "Decode path" turns the path into an authored motion (optionally cleaned up by physics) that
// the window adds to the data-set browser. Every edit is a command on the panel's QUndoStack
// (the window's Edit > Undo / Redo), named after what it does ("Move Control Point").
// Decoding one point takes microseconds and runs on the GUI thread; the confidence field,
// latent IK, decoding a whole path and binding a new model run on the thread pool.
#include <QString>
#include <QWidget>
#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "app/gui/authoring/authoring_model.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;
class QUndoStack;

namespace motionlab {

struct Project;
class LatentEditor;
class BlendBox;
class SequencePathBox;
class TransitionBox;

class AuthoringPanel : public QWidget {
  Q_OBJECT

 public:
  explicit AuthoringPanel(QWidget* parent = nullptr);
  ~AuthoringPanel() override;

  // Binds a model (with the data set it was trained on; null when none is open) and the file
  // it was saved in (empty: not saved). Built on the thread pool: modelReady() follows. A model
  // of another latent dimension starts a new, empty piece of work (and clears the undo stack).
  void setModel(const GpSnapshot& snapshot, std::shared_ptr<const Dataset> dataset,
                const QString& modelPath);
  void setModelPath(const QString& path) { modelPath_ = path; }
  QString modelPath() const { return modelPath_; }
  bool hasModel() const { return model_ != nullptr; }
  std::shared_ptr<const AuthoringModel> model() const { return model_; }

  QUndoStack* undoStack() const { return undo_; }
  const AuthoringState& state() const { return state_; }
  LatentEditor* editor() const { return editor_; }
  int dimX() const;
  int dimY() const;
  void setSlice(int dimX, int dimY);
  bool physicsCleanup() const;
  void setPhysicsCleanup(bool on);

  // Edits, each one command on the undo stack (nothing is pushed when nothing changes).
  // An edit that would leave the work invalid (times out of order) is refused with a
  // message(), changing nothing; they return whether the edit was made.
  bool edit(const QString& name, const AuthoringState& next);
  // Makes the path a transition between two training frames (TransitionBox), computed on the
  // pool; the edit ("Make Transition") lands when it is done, transitionReady tells.
  void makeTransition(int fromSequence, int fromRow, int toSequence, int toRow);
  TransitionBox* transitionBox() const { return transition_; }
  // Makes the path a blend of two training stretches (BlendBox), at once ("Make Blend");
  // refused with a message() when the blend does not fit the sequences.
  bool makeBlend(const PathBlend& blend);
  BlendBox* blendBox() const { return blend_; }
  // Makes a stretch of a training sequence's own latent path the edited path
  // (SequencePathBox: control points every `every` frames), at once ("Edit Sequence Path").
  bool editSequencePath(int sequence, int first, int frames, int every);
  SequencePathBox* sequencePathBox() const { return sequencePath_; }
  bool addControlPoint(const Eigen::RowVectorXd& point, double time);
  bool setControlPointTime(int index, double time);
  // Pins `bone` at `target` (body frame, skeleton units) and solves latent IK on the thread
  // pool from the edited point; the answer arrives as a "Pin <joint>" edit (ikFinished).
  void pin(const std::string& bone, const Eigen::Vector3d& target);

  // The path decoded now, on this thread (the Decode button does the same on the pool).
  AuthoredMotion authorNow() const;

  // The project: this work with the model path and the view settings. applyProject checks
  // the project against the bound model first and throws std::invalid_argument (changing
  // nothing) when it does not fit; on success the undo stack starts afresh.
  Project project() const;
  void applyProject(const Project& project);
  // Edits since the last save or open (the undo stack's clean state).
  bool isModified() const;
  void markSaved();
  // Something to save: a path, a pin, or a moved point.
  bool hasWork() const;
  // Increases with every change of the state (autosave writes only when it moved).
  int revision() const { return revision_; }

  // For the latency benchmark and tests: the confidence background is up to date.
  bool backgroundReady() const { return backgroundFresh_; }

 signals:
  void modelReady(bool ok, const QString& error);
  void transitionReady(bool ok, const QString& error);
  // The pose of the point being edited, for the skeleton view.
  void posePreview(const motionlab::BoneSegments& segments);
  void authoredMotionReady(const motionlab::AuthoredMotion& motion);
  void ikFinished(bool ok, const QString& message);
  void backgroundUpdated();
  void message(const QString& text);
  void stateChanged();

 private:
  friend class AuthoringEdit;
  void applyState(const AuthoringState& state);  // the undo stack's way in
  void refreshEditor();
  void refreshTable();
  void refreshPins();
  void previewPoint(const Eigen::RowVectorXd& point);
  void requestBackground();
  void onEditedPointMoved(const QPointF& latent, bool finished);
  void onControlPointMoved(int index, const QPointF& latent, bool finished);
  void onTimeEdited(int row, int column);
  void decodePath();
  // One "replace the path" edit (blend, sequence path): `make` computes the control points;
  // an error is a message naming `what`, and nothing changes.
  bool replacePath(const QString& name, const QString& what,
                   const std::function<std::vector<LatentControlPoint>()>& make);
  void startPin();
  void fillJointTarget();
  void fillSliceBoxes();
  Eigen::RowVectorXd withSlice(Eigen::RowVectorXd point, const QPointF& latent) const;
  QString jointLabel(const std::string& bone) const;

  std::shared_ptr<const AuthoringModel> model_;
  QString modelPath_;
  int modelGeneration_ = 0;  // a newer setModel() makes older results stale
  AuthoringState state_;
  AuthoringState dragStart_;  // the state when a drag began: one edit when it ends
  bool dragging_ = false;
  int revision_ = 0;
  bool updating_ = false;  // the panel fills its widgets: their signals are not edits

  // Confidence background: one computation at a time; a request meanwhile runs after it.
  bool backgroundBusy_ = false;
  bool backgroundFresh_ = false;
  std::vector<double> backgroundKey_;  // dims, grid and the held coordinates it was made for

  QUndoStack* undo_ = nullptr;
  LatentEditor* editor_ = nullptr;
  QComboBox* sliceX_ = nullptr;
  QComboBox* sliceY_ = nullptr;
  QComboBox* mode_ = nullptr;
  QComboBox* interpolation_ = nullptr;
  QTableWidget* table_ = nullptr;
  QComboBox* joint_ = nullptr;
  std::array<QDoubleSpinBox*, 3> target_{};
  QPushButton* pinButton_ = nullptr;
  QCheckBox* stayConfident_ = nullptr;
  TransitionBox* transition_ = nullptr;
  BlendBox* blend_ = nullptr;
  SequencePathBox* sequencePath_ = nullptr;
  QLabel* pins_ = nullptr;
  QCheckBox* cleanup_ = nullptr;
  QPushButton* decode_ = nullptr;
  QLabel* status_ = nullptr;
  int authoredCount_ = 0;
  int gridSize_ = 150;
};

}  // namespace motionlab
