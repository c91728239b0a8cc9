// libFuzzer target: the CSV reader through openDataset (text columns, sequences), and on what
// it accepts the CSV writer, whose output must read back to the same table.
#include <sstream>
#include <stdexcept>

#include "fuzz_support.h"
#include "io/csv.h"
#include "io/datasets.h"
#include "io/parse_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace motionlab;
  const std::string& path = fuzz::writeInput(data, size, ".csv");
  try {
    const Dataset dataset = openDataset(path);
    (void)dataset;
  } catch (const ParseError&) {
  }
  try {
    const CsvTable table = readCsv(path);
    std::ostringstream out;
    writeCsv(out, table.columns, table.values);
    const std::string& again = fuzz::writeInput(reinterpret_cast<const uint8_t*>(out.str().data()),
                                                out.str().size(), ".csv");
    const CsvTable back = readCsv(again);
    // The writer must write what the reader gives back (column names and values exactly).
    if (back.columns != table.columns || back.values != table.values) __builtin_trap();
  } catch (const ParseError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
