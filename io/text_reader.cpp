// Line-oriented reading shared by the text formats (see text_reader.h).
#include "io/text_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace motionlab {

TextReader::TextReader(const std::string& path, bool allowEmpty, size_t maxBytes) : path_(path) {
  // Only regular files: opening a FIFO blocks until a writer comes (forever, for a user who
  // gave the wrong path), and a directory "opens" and reports an absurd size.
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (path.empty()) throw ParseError("\"\"", 0, "empty file name");
  if (!error && fs::is_directory(status)) throw ParseError(path, 0, "is a directory, not a file");
  if (!error && fs::exists(status) && !fs::is_regular_file(status))
    throw ParseError(path, 0, "is not a regular file (a FIFO, socket or device?)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw ParseError(path, 0, "cannot read file");
  if (static_cast<size_t>(size) > maxBytes)
    throw ParseError(path, 0,
                     "file is " + std::to_string(size) + " bytes, more than the limit of " +
                         std::to_string(maxBytes));
  in.seekg(0, std::ios::beg);
  std::string content(static_cast<size_t>(size), '\0');
  in.read(content.data(), size);
  if (!in) throw ParseError(path, 0, "cannot read file");
  if (content.empty() && !allowEmpty) throw ParseError(path, 0, "file is empty");

  int lineNumber = 1;
  std::string current;
  for (size_t i = 0; i < content.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(content[i]);
    if (c == '\n' || c == '\r') {
      lines_.push_back(std::move(current));
      current.clear();
      if (c == '\r' && i + 1 < content.size() && content[i + 1] == '\n') ++i;
      ++lineNumber;
      continue;
    }
    if ((c < 0x20 && c != '\t' && c != '\f' && c != '\v') || c == 0x7f)
      throw ParseError(path, lineNumber,
                       "unexpected control byte 0x" + std::string(1, "0123456789abcdef"[c >> 4]) +
                           std::string(1, "0123456789abcdef"[c & 15]) +
                           " (binary data, not a text file?)");
    current.push_back(static_cast<char>(c));
  }
  if (!current.empty()) lines_.push_back(std::move(current));
}

void TextReader::fail(int line, const std::string& message) const {
  throw ParseError(path_, line, message);
}

std::vector<std::string_view> TextReader::tokens(std::string_view line) {
  std::vector<std::string_view> result;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) result.push_back(line.substr(start, i - start));
  }
  return result;
}

double TextReader::toDouble(std::string_view token, int line, const std::string& what) const {
  // strtod accepts forms like "1e-015" that from_chars also accepts; use strtod on a copy to
  // stay independent of the C++ library's floating from_chars support.
  const std::string text(token);
  if (text.empty()) fail(line, "missing " + what);
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) fail(line, what + " '" + text + "' is not a number");
  if (!std::isfinite(value) || errno == ERANGE) {
    if (!std::isfinite(value) || std::abs(value) > 1.0)  // underflow to 0 is harmless
      fail(line, what + " '" + text + "' is not a finite number");
  }
  return value;
}

long long TextReader::toInteger(std::string_view token, int line, const std::string& what) const {
  long long value = 0;
  const auto [ptr, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error == std::errc::result_out_of_range)
    fail(line, what + " '" + std::string(token) + "' is out of range");
  if (error != std::errc() || ptr != token.data() + token.size())
    fail(line, what + " '" + std::string(token) + "' is not an integer");
  return value;
}

}  // namespace motionlab
