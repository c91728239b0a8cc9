#pragma once
// From a Dataset to the rows a model trains on, and from model rows back to raw channels.
// Only calls into core (the CMU-35 59-column representation); no modelling here.
#include <Eigen/Core>

#include "widgets/training_types.h"

namespace motionlab {

struct Dataset;

// The CMU-35 benchmark (62 CMU channels) becomes the 59-column representation of its
// sequences labelled "train" (all sequences if none is), with those labelled "test" held out;
// any other data set is used as it is (times from its frame rate). walksOnly keeps the
// training sequences labelled "walk"; maxSequences > 0 then keeps only the first ones. Throws
// std::invalid_argument when nothing is left.
TrainingData prepareTrainingData(const Dataset& dataset, int maxSequences = 0,
                                 bool walksOnly = false);
// Whether any sequence of the data set is labelled "walk" (a walk model can be trained).
bool hasWalks(const Dataset& dataset);
// The mean cadence (steps/min, core/physics/walk_gait.h) of the training sequences of `data`
// labelled "walk", measured on the data set's skeleton; NaN without a skeleton, a frame rate
// or a walk with steps.
double trainingWalkCadence(const Dataset& dataset, const TrainingData& data);

// Model rows (m x D) of one training sequence back to raw channels (m x raw channels), given
// the raw frame just before the first row (the CMU-35 representation stores root motion as
// differences to it; other data ignore it).
Eigen::MatrixXd decodeToRaw(const TrainingData& data, const Eigen::MatrixXd& modelRows,
                            const Eigen::VectorXd& previousRawFrame);

// For CMU-35 data on an ASF skeleton: the root of `generatedRows` (model rows that follow
// the first `precedingRows` rows of the training sequence at `range`, whose raw frames are
// `raw`) follows the planted foot, as `motionlab-cli generate` does
// (core/physics/planted_root.h). Returns false, changing nothing, for other data.
bool plantGeneratedFeet(const TrainingData& data, const Dataset& dataset,
                        const Eigen::MatrixXd& raw, RowRange range, int precedingRows,
                        Eigen::MatrixXd& generatedRows);

// The raw frame (index into the data set's sequence) that row `row` of a training sequence
// was built from.
inline int rawFrameOfRow(const TrainingData& data, int row) { return row + data.rawFrameOffset; }

}  // namespace motionlab
