// libFuzzer target: the GP model file reader (header, matrices, checksum, model validation).
#include <stdexcept>

#include "fuzz_support.h"
#include "io/gp_model_file.h"
#include "io/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  try {
    const GpLatentModel model = loadGpModelFile(fuzz::writeInput(data, size, ".model"));
    (void)model;
  } catch (const ParseError&) {
  }
  return 0;
}
