#pragma once
// Line-oriented reading shared by the text formats: whole file in memory, CR/LF tolerant,
// rejects binary garbage, and numeric parsing that names file and line on failure.
#include <string>
#include <string_view>
#include <vector>

#include "io/parse_error.h"

namespace motionlab {

class TextReader {
 public:
  // Reads the file; throws ParseError if it cannot be opened, is empty (when allowEmpty is
  // false), exceeds maxBytes, or contains NUL or other control bytes (binary data).
  explicit TextReader(const std::string& path, bool allowEmpty = false,
                      size_t maxBytes = size_t(1) << 30);

  const std::string& path() const { return path_; }
  // Lines without their terminators (LF, CRLF or CR).
  const std::vector<std::string>& lines() const { return lines_; }

  [[noreturn]] void fail(int line, const std::string& message) const;  // line is 1-based

  // Whitespace-separated tokens of a line.
  static std::vector<std::string_view> tokens(std::string_view line);
  // Strict conversions: the whole token must be a finite number; otherwise ParseError.
  double toDouble(std::string_view token, int line, const std::string& what) const;
  long long toInteger(std::string_view token, int line, const std::string& what) const;

 private:
  std::string path_;
  std::vector<std::string> lines_;
};

}  // namespace motionlab
