#include "io/crbm_file.h"

#include <fstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/parse_error.h"

namespace motionlab {

namespace {

template <typename Load>
auto loadFrom(const std::string& path, Load load) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the file for reading");
  try {
    return load(in);
  } catch (const std::runtime_error& e) {
    throw ParseError(path, 0, e.what());
  }
}

}  // namespace

void saveCrbmFile(const std::string& path, const Crbm& crbm) {
  crbm.validate();  // before any file is touched
  writeFileAtomically(path, [&](std::ostream& out) { saveCrbm(crbm, out); });
}

Crbm loadCrbmFile(const std::string& path) {
  return loadFrom(path, [](std::istream& in) { return loadCrbm(in); });
}

void saveConditionalDbnFile(const std::string& path, const ConditionalDbn& dbn) {
  dbn.validate();
  writeFileAtomically(path, [&](std::ostream& out) { saveConditionalDbn(dbn, out); });
}

ConditionalDbn loadConditionalDbnFile(const std::string& path) {
  return loadFrom(path, [](std::istream& in) { return loadConditionalDbn(in); });
}

}  // namespace motionlab
