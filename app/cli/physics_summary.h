#pragma once
// The physics and gait report of a motion file, shared by `physics report`, `generate` and
// `sample`, and their --plant-feet.
#include <Eigen/Core>
#include <ostream>
#include <string>

#include "io/cmu35_export.h"

namespace motionlab::cli {

// What happens to a motion `generate`, `sample` or `author` has just written before it is
// reported: --detail gives it the high band of the CMU-35 training walks
// (core/motion/motion_detail.h), --physics cleans it up (foot skate, ground, joint limits).
struct GeneratedMotionSteps {
  bool detail = false;
  bool fix = false;
};
// Prints the physics and gait reports of a motion just written (.bvh, .amc or .csv on the
// CMU-35 skeleton, 30 fps), after the steps asked for; each step rewrites the file atomically,
// and with `fix` both reports (before / after the cleanup) are shown.
void reportGeneratedMotion(const std::string& path, const GeneratedMotionSteps& steps,
                           std::ostream& out);

// --plant-feet: the root of `rows` (new 59-dim rows continuing `trial` after its first
// `precedingRows` rows) follows the planted foot (core/physics/planted_root.h), after the
// model made them; prints one line on what moved.
void plantFeet(const Cmu35Benchmark& benchmark, const Cmu35Trial& trial, int precedingRows,
               Eigen::MatrixXd& rows, std::ostream& out);

// The mean cadence of the 22 CMU-35 training walks (steps per minute, their last 10 s at 30
// fps), measured as `physics report` measures any motion.
double cmu35WalkCadence();

}  // namespace motionlab::cli
