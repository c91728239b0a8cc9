#pragma once
// The one error type of the I/O layer: always names the file, and the line when there is one.
#include <stdexcept>
#include <string>

namespace motionlab {

class ParseError : public std::runtime_error {
 public:
  // line <= 0 means "no particular line".
  ParseError(const std::string& file, int line, const std::string& message)
      : std::runtime_error(format(file, line, message)),
        file_(file),
        line_(line),
        message_(message) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& message) {
    return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
  }
  std::string file_;
  int line_;
  std::string message_;
};

}  // namespace motionlab
