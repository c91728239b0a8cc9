// libFuzzer target: the CRBM and conditional-DBN model file readers.
#include <stdexcept>

#include "fuzz_support.h"
#include "io/crbm_file.h"
#include "io/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  const std::string& path = fuzz::writeInput(data, size, ".crbm");
  try {
    const Crbm crbm = loadCrbmFile(path);
    (void)crbm;
  } catch (const ParseError&) {
  }
  try {
    const ConditionalDbn dbn = loadConditionalDbnFile(path);
    (void)dbn;
  } catch (const ParseError&) {
  }
  return 0;
}
