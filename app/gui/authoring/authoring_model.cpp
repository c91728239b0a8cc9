// The authoring state and the model bound to its data (authoring_model.h).
#include "app/gui/authoring/authoring_model.h"

#include <QCoreApplication>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/authoring/transitions.h"
#include "core/motion/skeleton_conversion.h"
#include "core/physics/foot_cleanup.h"
#include "widgets/confidence_image.h"
#include "widgets/training_data.h"

namespace motionlab {

namespace {

bool sameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0);
}

}  // namespace

bool AuthoringState::operator==(const AuthoringState& other) const {
  if (!sameBits(point, other.point) || interpolation != other.interpolation ||
      controls.size() != other.controls.size() || pins.size() != other.pins.size())
    return false;
  for (std::size_t i = 0; i < controls.size(); ++i)
    if (std::memcmp(&controls[i].time, &other.controls[i].time, sizeof(double)) != 0 ||
        !sameBits(controls[i].point, other.controls[i].point))
      return false;
  for (std::size_t i = 0; i < pins.size(); ++i)
    if (pins[i].bone != other.pins[i].bone || !sameBits(pins[i].target, other.pins[i].target))
      return false;
  return true;
}

void AuthoringState::validate(int q) const {
  if (point.size() != q)
    throw std::invalid_argument("the edited point has " + std::to_string(point.size()) +
                                " coordinates, the model " + std::to_string(q));
  for (std::size_t i = 0; i < controls.size(); ++i) {
    if (controls[i].point.size() != q)
      throw std::invalid_argument("control point " + std::to_string(i + 1) + " has " +
                                  std::to_string(controls[i].point.size()) +
                                  " coordinates, the model " + std::to_string(q));
    if (i > 0 && !(controls[i].time > controls[i - 1].time))
      throw std::invalid_argument("control point " + std::to_string(i + 1) + "'s time " +
                                  std::to_string(controls[i].time) +
                                  " s is not after the previous point's");
  }
}

AuthoringModel::AuthoringModel(const GpSnapshot& snapshot, std::shared_ptr<const Dataset> dataset)
    : snapshot_(snapshot),
      dataset_(std::move(dataset)),
      decoder_(snapshot.model ? *snapshot.model
                              : throw std::invalid_argument("no GP model to author with")) {
  if (!snapshot_.data || snapshot_.data->rows.cols() != decoder_.outputDim())
    throw std::invalid_argument("the model's training data are not known");
  const TrainingData& data = *snapshot_.data;
  if (dataset_) {
    const int channels = dataset_->dimension();
    const int sequence = data.datasetSequence.empty() ? -1 : data.datasetSequence.front();
    firstFrameBefore_ = Eigen::VectorXd::Zero(channels);
    if (sequence >= 0 && sequence < static_cast<int>(dataset_->sequences.size())) {
      const Eigen::MatrixXd& frames =
          dataset_->sequences[static_cast<std::size_t>(sequence)].frames;
      const int row = std::max(0, data.rawFrameOffset - 1);
      if (row < frames.rows()) firstFrameBefore_ = frames.row(row).transpose();
    }
    if (!data.cmu35 && channels != decoder_.outputDim()) dataset_.reset();  // not its channels
  }
  if (const AsfSkeleton* asf = asfSkeleton()) {
    PoseFunction pose;
    if (data.cmu35) {
      pose = cmu35PoseFunction(*asf, data.constantChannelValues);
    } else if (asf->channelCount() == decoder_.outputDim()) {
      const AsfSkeleton skeleton = *asf;
      pose = [skeleton](const Eigen::RowVectorXd& row) {
        return forwardKinematics(skeleton, row.transpose());
      };
    }
    if (pose && !effectors().empty())
      solver_ = std::make_unique<LatentIkSolver>(decoder_, std::move(pose));
  }
}

const AsfSkeleton* AuthoringModel::asfSkeleton() const {
  return hasSkeleton() ? std::get_if<AsfSkeleton>(&*dataset_->skeleton) : nullptr;
}

Eigen::VectorXd AuthoringModel::frameAt(const Eigen::RowVectorXd& point, double* variance) const {
  const Eigen::RowVectorXd row = decoder_.decodePoint(point, variance);
  if (data().cmu35) return cmu35BodyFrameChannels(row, data().constantChannelValues);
  return row.transpose();
}

