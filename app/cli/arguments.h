#pragma once
// Command-line parsing for motionlab-cli: positional arguments, "--name value" options and
// "--flag" switches, each verb declaring which it accepts.
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace motionlab::cli {

// Misuse of the command line (unknown option, missing value, bad choice): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Arguments {
 public:
  // `args` excludes the program and verb names. Throws UsageError on an option not in
  // `valueOptions` / `flags` or a value option without its value.
  Arguments(const std::vector<std::string>& args, const std::set<std::string>& valueOptions,
            const std::set<std::string>& flags);

  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& option) const {
    return values_.count(option) || flags_.count(option);
  }
  // The value of a required option; UsageError naming it when absent.
  std::string required(const std::string& option) const;
  std::string value(const std::string& option, const std::string& fallback) const;
  // The value must be one of `choices`.
  std::string choice(const std::string& option, const std::vector<std::string>& choices,
                     const std::string& fallback = "") const;
  double number(const std::string& option, double fallback) const;
  // Exactly `count` positional arguments, named in `what` for the message.
  void expectPositional(size_t count, const std::string& what) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace motionlab::cli
