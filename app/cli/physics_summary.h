#pragma once
// The physics and gait report of a motion file, shared by `physics report` and `generate`.
#include <ostream>
#include <string>

namespace motionlab::cli {

// Prints the physics and gait reports of a motion `generate` has just written (.bvh, .amc or
// .csv on the CMU-35 skeleton, 30 fps). With `fix`, the motion is cleaned up first (foot skate,
// ground, joint limits), the file rewritten atomically and both reports (before / after) shown.
void reportGeneratedMotion(const std::string& path, bool fix, std::ostream& out);

}  // namespace motionlab::cli
