// The Authoring dock (authoring_panel.h): its widgets, its edits as undo commands, and the
// work it hands to the thread pool.
#include "app/gui/authoring/authoring_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFutureWatcher>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QTableWidget>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <utility>

#include "app/gui/authoring/blend_box.h"
#include "app/gui/authoring/sequence_path_box.h"
#include "app/gui/authoring/transition_box.h"
#include "widgets/background_pool.h"
#include "widgets/latent_editor.h"
#include "widgets/latent_view.h"

namespace motionlab {

// One edit: the whole state before and after it (a few hundred numbers), so undo and redo
// give back exactly what was there.
class AuthoringEdit : public QUndoCommand {
 public:
  AuthoringEdit(AuthoringPanel& panel, const QString& name, AuthoringState before,
                AuthoringState after)
      : QUndoCommand(name), panel_(panel), before_(std::move(before)), after_(std::move(after)) {}
  void undo() override { panel_.applyState(before_); }
  void redo() override { panel_.applyState(after_); }

 private:
  AuthoringPanel& panel_;
  AuthoringState before_, after_;
};

namespace {

struct ModelBuild {
  std::shared_ptr<const AuthoringModel> model;
  QString error;
};
struct Background {
  QImage image;
  QString error;
};
struct IkAnswer {
  LatentIkResult result;
  QString error;
};
struct Authored {
  AuthoredMotion motion;
  QString error;
};

// Runs `work` on the pool and `done` with its result on the GUI thread.
template <typename Result, typename Work, typename Done>
void runInBackground(QObject* owner, Work work, Done done) {
  auto* watcher = new QFutureWatcher<Result>(owner);
  QObject::connect(watcher, &QFutureWatcher<Result>::finished, owner, [watcher, done] {
    const Result result = watcher->result();
    watcher->deleteLater();
    done(result);
  });
  watcher->setFuture(QtConcurrent::run(backgroundPool(), std::move(work)));
}

}  // namespace

AuthoringPanel::AuthoringPanel(QWidget* parent) : QWidget(parent) {
  undo_ = new QUndoStack(this);
  editor_ = new LatentEditor;
  editor_->setObjectName("latentEditor");
  editor_->setToolTip(
      tr("The latent space, one slice at a time: light where the model is confident.\n"
         "Move the point: drag anywhere, the skeleton shows the pose.\n"
         "Draw the path: click to add control points. Drag a control point to move it, "
         "right-click it to remove it."));
  connect(editor_, &LatentEditor::editedPointMoved, this, &AuthoringPanel::onEditedPointMoved);
  connect(editor_, &LatentEditor::controlPointMoved, this, &AuthoringPanel::onControlPointMoved);
  connect(editor_, &LatentEditor::controlPointAdded, this, [this](const QPointF& latent) {
    const double time = state_.controls.empty() ? 0.0 : state_.controls.back().time + 1.0;
    addControlPoint(withSlice(state_.point, latent), time);
  });
  connect(editor_, &LatentEditor::controlPointRemoved, this, [this](int index) {
    AuthoringState next = state_;
    next.controls.erase(next.controls.begin() + index);
    edit(tr("Remove Control Point"), next);
  });

  sliceX_ = new QComboBox;
  sliceX_->setObjectName("authoringSliceX");
  sliceY_ = new QComboBox;
  sliceY_->setObjectName("authoringSliceY");
  for (QComboBox* box : {sliceX_, sliceY_}) {
    box->setToolTip(tr("The latent dimensions of the slice; the others stay at the point's"));
    connect(box, &QComboBox::currentIndexChanged, this, [this] {
      if (updating_) return;
      refreshEditor();
      refreshTable();
      requestBackground();
    });
  }
  mode_ = new QComboBox;
  mode_->setObjectName("authoringMode");
  mode_->addItem(tr("Move the point"));
  mode_->addItem(tr("Draw the path"));
  connect(mode_, &QComboBox::currentIndexChanged, this, [this](int index) {
    editor_->setMode(index == 1 ? LatentEditor::Mode::Path : LatentEditor::Mode::Explore);
  });

  table_ = new QTableWidget(0, 3);
  table_->setObjectName("controlPointTable");
  table_->setHorizontalHeaderLabels({tr("time (s)"), tr("x"), tr("y")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setMinimumHeight(70);
  table_->setToolTip(tr("The path's control points: double-click a time to change it"));
  connect(table_, &QTableWidget::cellChanged, this, &AuthoringPanel::onTimeEdited);
  connect(table_, &QTableWidget::currentCellChanged, this,
          [this](int row) { editor_->setSelectedControlPoint(row); });
  auto* add = new QPushButton(tr("Add point"));
  add->setObjectName("addControlPointButton");
  add->setToolTip(tr("Add the edited point to the path, a second after its last point"));
  connect(add, &QPushButton::clicked, this, [this] {
    addControlPoint(state_.point,
                    state_.controls.empty() ? 0.0 : state_.controls.back().time + 1.0);
  });
  auto* remove = new QPushButton(tr("Remove"));
  remove->setToolTip(tr("Remove the selected control point"));
  connect(remove, &QPushButton::clicked, this, [this] {
    const int row = table_->currentRow();
    if (row < 0 || row >= static_cast<int>(state_.controls.size())) return;
    AuthoringState next = state_;
    next.controls.erase(next.controls.begin() + row);
    edit(tr("Remove Control Point"), next);
  });
  interpolation_ = new QComboBox;
  interpolation_->setObjectName("interpolationCombo");
  interpolation_->addItem(tr("Catmull-Rom"));
  interpolation_->addItem(tr("linear"));
  interpolation_->setToolTip(tr("How the path runs between its control points"));
  connect(interpolation_, &QComboBox::currentIndexChanged, this, [this](int index) {
    if (updating_) return;
    AuthoringState next = state_;
    next.interpolation = index == 1 ? PathInterpolation::Linear : PathInterpolation::CatmullRom;
    edit(tr("Change Interpolation"), next);
  });

  auto* pinBox = new QGroupBox(tr("Pin a joint (latent IK)"));
  joint_ = new QComboBox;
  joint_->setObjectName("pinJointCombo");
  connect(joint_, &QComboBox::currentIndexChanged, this, [this] { fillJointTarget(); });
  auto* targetRow = new QHBoxLayout;
  const char* axes[3] = {"x", "y", "z"};
  for (std::size_t a = 0; a < 3; ++a) {
    target_[a] = new QDoubleSpinBox;
    target_[a]->setObjectName(QStringLiteral("pinTarget") + axes[a]);
    target_[a]->setRange(-500.0, 500.0);
    target_[a]->setDecimals(1);
    target_[a]->setSuffix(tr(" cm"));
    target_[a]->setToolTip(tr("The target's %1 in the body frame (root on the ground origin, "
                              "facing +z), centimetres")
                               .arg(QString::fromLatin1(axes[a])));
    targetRow->addWidget(target_[a]);
  }
  auto* current = new QPushButton(tr("Where it is"));
  current->setToolTip(tr("Set the target to where the joint is in the edited pose"));
  connect(current, &QPushButton::clicked, this, [this] { fillJointTarget(); });
  pinButton_ = new QPushButton(tr("Pin"));
  pinButton_->setObjectName("pinButton");
  pinButton_->setToolTip(
      tr("Hold the joint at the target: the point moves by latent IK so "
         "that the pose stays plausible"));
  connect(pinButton_, &QPushButton::clicked, this, &AuthoringPanel::startPin);
  auto* unpin = new QPushButton(tr("Clear pins"));
  connect(unpin, &QPushButton::clicked, this, [this] {
    AuthoringState next = state_;
    next.pins.clear();
    edit(tr("Remove Pins"), next);
  });
  stayConfident_ = new QCheckBox(tr("Stay confident"));
  stayConfident_->setObjectName("stayConfidentCheck");
  stayConfident_->setToolTip(
      tr("Keep the pinned pose where the model is confident (its variance under the 95th "
         "percentile of the training frames'); a target the data never reached is then met "
         "less closely"));
  pins_ = new QLabel;
  pins_->setObjectName("pinsLabel");
  pins_->setWordWrap(true);
  auto* pinLayout = new QGridLayout(pinBox);
  pinLayout->addWidget(joint_, 0, 0);
  pinLayout->addWidget(current, 0, 1);
  pinLayout->addLayout(targetRow, 1, 0, 1, 2);
  pinLayout->addWidget(pinButton_, 2, 0);
  pinLayout->addWidget(unpin, 2, 1);
  pinLayout->addWidget(stayConfident_, 3, 0, 1, 2);
  pinLayout->addWidget(pins_, 4, 0, 1, 2);

  cleanup_ = new QCheckBox(tr("Physics cleanup"));
  cleanup_->setObjectName("physicsCleanupCheck");
  cleanup_->setToolTip(
      tr("Clean the decoded motion up: foot skate, ground contact, joint "
         "limits (as motionlab-cli physics fix)"));
  decode_ = new QPushButton(tr("Decode path"));
  decode_->setObjectName("decodePathButton");
  decode_->setToolTip(
      tr("Decode the path into a motion: it appears in the Data sets browser, "
         "plays on the skeleton and exports with File > Export Motion"));
  connect(decode_, &QPushButton::clicked, this, &AuthoringPanel::decodePath);
  status_ = new QLabel(tr("Open or train a GP model to author motion in its latent space"));
  status_->setObjectName("authoringStatus");
  status_->setWordWrap(true);
  connect(this, &AuthoringPanel::message, status_, &QLabel::setText);

  // Left: the slice and the mouse mode above the editor. Right, scrolling when the dock is
  // small: the path, decoding, pins and the latest message.
  // The combos shrink to a few characters (their tool tips and pop-ups hold the full text), so
  // the dock stays narrow enough for a 910-pixel-wide screen (1366x768 at 150%).
  for (QComboBox* combo : {sliceX_, sliceY_, mode_}) {
    combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    combo->setMinimumContentsLength(combo == mode_ ? 4 : 3);
  }
  auto* sliceRow = new QHBoxLayout;
  sliceRow->addWidget(new QLabel(tr("x")));
  sliceRow->addWidget(sliceX_, 1);
  sliceRow->addWidget(new QLabel(tr("y")));
  sliceRow->addWidget(sliceY_, 1);
  sliceRow->addWidget(mode_, 1);
  auto* left = new QVBoxLayout;
  left->addLayout(sliceRow);
  left->addWidget(editor_, 1);

  auto* controls = new QWidget;
  auto* column = new QVBoxLayout(controls);
  column->setContentsMargins(2, 0, 2, 0);
  column->addWidget(table_, 1);
  auto* pathRow = new QHBoxLayout;
  pathRow->addWidget(add);
  pathRow->addWidget(remove);
  column->addLayout(pathRow);
  auto* interpolationRow = new QHBoxLayout;
  interpolationRow->addWidget(new QLabel(tr("path")));
  interpolationRow->addWidget(interpolation_, 1);
  column->addLayout(interpolationRow);
  auto* decodeRow = new QHBoxLayout;
  decodeRow->addWidget(cleanup_);
  decodeRow->addWidget(decode_);
  column->addLayout(decodeRow);
  column->addWidget(pinBox);
  transition_ = new TransitionBox;
  connect(transition_, &TransitionBox::transitionRequested, this, &AuthoringPanel::makeTransition);
  column->addWidget(transition_);
  blend_ = new BlendBox;
  connect(blend_, &BlendBox::blendRequested, this, &AuthoringPanel::makeBlend);
  column->addWidget(blend_);
  sequencePath_ = new SequencePathBox;
  connect(sequencePath_, &SequencePathBox::sequencePathRequested, this,
          &AuthoringPanel::editSequencePath);
  column->addWidget(sequencePath_);
  column->addWidget(status_);
  auto* scroll = new QScrollArea;
  scroll->setWidget(controls);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  // Narrow docks scroll rather than widen the window (it must fit a 910-pixel-wide screen).
  scroll->setMinimumWidth(std::min(controls->sizeHint().width() + 16, 160));

  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(left, 1);
  layout->addWidget(scroll, 0);
  setEnabled(false);
}

AuthoringPanel::~AuthoringPanel() = default;

void AuthoringPanel::setModel(const GpSnapshot& snapshot, std::shared_ptr<const Dataset> dataset,
                              const QString& modelPath) {
  modelPath_ = modelPath;
  const int generation = ++modelGeneration_;
  emit message(tr("Preparing the model for authoring…"));
  runInBackground<ModelBuild>(
      this,
      [snapshot, dataset]() -> ModelBuild {
        try {
          return {std::make_shared<const AuthoringModel>(snapshot, dataset), {}};
        } catch (const std::exception& error) {
          return {nullptr, QString::fromUtf8(error.what())};
        }
      },
      [this, generation](const ModelBuild& built) {
        if (generation != modelGeneration_) return;  // a newer model is on its way
        if (!built.model) {
          model_.reset();
          editor_->clear();
          setEnabled(false);
          emit message(tr("Cannot author with this model: %1").arg(built.error));
          emit modelReady(false, built.error);
          return;
        }
        model_ = built.model;
        backgroundFresh_ = false;
        updating_ = true;
        if (state_.point.size() != model_->latentDim()) {
          state_ = AuthoringState{};
          state_.point = model_->decoder().trainingLatents().row(0);
          undo_->clear();
        }
        fillSliceBoxes();
        joint_->clear();
        for (const AuthoringModel::Effector& effector : model_->effectors())
          joint_->addItem(effector.label, QString::fromStdString(effector.bone));
        updating_ = false;
        pinButton_->setEnabled(model_->canPin());
        {
          std::vector<int> rows;
          for (const RowRange& range : model_->data().ranges) rows.push_back(range.size());
          transition_->setSequences(model_->data().names, rows);
          blend_->setSequences(model_->data().names, rows);
          sequencePath_->setSequences(model_->data().names, rows);
        }
        setEnabled(true);
        refreshEditor();
        refreshTable();
        refreshPins();
        fillJointTarget();
        requestBackground();  // the skeleton keeps what it shows until the first edit
        emit message(tr("Drag the point to see its pose; draw a path to make a motion"));
        emit modelReady(true, {});
      });
}

void AuthoringPanel::fillSliceBoxes() {
  const int q = model_->latentDim();
  std::array<int, 3> best = LatentView::largestDimensions(model_->decoder().ardWeights());
  if (model_->decoder().ardWeights().size() != q) best = {0, std::min(1, q - 1), 0};
  const int x = sliceX_->count() == q ? sliceX_->currentIndex() : best[0];
  const int y = sliceY_->count() == q ? sliceY_->currentIndex() : best[1];
  for (QComboBox* box : {sliceX_, sliceY_}) {
    box->clear();
    for (int d = 0; d < q; ++d) box->addItem(tr("latent %1").arg(d + 1));
  }
  sliceX_->setCurrentIndex(x);
  sliceY_->setCurrentIndex(y);
}

int AuthoringPanel::dimX() const { return std::max(0, sliceX_->currentIndex()); }
int AuthoringPanel::dimY() const { return std::max(0, sliceY_->currentIndex()); }

void AuthoringPanel::setSlice(int dimX, int dimY) {
  updating_ = true;
  sliceX_->setCurrentIndex(dimX);
  sliceY_->setCurrentIndex(dimY);
  updating_ = false;
  refreshEditor();
  refreshTable();
  requestBackground();
}

bool AuthoringPanel::physicsCleanup() const { return cleanup_->isChecked(); }
void AuthoringPanel::setPhysicsCleanup(bool on) { cleanup_->setChecked(on); }

Eigen::RowVectorXd AuthoringPanel::withSlice(Eigen::RowVectorXd point,
                                             const QPointF& latent) const {
  point(dimX()) = latent.x();
  point(dimY()) = latent.y();
  return point;
}

bool AuthoringPanel::edit(const QString& name, const AuthoringState& next) {
  if (!model_ || next == state_) return false;
  try {
    next.validate(model_->latentDim());
  } catch (const std::exception& error) {
    emit message(tr("%1 refused: %2").arg(name, QString::fromUtf8(error.what())));
    return false;
  }
  undo_->push(new AuthoringEdit(*this, name, state_, next));  // push() applies it
  return true;
}

void AuthoringPanel::applyState(const AuthoringState& state) {
  state_ = state;
  ++revision_;
  refreshEditor();
  refreshTable();
  refreshPins();
  requestBackground();  // recomputed only when the point's other coordinates moved
  if (model_) previewPoint(state_.point);
  emit stateChanged();
}

bool AuthoringPanel::addControlPoint(const Eigen::RowVectorXd& point, double time) {
  AuthoringState next = state_;
  LatentControlPoint control;
  control.time = time;
  control.point = point;
  auto at = std::upper_bound(next.controls.begin(), next.controls.end(), time,
                             [](double t, const LatentControlPoint& c) { return t < c.time; });
  next.controls.insert(at, control);
  return edit(tr("Add Control Point"), next);
}

bool AuthoringPanel::setControlPointTime(int index, double time) {
  if (index < 0 || index >= static_cast<int>(state_.controls.size()) || !std::isfinite(time))
    return false;
  AuthoringState next = state_;
  next.controls[static_cast<std::size_t>(index)].time = time;
  return edit(tr("Change Time"), next);
}

void AuthoringPanel::onEditedPointMoved(const QPointF& latent, bool finished) {
  if (!model_) return;
  if (!dragging_) {
    dragStart_ = state_;
    dragging_ = true;
  }
  state_.point = withSlice(state_.point, latent);
  ++revision_;
  editor_->setEditedPoint(latent);
  previewPoint(state_.point);
  if (!finished) return;
  dragging_ = false;
  const AuthoringState after = state_;
  state_ = dragStart_;
  edit(tr("Move Latent Point"), after);
}

void AuthoringPanel::onControlPointMoved(int index, const QPointF& latent, bool finished) {
  if (!model_ || index < 0 || index >= static_cast<int>(state_.controls.size())) return;
  if (!dragging_) {
    dragStart_ = state_;
    dragging_ = true;
  }
  Eigen::RowVectorXd& point = state_.controls[static_cast<std::size_t>(index)].point;
  point = withSlice(point, latent);
  ++revision_;
  refreshEditor();
  previewPoint(point);
  if (!finished) return;
  dragging_ = false;
  const AuthoringState after = state_;
  state_ = dragStart_;
  edit(tr("Move Control Point"), after);
}

void AuthoringPanel::onTimeEdited(int row, int column) {
  if (updating_ || column != 0) return;
  bool ok = false;
  const QString text = table_->item(row, 0)->text();
  const double time = text.toDouble(&ok);
  if (!ok || !std::isfinite(time)) {
    emit message(tr("Time not changed: '%1' is not a time in seconds").arg(text));
  } else if (setControlPointTime(row, time)) {
    return;
  }
  refreshTable();  // back to the time it has
}

void AuthoringPanel::refreshEditor() {
  if (!model_ || model_->latentDim() < 2) return;
  const int x = dimX(), y = dimY();
  const LatentDecoder& decoder = model_->decoder();
  const GridAxis ax = latentAxis(decoder, x, gridSize_), ay = latentAxis(decoder, y, gridSize_);
  editor_->setExtent(ax.low, ax.high, ay.low, ay.high);
  editor_->setAxisNames(tr("latent %1").arg(x + 1), tr("latent %1").arg(y + 1));
  const Eigen::MatrixXd& latents = decoder.trainingLatents();
  std::vector<QPointF> points;
  std::vector<int> sequences(static_cast<std::size_t>(latents.rows()), 0);
  for (Eigen::Index r = 0; r < latents.rows(); ++r)
    points.emplace_back(latents(r, x), latents(r, y));
  const std::vector<RowRange>& ranges = model_->data().ranges;
  for (std::size_t s = 0; s < ranges.size(); ++s)
    for (int r = ranges[s].start; r < ranges[s].end && r < latents.rows(); ++r)
      sequences[static_cast<std::size_t>(r)] = static_cast<int>(s);
  editor_->setTrainingPoints(std::move(points), std::move(sequences));
  std::vector<QPointF> controls;
  for (const LatentControlPoint& c : state_.controls) controls.emplace_back(c.point(x), c.point(y));
  editor_->setControlPoints(std::move(controls));
  std::vector<QPointF> curve;
  try {
    const Eigen::MatrixXd path = model_->pathLatents(state_);
    for (Eigen::Index f = 0; f < path.rows(); ++f) curve.emplace_back(path(f, x), path(f, y));
  } catch (const std::exception&) {
    // A path being dragged may be momentarily invalid: no curve until it is not.
  }
  editor_->setPathCurve(std::move(curve));
  editor_->setEditedPoint(QPointF(state_.point(x), state_.point(y)));
}

void AuthoringPanel::refreshTable() {
  updating_ = true;
  const int rows = static_cast<int>(state_.controls.size());
  table_->setRowCount(rows);
  const int x = dimX(), y = dimY();
  // Items are reused, never replaced: this runs inside the table's own cellChanged.
  auto cell = [this](int row, int column, const QString& text) {
    QTableWidgetItem* item = table_->item(row, column);
    if (!item) {
      item = new QTableWidgetItem;
      if (column > 0) item->setFlags(item->flags() & ~Qt::ItemIsEditable);
      table_->setItem(row, column, item);
    }
    item->setText(text);
  };
  for (int r = 0; r < rows; ++r) {
    const LatentControlPoint& c = state_.controls[static_cast<std::size_t>(r)];
    cell(r, 0, QString::number(c.time, 'g', 6));
    cell(r, 1, x < c.point.size() ? QString::number(c.point(x), 'f', 3) : QString());
    cell(r, 2, y < c.point.size() ? QString::number(c.point(y), 'f', 3) : QString());
  }
  interpolation_->setCurrentIndex(state_.interpolation == PathInterpolation::Linear ? 1 : 0);
  decode_->setEnabled(rows >= 2);
  updating_ = false;
}

QString AuthoringPanel::jointLabel(const std::string& bone) const {
  const int index = joint_->findData(QString::fromStdString(bone));
  return index >= 0 ? joint_->itemText(index) : QString::fromStdString(bone);
}

void AuthoringPanel::refreshPins() {
  QStringList names;
  for (const AuthoringPin& pin : state_.pins) names << jointLabel(pin.bone);
  pins_->setText(names.isEmpty() ? tr("No joint pinned") : tr("Pinned: %1").arg(names.join(", ")));
}

void AuthoringPanel::previewPoint(const Eigen::RowVectorXd& point) {
  try {
    double variance = 0.0;
    const Eigen::VectorXd frame = model_->frameAt(point, &variance);
    emit posePreview(model_->segmentsOf(frame));
  } catch (const std::exception& error) {
    emit message(tr("Cannot decode the point: %1").arg(QString::fromUtf8(error.what())));
  }
}

void AuthoringPanel::requestBackground() {
  if (!model_ || model_->latentDim() < 2 || dimX() == dimY()) return;
  std::vector<double> key = {double(dimX()), double(dimY()), double(gridSize_)};
  for (Eigen::Index d = 0; d < state_.point.size(); ++d)
    if (d != dimX() && d != dimY()) key.push_back(state_.point(d));
  if (backgroundFresh_ && key == backgroundKey_) return;
  backgroundFresh_ = false;
  if (backgroundBusy_) return;  // asked again when the running one ends
  backgroundBusy_ = true;
  const std::shared_ptr<const AuthoringModel> model = model_;
  const int x = dimX(), y = dimY(), grid = gridSize_;
  const Eigen::RowVectorXd held = state_.point;
  runInBackground<Background>(
      this,
      [model, x, y, grid, held]() -> Background {
        try {
          return {model->confidenceImage(x, y, held, grid, nullptr, nullptr), {}};
        } catch (const std::exception& error) {
          return {QImage(), QString::fromUtf8(error.what())};
        }
      },
      [this, model, key](const Background& result) {
        backgroundBusy_ = false;
        if (model != model_) return requestBackground();
        if (!result.error.isEmpty())
          emit message(tr("No confidence background: %1").arg(result.error));
        editor_->setBackground(result.image);
        backgroundKey_ = key;
        backgroundFresh_ = true;
        requestBackground();  // the slice or the point may have moved meanwhile
        if (backgroundFresh_) emit backgroundUpdated();
      });
}

void AuthoringPanel::fillJointTarget() {
  if (updating_ || !model_ || !model_->canPin() || joint_->currentIndex() < 0) return;
  try {
    const Eigen::Vector3d at =
        model_->jointPosition(joint_->currentData().toString().toStdString(), state_.point) *
        model_->centimetresPerUnit();
    for (std::size_t a = 0; a < 3; ++a) target_[a]->setValue(at(static_cast<Eigen::Index>(a)));
  } catch (const std::exception& error) {
    emit message(QString::fromUtf8(error.what()));
  }
}

void AuthoringPanel::startPin() {
  if (!model_ || joint_->currentIndex() < 0) return;
  const Eigen::Vector3d target(target_[0]->value(), target_[1]->value(), target_[2]->value());
  pin(joint_->currentData().toString().toStdString(), target / model_->centimetresPerUnit());
}

void AuthoringPanel::pin(const std::string& bone, const Eigen::Vector3d& target) {
  if (!model_) return;
  std::vector<AuthoringPin> pins = state_.pins;
  auto same = std::find_if(pins.begin(), pins.end(),
                           [&bone](const AuthoringPin& p) { return p.bone == bone; });
  if (same != pins.end())
    same->target = target;
  else
    pins.push_back({bone, target});
  const AuthoringState requested = state_;
  const std::shared_ptr<const AuthoringModel> model = model_;
  pinButton_->setEnabled(false);
  emit message(tr("Solving latent IK for %1…").arg(jointLabel(bone)));
  runInBackground<IkAnswer>(
      this,
      [model, pins, start = requested.point,
       confident = stayConfident_->isChecked()]() -> IkAnswer {
        try {
          return {model->solvePins(pins, start, confident), {}};
        } catch (const std::exception& error) {
          return {{}, QString::fromUtf8(error.what())};
        }
      },
      [this, model, pins, requested, bone](const IkAnswer& answer) {
        pinButton_->setEnabled(model_ && model_->canPin());
        QString text;
        if (!answer.error.isEmpty()) {
          text = tr("Latent IK failed: %1").arg(answer.error);
        } else if (model != model_ || state_ != requested) {
          text = tr("The work changed while latent IK ran: pin again");
        } else {
          AuthoringState next = state_;
          next.pins = pins;
          next.point = answer.result.point;
          edit(tr("Pin %1").arg(jointLabel(bone)), next);
          const double p95 = model->decoder().trainingVarianceQuantile(0.95);
          text = tr("%1 pinned: largest error %2 cm, variance %3 (%4 the training frames' 95th "
                    "percentile)")
                     .arg(jointLabel(bone))
                     .arg(answer.result.maxError * model->centimetresPerUnit(), 0, 'f', 2)
                     .arg(answer.result.variance, 0, 'g', 3)
                     .arg(answer.result.variance <= p95 ? tr("below") : tr("above"));
          emit message(text);
          emit ikFinished(true, text);
          return;
        }
        emit message(text);
        emit ikFinished(false, text);
      });
}

AuthoredMotion AuthoringPanel::authorNow() const {
  if (!model_) throw std::invalid_argument("no GP model to author with");
  return model_->author(state_, physicsCleanup(), "authored");
}

void AuthoringPanel::makeTransition(int fromSequence, int fromRow, int toSequence, int toRow) {
  if (!model_) return;
  const std::shared_ptr<const AuthoringModel> model = model_;
  transition_->setBusy(true);
  emit message(tr("Finding a transition through the confident region…"));
  struct Route {
    std::vector<LatentControlPoint> controls;
    QString error;
  };
  runInBackground<Route>(
      this,
      [model, fromSequence, fromRow, toSequence, toRow]() -> Route {
        try {
          return {model->transitionControls(fromSequence, fromRow, toSequence, toRow), {}};
        } catch (const std::exception& error) {
          return {{}, QString::fromUtf8(error.what())};
        }
      },
      [this, model](const Route& route) {
        transition_->setBusy(false);
        if (model != model_) return;  // another model was bound meanwhile
        if (!route.error.isEmpty() || route.controls.size() < 2) {
          const QString why =
              route.error.isEmpty() ? tr("the two frames are the same") : route.error;
          emit message(tr("Cannot make the transition: %1").arg(why));
          emit transitionReady(false, why);
          return;
        }
        AuthoringState next = state_;
        next.controls = route.controls;
        next.point = route.controls.front().point;
        edit(tr("Make Transition"), next);
        emit message(tr("Transition of %1 s through %2 control points: Decode path makes it a "
                        "motion")
                         .arg(route.controls.back().time, 0, 'f', 2)
                         .arg(route.controls.size()));
        emit transitionReady(true, {});
      });
}

bool AuthoringPanel::replacePath(const QString& name, const QString& what,
                                 const std::function<std::vector<LatentControlPoint>()>& make) {
  if (!model_) return false;
  std::vector<LatentControlPoint> controls;
  try {
    controls = make();  // copying or resampling a few hundred rows: microseconds
  } catch (const std::exception& error) {
    emit message(tr("Cannot make the %1: %2").arg(what, QString::fromUtf8(error.what())));
    return false;
  }
  AuthoringState next = state_;
  next.controls = std::move(controls);
  next.point = next.controls.front().point;
  if (!edit(name, next)) return false;
  emit message(tr("The %1 lasts %2 s, through %3 control points: Decode path makes it a motion")
                   .arg(what)
                   .arg(next.controls.back().time, 0, 'f', 2)
                   .arg(next.controls.size()));
  return true;
}

bool AuthoringPanel::makeBlend(const PathBlend& blend) {
  return replacePath(tr("Make Blend"), tr("blend"),
                     [this, blend] { return model_->blendControls(blend); });
}

bool AuthoringPanel::editSequencePath(int sequence, int first, int frames, int every) {
  return replacePath(tr("Edit Sequence Path"), tr("sequence's path"),
                     [=] { return model_->sequenceControls(sequence, first, frames, every); });
}

void AuthoringPanel::decodePath() {
  if (!model_) return;
  const std::shared_ptr<const AuthoringModel> model = model_;
  const AuthoringState state = state_;
  const bool cleanup = physicsCleanup();
  const std::string name = "authored " + std::to_string(++authoredCount_);
  decode_->setEnabled(false);
  emit message(tr("Decoding the path…"));
  runInBackground<Authored>(
      this,
      [model, state, cleanup, name]() -> Authored {
        try {
          return {model->author(state, cleanup, name), {}};
        } catch (const std::exception& error) {
          return {{}, QString::fromUtf8(error.what())};
        }
      },
      [this](const Authored& result) {
        decode_->setEnabled(state_.controls.size() >= 2);
        if (!result.error.isEmpty()) {
          emit message(tr("Cannot decode the path: %1").arg(result.error));
          return;
        }
        const Sequence& sequence = result.motion.dataset->sequences.front();
        emit message(
            tr("%1: %2 frames%3")
                .arg(QString::fromStdString(sequence.name))
                .arg(sequence.frames.rows())
                .arg(physicsCleanup() || result.motion.cleanedFrames > 0
                         ? tr(", %1 changed by the cleanup").arg(result.motion.cleanedFrames)
                         : QString()));
        emit authoredMotionReady(result.motion);
      });
}

bool AuthoringPanel::isModified() const { return !undo_->isClean(); }
void AuthoringPanel::markSaved() { undo_->setClean(); }
bool AuthoringPanel::hasWork() const {
  return !state_.controls.empty() || !state_.pins.empty() || undo_->count() > 0;
}

}  // namespace motionlab
