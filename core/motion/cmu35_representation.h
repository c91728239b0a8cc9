#pragma once
// The 59-dimensional `cmu35gplvm` representation of the CMU subject-35 walk/jog benchmark
// (Lawrence's DATASETS toolbox, as used by the GP-LVM and VGPDS papers), exactly as
// resources/data/cmu35/PREPROCESSING.md §2–3 describes it, and its inverse.
//
// Forward (one raw sequence of n frames of the 62 CMU-35 channels, degrees -> n-1 rows):
//   columns  0..49  the 50 kept joint angles (raw channels 7–38, 41–47, 49–50, 53–59, 61–62,
//                   1-based), in radians, folded into [-pi/2, pi/2] by asin(sin(angle));
//   column  50, 51  dX, dZ = root.TX / root.TZ of the previous frame minus the current one;
//   column  52      Y = root.TY of the current frame;
//   column  53, 54  sin RX, sin RZ of the current frame;
//   column  55      dsin RY = sin RY(previous) - sin RY(current);
//   column  56, 57  cos RX, cos RZ of the current frame;
//   column  58      dcos RY = cos RY(previous) - cos RY(current).
// Each sequence loses its first frame (it has no predecessor). The six remaining raw
// channels (lclavicle ry rz, lfingers rx, rclavicle ry rz, rfingers rx) are constant for
// this subject and are dropped; their values are kept so the inverse can restore them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/motion/dataset.h"