BoneSegments AuthoringModel::segmentsOf(const Eigen::VectorXd& frame) const {
  if (!hasSkeleton()) return {};
  return std::visit(
      [&frame](const auto& skeleton) -> BoneSegments {
        using T = std::decay_t<decltype(skeleton)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return {};
        } else {
          if (frame.size() != skeleton.channelCount()) return {};
          return skeletonSegments(skeleton, frame);
        }
      },
      *dataset_->skeleton);
}

std::vector<AuthoringModel::Effector> AuthoringModel::effectors() const {
  std::vector<Effector> found;
  const AsfSkeleton* asf = asfSkeleton();
  if (!asf) return found;
  const std::pair<const char*, const char*> candidates[] = {{"left foot", "lfoot"},
                                                            {"right foot", "rfoot"},
                                                            {"left hand", "lhand"},
                                                            {"right hand", "rhand"}};
  for (const auto& [label, bone] : candidates)
    if (asf->findBone(bone) >= 0)
      found.push_back({QCoreApplication::translate("AuthoringModel", label), bone});
  return found;
}

double AuthoringModel::centimetresPerUnit() const {
  const AsfSkeleton* asf = asfSkeleton();
  return asf ? cmu35CentimetresPerUnit(*asf) : 1.0;
}

Eigen::Vector3d AuthoringModel::jointPosition(const std::string& bone,
                                              const Eigen::RowVectorXd& point) const {
  if (!solver_) throw std::invalid_argument("this model's skeleton has no joints to pin");
  const Pose pose = solver_->poseAt(point);
  return pose.positions.at(static_cast<std::size_t>(asfEffectorIndex(*asfSkeleton(), bone)));
}

LatentIkResult AuthoringModel::solvePins(const std::vector<AuthoringPin>& pins,
                                         const Eigen::RowVectorXd& start,
                                         bool stayConfident) const {
  if (!solver_) throw std::invalid_argument("this model's skeleton has no joints to pin");
  if (pins.empty()) throw std::invalid_argument("no joint is pinned");
  std::vector<EffectorTarget> targets;
  for (const AuthoringPin& pin : pins)
    targets.push_back({asfEffectorIndex(*asfSkeleton(), pin.bone), pin.target, 1.0});
  return solver_->solve(targets, start,
                        stayConfident ? confidentLatentIkOptions(decoder_) : LatentIkOptions{});
}

double AuthoringModel::frameRate() const {
  return dataset_ && dataset_->frameRate > 0 ? dataset_->frameRate : 30.0;
}

Eigen::MatrixXd AuthoringModel::pathLatents(const AuthoringState& state) const {
  if (state.controls.empty()) return {};
  const LatentPath path(state.controls, state.interpolation);
  return path.sample(path.frameTimes(frameRate()));
}

int AuthoringModel::trainingRow(int sequence, int row) const {
  const std::vector<RowRange>& ranges = data().ranges;
  if (sequence < 0 || sequence >= static_cast<int>(ranges.size()))
    throw std::invalid_argument("no training sequence " + std::to_string(sequence + 1));
  const RowRange& range = ranges[static_cast<std::size_t>(sequence)];
  if (row < 0 || row >= range.size())
    throw std::invalid_argument("row " + std::to_string(row) + " is outside the sequence's " +
                                std::to_string(range.size()) + " rows");
  return range.start + row;
}

std::vector<LatentControlPoint> AuthoringModel::controlsAlong(const Eigen::MatrixXd& path,
                                                              double spacing) const {
  const double rate = frameRate();
  const int every = std::max(1, static_cast<int>(std::lround(spacing * rate)));
  std::vector<LatentControlPoint> controls;
  const int frames = static_cast<int>(path.rows());
  for (int f = 0; f < frames; f += every) controls.push_back({f / rate, path.row(f)});
  if (frames > 0 && (frames - 1) % every != 0)
    controls.push_back({(frames - 1) / rate, path.row(frames - 1)});
  return controls;
}

std::vector<LatentControlPoint> AuthoringModel::transitionControls(int fromSequence, int fromRow,
                                                                   int toSequence, int toRow,
                                                                   double spacing) const {
  const LatentTransition transition = latentTransition(
      decoder_, data().ranges, trainingRow(fromSequence, fromRow), trainingRow(toSequence, toRow));
  return controlsAlong(transition.path, spacing);
}

