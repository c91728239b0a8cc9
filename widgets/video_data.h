#pragma once
// What the Video dock shows, as value types shared immutably between the GUI thread and the
// thread pool: a clip with its Table 2 split and fixed mask (core/experiments/video_table2.h)
// and its k-NN reconstructions, and what a GP model trained on the clip's training frames
// gives (each training frame decoded from its latent point; the test frames' missing pixels
// reconstructed from the present ones by core/gp/fixed_mask_reconstruction.h). Only calls
// into core; no modelling here.
#include <Eigen/Core>
#include <QString>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/experiments/video_frames.h"
#include "core/experiments/video_table2.h"

namespace motionlab {

class GpLatentModel;
class ProgressObserver;

struct VideoClipData {
  QString name;    // what the browser calls it, e.g. "missa 32x32"
  QString source;  // the file or folder it was read from
  VideoFrames clip;
  VideoProtocol protocol;
  // k-NN on the present pixels, k = 1..: test frames x pixels (grey levels), and their errors.
  std::vector<Eigen::MatrixXd> nearest;
  std::vector<PixelErrors> nearestErrors;

  // Non-empty for a video drawn from a model (sampleVideoClip) rather than read from a file:
  // what drew it. Its frames are all "training" frames; it has no test frames and no k-NN.
  QString sampledFrom;
  bool isSample() const { return !sampledFrom.isEmpty(); }

  int testFrames() const { return static_cast<int>(protocol.test.size()); }
  int trainingFrames() const { return static_cast<int>(protocol.train.size()); }
  // The position of a clip frame in the test (or training) frames, or -1.
  int testIndexOf(int clipFrame) const;
  int trainingIndexOf(int clipFrame) const;
  // The k (1-based) with the lowest MAE.
  int bestK() const;
  Eigen::MatrixXd testTruth() const;  // test frames x pixels
};

// The protocol picked by the clip's name ("missa", "ocean" / "seawave", "dog"; otherwise
// Missa's: blocks of four frames alternating, the top 54.5% of rows missing) and k-NN with
// k = 1..5. Throws std::invalid_argument (a colour clip, too few frames for the split).
std::shared_ptr<const VideoClipData> makeVideoClipData(const QString& name, const QString& source,
                                                       VideoFrames clip);
// The Table 2 protocol name for a clip's file name.
std::string videoProtocolNameFor(const QString& source);

// A GP model's view of the clip. The model must have been trained on the clip's training
// frames, in order, in grey levels (as the window's video data set gives them).
struct VideoModelOutput {
  QString label;                      // "VGPDS, 60 iterations"
  Eigen::MatrixXd trainingDecoded;    // training frames x pixels: each latent point decoded
  Eigen::MatrixXd testReconstructed;  // test frames x pixels (empty: not reconstructed yet)
  PixelErrors errors;                 // of testReconstructed on the missing pixels
  int testIterations = 0;
};

// The time stamps of the test frames on the model's time line, when the model's training rows
// are the clip's training frames at `trainingTimes` (the window's data set places them one
// frame period apart, leaving the test frames out): a test frame between two training frames
// is placed linearly between their stamps, one before the first or after the last one mean
// training step per clip frame further out.
Eigen::VectorXd videoTestTimes(const VideoProtocol& protocol, const Eigen::VectorXd& trainingTimes);

// Decodes the training frames (predict at the model's latent posterior) and, with testIterations >
// 0, reconstructs the test frames' missing pixels (the decoupled fixed-mask variant; VGPDS's test
// latents start from the temporal prior at videoTestTimes). std::invalid_argument when the
// model's training rows do not fit the clip.
VideoModelOutput reconstructVideoClip(const GpLatentModel& model, const VideoClipData& clip,
                                      int testIterations, ProgressObserver* observer = nullptr);

// A new video drawn from a VGPDS model trained on `clip`'s training frames (as the window
// trains it, in grey levels): latent paths from the temporal prior at `frames` time stamps
// one training step apart after the last training frame (their smooth part), each frame the
// mapping's mean at its latent point (GpLatentModel::sampleSequence). Named after the clip
// and the seed. std::invalid_argument for a model without dynamics or of another frame size.
std::shared_ptr<const VideoClipData> sampleVideoClip(const GpLatentModel& model,
                                                     const VideoClipData& clip, int frames,
                                                     std::uint64_t seed);

}  // namespace motionlab
