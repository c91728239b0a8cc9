// libFuzzer target: the ASF reader, and on what it accepts the ASF writer and the ASF -> BVH
// conversion of the rest pose.
#include <sstream>
#include <stdexcept>

#include "core/motion/skeleton_conversion.h"
#include "fuzz_support.h"
#include "io/asf_amc.h"
#include "io/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  try {
    const AsfSkeleton skeleton = readAsf(fuzz::writeInput(data, size, ".asf"));
    std::ostringstream out;
    try {
      writeAsf(out, skeleton);
    } catch (const std::invalid_argument&) {
    }
    try {
      const BvhConversion converted =
          asfToBvh(skeleton, Eigen::MatrixXd::Zero(1, skeleton.channelCount()));
      (void)converted;
    } catch (const std::invalid_argument&) {
    }
  } catch (const ParseError&) {
  }
  return 0;
}