namespace motionlab {

constexpr int kCmu35RawChannels = 62;
constexpr int kCmu35Gplvm59Columns = 59;
constexpr int kCmu35Gplvm59Angles = 50;
constexpr int kCmu35Gplvm59DxColumn = 50;  // the root's ground-plane step, previous - current
constexpr int kCmu35Gplvm59DzColumn = 51;
constexpr double kCmu35Gplvm59TimeStep = 0.05;  // the VGPDS demo's time stamps

// The 62 raw channel names of subject 35 ("root.TX", ..., "rthumb.rz"), i.e. what
// AsfSkeleton::channelNames() gives for 35.asf.
const std::vector<std::string>& cmu35RawChannelNames();
// The 59 column names, as in resources/data/cmu35/cmu35gplvm_columns_59.txt
// ("ang:lfemur.rx", ..., "d_root.TX(prev-cur)", "root.TY", "sin:root.RX", ...).
const std::vector<std::string>& cmu35Gplvm59ColumnNames();
// 0-based raw channel of each of the 50 angle columns.
const std::vector<int>& cmu35Gplvm59AngleChannels();
// 0-based raw channels dropped as constant: 38, 39, 47, 50, 51, 59.
const std::vector<int>& cmu35Gplvm59ConstantChannels();

// Missing-data blocks of the benchmark (0-based columns of the 59):
std::vector<int> legIndices();   // 7..13: rfemur rx ry rz, rtibia rx, rfoot rx rz, rtoes rx
std::vector<int> bodyIndices();  // 20..49: thorax ... rthumb rz

struct RowRange {
  int start = 0;  // first row
  int end = 0;    // one past the last row
  int size() const { return end - start; }
};

struct Cmu35Gplvm59 {
  std::vector<std::string> columnNames;  // the 59 names (cmu35Gplvm59ColumnNames())
  Eigen::MatrixXd values;                // one row per frame (first frame of each sequence dropped)
  std::vector<std::string> sequenceNames;
  std::vector<RowRange> ranges;  // rows of each sequence in `values`
  Eigen::VectorXd times;         // per row: 0, 0.05, 0.10, ... restarting for every sequence
  // Values (degrees) of cmu35Gplvm59ConstantChannels() to restore on the way back: the means
  // of those channels over the raw frames the representation was built from (for the test
  // split: the training means).
  Eigen::VectorXd constantChannelValues;
};

// Builds the representation of the given raw sequences (62 channels, degrees), concatenated
// in the given order. Throws std::invalid_argument naming the sequence if one does not have
// 62 columns, has fewer than 2 frames or holds a non-finite value; or if `raw62` is empty.
Cmu35Gplvm59 toGplvm59(const std::vector<Sequence>& raw62);

// The benchmark split: train = all 31 training sequences (2613 x 59); test = 35_29 only
// (124 x 59), with the training constantChannelValues. Throws std::invalid_argument if
// `train` does not hold 31 sequences or `test` has no sequence named "35_29".
struct Cmu35Gplvm59Split {
  Cmu35Gplvm59 train;
  Cmu35Gplvm59 test;
};
Cmu35Gplvm59Split cmu35Gplvm59Split(const std::vector<Sequence>& train,
                                    const std::vector<Sequence>& test);

// The representation's sequences, one Sequence per range (named, no labels).
std::vector<Sequence> sequencesOf(const Cmu35Gplvm59& rows);
// Those of them whose raw trial (the sequence of the same name in `raw`) has `label` as its
// first label, e.g. the 22 training walks ("walk") for a walk model: jogs pull a CRBM's
// generated walks off the gait (docs/BENCHMARKS.md, gait).
std::vector<Sequence> sequencesLabelled(const Cmu35Gplvm59& rows, const std::vector<Sequence>& raw,
                                        const std::string& label);

// The rows of the named sequences only, in the order of `names` (times and names kept, the
// constant-channel values of `rows`). Throws std::invalid_argument naming a sequence that
// `rows` does not hold, or when `names` is empty.
Cmu35Gplvm59 rowsOfSequences(const Cmu35Gplvm59& rows, const std::vector<std::string>& names);

// Root state of the raw frame before the first row (what differencing removed).
struct Cmu35RootState {
  double x = 0.0;          // root.TX
  double z = 0.0;          // root.TZ
  double ryDegrees = 0.0;  // root.RY
};

// The inverse for one sequence: `rows` (m x 59, original units) -> m x 62 raw channels
// (degrees). Root X/Z are integrated (current = previous - difference) from `initial`;
// RY = atan2 of the integrated sine and cosine; RX, RZ = atan2(sin, cos); angles are
// converted to degrees (they stay folded into [-90, 90] degrees, the forward map cannot tell
// 100 from 80); the dropped channels take `constantChannelValues` (6 entries, degrees).
// Rotations come back in (-180, 180]. Throws std::invalid_argument on wrong sizes.
Eigen::MatrixXd fromGplvm59(const Eigen::MatrixXd& rows,
                            const Eigen::VectorXd& constantChannelValues,
                            const Cmu35RootState& initial = {});

// The root as the inverse integrates it: X, Z and RY's sine and cosine, kept unnormalised
// (as fromGplvm59 sums them), so stepping row by row gives the same frames as the whole.
struct Cmu35RootIntegral {
  double x = 0.0, z = 0.0, sinRy = 0.0, cosRy = 1.0;
  Cmu35RootIntegral() = default;
  explicit Cmu35RootIntegral(const Cmu35RootState& state);
};
// One row of the inverse: writes the 62 raw channels of `row` into `raw` and advances `root`
// past it. fromGplvm59 is this over every row. Throws std::invalid_argument on wrong sizes.
void fromGplvm59Row(const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& row,
                    const Eigen::VectorXd& constantChannelValues, Cmu35RootIntegral& root,
                    Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> raw);

// Column normalisation used for scoring (origBias / origScale of the demos):
// bias = column means, scale = 1 / column standard deviation with the N-1 denominator.
// A column with zero variance gets scale 1 (it then stays 0 after normalising).
// Throws std::invalid_argument with fewer than 2 rows.
struct ColumnNormalisation {
  Eigen::RowVectorXd bias;
  Eigen::RowVectorXd scale;
  Eigen::MatrixXd normalise(const Eigen::MatrixXd& values) const;    // (values - bias) .* scale
  Eigen::MatrixXd denormalise(const Eigen::MatrixXd& values) const;  // values ./ scale + bias
};
ColumnNormalisation columnNormalisation(const Eigen::MatrixXd& values);

}  // namespace motionlab
