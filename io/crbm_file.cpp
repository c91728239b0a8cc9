// CRBM and conditional-DBN model files (see crbm_file.h): the core's text format, a closing
// checksum line added here, and the checks that keep a damaged file from allocating more
// than it holds.
#include "io/crbm_file.h"

#include <charconv>
#include <filesystem>
#include <new>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/parse_error.h"
#include "io/text_reader.h"

namespace motionlab {

namespace {

// Model files are far below this; a bigger file is not one of ours.
constexpr size_t kMaxModelFileBytes = size_t(1) << 30;

long long parseCount(std::string_view token, bool* ok) {
  long long value = -1;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  *ok = error == std::errc() && end == token.data() + token.size() && value >= 0;
  return value;
}

// Every "matrix NAME ROWS COLS" header must be followed by at least ROWS * COLS values, each
// at least one digit and a separator: checked on the text before the core parser allocates
// the matrices from the header's sizes.
void checkMatrixSizes(const TextReader& reader, size_t lineCount) {
  const auto& lines = reader.lines();
  std::vector<size_t> bytesAfter(lineCount + 1, 0);
  for (size_t i = lineCount; i-- > 0;) bytesAfter[i] = bytesAfter[i + 1] + lines[i].size() + 1;
  for (size_t i = 0; i < lineCount; ++i) {
    const auto tokens = TextReader::tokens(lines[i]);
    if (tokens.size() != 4 || tokens[0] != "matrix") continue;
    bool rowsOk = false, colsOk = false;
    const long long rows = parseCount(tokens[2], &rowsOk), cols = parseCount(tokens[3], &colsOk);
    if (!rowsOk || !colsOk) continue;  // the core parser names the bad number
    const unsigned long long available = bytesAfter[i + 1] / 2;
    if ((cols > 0 && static_cast<unsigned long long>(rows) > available / cols) ||
        static_cast<unsigned long long>(rows * cols) > available)
      reader.fail(static_cast<int>(i) + 1,
                  "matrix " + std::string(tokens[1]) + " claims " + std::to_string(rows) + " x " +
                      std::to_string(cols) +
                      " values, more than the rest of the file holds (truncated or damaged file)");
  }
}

// Reads the file, verifies its checksum line when it has one (files written before the
// checksum have none and load as they did), checks the matrix sizes, and hands the text
// to the core parser.
template <typename Load>
auto loadFrom(const std::string& path, Load load) {
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw ParseError(path, 0, "cannot open the file for reading");
  const TextReader reader(path, /*allowEmpty=*/false, kMaxModelFileBytes);
  const auto& lines = reader.lines();
  size_t last = lines.size();
  while (last > 0 && TextReader::tokens(lines[last - 1]).empty()) --last;
  size_t contentLines = last;
  std::uint32_t stored = 0;
  bool valid = false;
  if (last > 0 && parseChecksumLine(lines[last - 1], &stored, &valid)) {
    if (!valid) reader.fail(static_cast<int>(last), "malformed checksum line");
    contentLines = last - 1;
    if (linesChecksum(lines, contentLines) != stored)
      reader.fail(0, "damaged file: its content does not match its checksum (edited or corrupted)");
  }
  checkMatrixSizes(reader, contentLines);
  std::string text;
  for (size_t i = 0; i < contentLines; ++i) (text += lines[i]) += '\n';
  std::istringstream in(text);
  try {
    return load(in);
  } catch (const std::bad_alloc&) {
    throw ParseError(path, 0, "the model is too large to load (damaged file?)");
  } catch (const std::exception& e) {
    throw ParseError(path, 0, e.what());
  }
}

template <typename Save>
void saveWithChecksum(const std::string& path, Save save) {
  std::ostringstream content;
  save(content);
  const std::string text = content.str();
  writeFileAtomically(path, [&](std::ostream& out) { out << text << checksumLine(text) << '\n'; });
}

}  // namespace

void saveCrbmFile(const std::string& path, const Crbm& crbm) {
  crbm.validate();  // before any file is touched
  saveWithChecksum(path, [&](std::ostream& out) { saveCrbm(crbm, out); });
}

Crbm loadCrbmFile(const std::string& path) {
  return loadFrom(path, [](std::istream& in) { return loadCrbm(in); });
}

void saveConditionalDbnFile(const std::string& path, const ConditionalDbn& dbn) {
  dbn.validate();
  saveWithChecksum(path, [&](std::ostream& out) { saveConditionalDbn(dbn, out); });
}

ConditionalDbn loadConditionalDbnFile(const std::string& path) {
  return loadFrom(path, [](std::istream& in) { return loadConditionalDbn(in); });
}

}  // namespace motionlab
