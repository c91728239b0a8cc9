// libFuzzer target: the BVH reader, and on what it accepts the BVH writer and the BVH -> ASF
// conversion (which must refuse cleanly what ASF cannot express).
#include <sstream>
#include <stdexcept>

#include "core/motion/skeleton_conversion.h"
#include "fuzz_support.h"
#include "io/bvh.h"
#include "io/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  try {
    const BvhMotion motion = readBvh(fuzz::writeInput(data, size, ".bvh"));
    std::ostringstream out;
    writeBvh(out, motion);
    try {
      const AsfConversion converted = bvhToAsf(motion.skeleton, motion.frames);
      (void)converted;
    } catch (const std::invalid_argument&) {
    }
  } catch (const ParseError&) {
  }
  return 0;
}
