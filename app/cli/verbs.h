#pragma once
// The verbs of motionlab-cli. Each verbs_*.cpp file registers its verbs at start-up, so
// adding a verb touches only its own file.
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace motionlab::cli {

struct Verb {
  std::string name;     // "train", "dataset info", ...
  std::string summary;  // one line for the overview
  std::string usage;    // shown by --help and on misuse
  std::function<int(const std::vector<std::string>&)> run;
  // Several files may register the same verb for different models (train: GP models here,
  // CRBMs there): the first registration whose `accepts` says yes runs; one without `accepts`
  // is the fallback. Their usages are shown together.
  std::function<bool(const std::vector<std::string>&)> accepts = {};
};

// The value of "--name VALUE" or "--name=VALUE" in args, or "" when absent (for `accepts`).
std::string optionValue(const std::vector<std::string>& args, const std::string& name);

// Returns true so that a file can register from a namespace-scope initialiser.
bool registerVerbs(const std::vector<Verb>& verbs);
const std::map<std::string, Verb>& registeredVerbs();

}  // namespace motionlab::cli
