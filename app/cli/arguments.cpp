// Command-line parsing for motionlab-cli (see arguments.h).
#include "arguments.h"

#include <cmath>
#include <cstdlib>

namespace motionlab::cli {

Arguments::Arguments(const std::vector<std::string>& args,
                     const std::set<std::string>& valueOptions,
                     const std::set<std::string>& flags) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
      std::string name = arg.substr(2), value;
      const size_t equals = name.find('=');
      const bool inlineValue = equals != std::string::npos;
      if (inlineValue) {
        value = name.substr(equals + 1);
        name = name.substr(0, equals);
      }
      if (flags.count(name) && !inlineValue) {
        flags_.insert(name);
      } else if (valueOptions.count(name)) {
        if (!inlineValue) {
          if (i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value");
          value = args[++i];
        }
        if (values_.count(name)) throw UsageError("option --" + name + " given twice");
        values_[name] = value;
      } else {
        throw UsageError("unknown option --" + name);
      }
    } else {
      positional_.push_back(arg);
    }
  }
}

std::string Arguments::required(const std::string& option) const {
  const auto found = values_.find(option);
  if (found == values_.end()) throw UsageError("missing required option --" + option);
  return found->second;
}

std::string Arguments::value(const std::string& option, const std::string& fallback) const {
  const auto found = values_.find(option);
  return found == values_.end() ? fallback : found->second;
}

std::string Arguments::choice(const std::string& option, const std::vector<std::string>& choices,
                              const std::string& fallback) const {
  const std::string chosen = fallback.empty() ? required(option) : value(option, fallback);
  for (const std::string& c : choices)
    if (c == chosen) return chosen;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw UsageError("--" + option + " '" + chosen + "' is not one of: " + list);
}

double Arguments::number(const std::string& option, double fallback) const {
  const auto found = values_.find(option);
  if (found == values_.end()) return fallback;
  char* end = nullptr;
  const double parsed = std::strtod(found->second.c_str(), &end);
  if (found->second.empty() || *end != '\0' || !std::isfinite(parsed))
    throw UsageError("--" + option + " '" + found->second + "' is not a number");
  return parsed;
}

void Arguments::expectPositional(size_t count, const std::string& what) const {
  if (positional_.size() < count) throw UsageError("missing " + what);
  if (positional_.size() > count)
    throw UsageError("unexpected argument '" + positional_[count] + "'");
}

}  // namespace motionlab::cli