Eigen::MatrixXd AuthoringModel::stretchLatents(int sequence, int first, int frames) const {
  if (frames < 2)
    throw std::invalid_argument("a stretch needs at least two frames (it has " +
                                std::to_string(frames) + ")");
  const int start = trainingRow(sequence, first);
  trainingRow(sequence, first + frames - 1);  // the stretch ends inside the sequence
  return decoder_.trainingLatents().middleRows(start, frames);
}

std::vector<LatentControlPoint> AuthoringModel::sequenceControls(int sequence, int first,
                                                                 int frames, int every) const {
  if (every < 1)
    throw std::invalid_argument("control points every " + std::to_string(every) + " frames");
  return controlsAlong(stretchLatents(sequence, first, frames), every / frameRate());
}

std::vector<LatentControlPoint> AuthoringModel::blendControls(const PathBlend& blend) const {
  const Eigen::MatrixXd a = stretchLatents(blend.sequenceA, blend.firstA, blend.framesA);
  const Eigen::MatrixXd b = stretchLatents(blend.sequenceB, blend.firstB, blend.framesB);
  // The blend lasts as long as the two stretches on average: a walk blended with a slower
  // one comes out in between.
  const int frames = static_cast<int>(std::lround(0.5 * (blend.framesA + blend.framesB)));
  return controlsAlong(blendPaths(a, b, frames, blend.from, blend.to), 0.0);
}

AuthoredMotion AuthoringModel::author(const AuthoringState& state, bool cleanup,
                                      const std::string& name) const {
  state.validate(latentDim());
  if (state.controls.size() < 2)
    throw std::invalid_argument("a path needs at least two control points (it has " +
                                std::to_string(state.controls.size()) + ")");
  const Eigen::MatrixXd latents = pathLatents(state);
  const DecodedPoints decoded = decoder_.decode(latents);
  AuthoredMotion motion;
  motion.variance = decoded.variance;
  Eigen::MatrixXd frames = decodeToRaw(data(), decoded.mean, firstFrameBefore_);
  if (cleanup) {
    const AsfSkeleton* asf = asfSkeleton();
    if (!asf)
      throw std::invalid_argument("physics cleanup needs an ASF skeleton (this data set has " +
                                  std::string(hasSkeleton() ? "a BVH one" : "none") + ")");
    PhysicsMotion physics;
    physics.skeleton = *asf;
    physics.frames = frames;
    physics.frameRate = frameRate();
    physics.metresPerUnit = asfLengthToMetres(*asf);
    physics.unitsSource = "ASF :units length";
    // As `physics fix` on CMU-35: each swing lifted to the clearance of the data set's own
    // walks (the sequences labelled "walk"), when it has any.
    std::vector<PhysicsMotion> walks;
    if (dataset_)
      for (const Sequence& s : dataset_->sequences)
        if (s.frames.cols() == frames.cols() && s.hasLabel("walk"))
          walks.push_back(
              {*asf, s.frames, frameRate(), physics.metresPerUnit, physics.unitsSource});
    const std::optional<SwingProfile> clearance = swingProfileIfAny(walks, {});
    CleanupOptions options;
    if (clearance) options.swingClearance = &*clearance;
    CleanupResult cleaned = cleanupMotion(physics, options);
    frames = std::move(cleaned.frames);
    motion.cleanedFrames = cleaned.framesChanged;
  }
  auto dataset = std::make_shared<Dataset>();
  dataset->name = name;
  dataset->frameRate = frameRate();
  if (dataset_) {
    dataset->channelNames = dataset_->channelNames;
    dataset->skeleton = dataset_->skeleton;
  } else {
    for (Eigen::Index c = 0; c < frames.cols(); ++c)
      dataset->channelNames.push_back("channel " + std::to_string(c + 1));
  }
  dataset->description = "authored in the latent space: " + std::to_string(state.controls.size()) +
                         " control points, " + pathInterpolationName(state.interpolation) +
                         (cleanup ? ", physics cleanup" : "");
  dataset->sequences.push_back(Sequence{name, std::move(frames), {"authored"}});
  dataset->validate();
  motion.dataset = std::move(dataset);
  return motion;
}

QImage AuthoringModel::confidenceImage(int dimX, int dimY, const Eigen::RowVectorXd& heldAt,
                                       int grid, GridAxis* xAxis, GridAxis* yAxis) const {
  return motionlab::confidenceImage(decoder_, dimX, dimY, heldAt, grid, xAxis, yAxis);
}

}  // namespace motionlab
