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
};

// Returns true so that a file can register from a namespace-scope initialiser.
bool registerVerbs(const std::vector<Verb>& verbs);
const std::map<std::string, Verb>& registeredVerbs();

}  // namespace motionlab::cli
