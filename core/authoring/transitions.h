#pragma once
// Transitions between two frames of a model's training data through the confident region of
// its latent space, and CRBM continuation of a motion from any of its frames.
//
// A transition is a cheapest route on a graph over the training latent means: each row is
// linked to the next row of its sequence and to its k nearest neighbours in latent space (and
// the Euclidean minimum spanning tree's edges join what those leave apart); an
// edge costs its latent length times the mean predictive variance at its two ends and its
// midpoint, relative to the median variance of the training points (so a route prefers to stay
// where the model is sure, and a jump across a gap costs what the gap's variance says). The
// route is then played at the training data's median latent speed (per frame) through a
// Catmull-Rom spline, so that it moves like the data it passes through.
#include <Eigen/Core>
#include <vector>

#include "core/authoring/latent_decoder.h"
#include "core/motion/cmu35_representation.h"  // RowRange
#include "core/rbm/crbm.h"

namespace motionlab {

struct TransitionOptions {
  int neighbours = 8;           // k nearest latent neighbours linked per training row
  double varianceWeight = 1.0;  // exponent on the relative variance in an edge's cost
  double speedScale = 1.0;      // > 1 plays the route faster than the data's median speed
  int maxFrames = 100000;
};

struct LatentTransition {
  std::vector<int> route;    // training rows visited, from the first to the last
  Eigen::MatrixXd path;      // frames x Q, the latent point of every frame
  Eigen::VectorXd variance;  // frames: the predictive variance along the path
  double cost = 0.0;         // of the route on the graph
  double length = 0.0;       // latent length of the route
};

// fromRow and toRow index the training rows (the decoder's training latents); `sequences`
// are the model's training sequences (consecutive rows within one are linked). Throws
// std::invalid_argument on rows out of range or bad options.
LatentTransition latentTransition(const LatentDecoder& decoder,
                                  const std::vector<RowRange>& sequences, int fromRow, int toRow,
                                  const TransitionOptions& options = {});

// `count` new frames continuing `motion` (rows = frames in the CRBM's input units) after
// frame `fromFrame`: the CRBM is seeded with the `order` frames ending at fromFrame, so frames
// after it play no part. Throws std::invalid_argument when fromFrame is outside the motion or
// has fewer than order - 1 frames before it, or the widths disagree.
Eigen::MatrixXd continueWithCrbm(const Crbm& crbm, const Eigen::MatrixXd& motion, int fromFrame,
                                 int count, const CrbmGenerationOptions& options = {});

}  // namespace motionlab
