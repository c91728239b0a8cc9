#pragma once
// Shortest text that reads back as the same double, for the text formats MotionLab writes.
#include <string>

namespace motionlab {

// Shortest decimal text that reads back to exactly the same double ("0.1", "-3.2e-15").
std::string formatShortest(double value);

}  // namespace motionlab
