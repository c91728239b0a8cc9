// libFuzzer target: the AMC reader against a fixed skeleton (tests/data/asf/tiny.asf), and on
// what it accepts the AMC writer.
#include <sstream>
#include <stdexcept>

#include "fuzz_support.h"
#include "io/asf_amc.h"
#include "io/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  static const AsfSkeleton skeleton = readAsf(MOTIONLAB_FUZZ_SKELETON);
  try {
    const AmcMotion motion = readAmc(fuzz::writeInput(data, size, ".amc"), skeleton);
    std::ostringstream out;
    writeAmc(out, skeleton, motion.frames);
  } catch (const ParseError&) {
  }
  return 0;
}
