// motionlab-cli: the headless front end. Each verb parses its options, calls the core and
// io layers, and prints results on stdout; errors go to stderr with a non-zero exit code
// (1 for bad data or failed I/O, 2 for a misused command line).
#include <iomanip>
#include <iostream>

#include "arguments.h"
#include "core/numerics/parallel.h"
#include "verbs.h"

namespace motionlab::cli {

namespace {
std::map<std::string, std::vector<Verb>>& registrations() {
  static std::map<std::string, std::vector<Verb>> verbs;
  return verbs;
}
std::map<std::string, Verb>& table() {
  static std::map<std::string, Verb> verbs;
  return verbs;
}
}  // namespace

std::string optionValue(const std::vector<std::string>& args, const std::string& name) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--" + name && i + 1 < args.size()) return args[i + 1];
    if (args[i].rfind("--" + name + "=", 0) == 0) return args[i].substr(name.size() + 3);
  }
  return "";
}

bool registerVerbs(const std::vector<Verb>& verbs) {
  for (const Verb& verb : verbs) {
    std::vector<Verb>& same = registrations()[verb.name];
    same.push_back(verb);
    if (same.size() == 1) {
      table()[verb.name] = verb;
      continue;
    }
    // Combine: dispatch on `accepts`, fall back to the one without it.
    Verb combined = same.front();
    combined.usage.clear();
    combined.summary.clear();
    for (const Verb& v : same) {
      combined.usage += (combined.usage.empty() ? "" : "\n") + v.usage;
      combined.summary += (combined.summary.empty() ? "" : "; ") + v.summary;
    }
    const std::vector<Verb> candidates = same;
    combined.run = [candidates](const std::vector<std::string>& args) {
      for (const Verb& v : candidates)
        if (v.accepts && v.accepts(args)) return v.run(args);
      for (const Verb& v : candidates)
        if (!v.accepts) return v.run(args);
      return candidates.front().run(args);
    };
    combined.accepts = {};
    table()[verb.name] = combined;
  }
  return true;
}

const std::map<std::string, Verb>& registeredVerbs() { return table(); }

}  // namespace motionlab::cli

namespace {

using motionlab::cli::registeredVerbs;

bool wantsHelp(const std::vector<std::string>& args) {
  for (const std::string& arg : args)
    if (arg == "--help" || arg == "-h") return true;
  return false;
}

void printOverview(std::ostream& out) {
  out << "usage: motionlab-cli <command> [options]   (motionlab-cli <command> --help for "
         "details)\n\ncommands:\n";
  for (const auto& [name, verb] : registeredVerbs())
    out << "  " << std::left << std::setw(18) << name << verb.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  motionlab::keepFreedMemoryForReuse();
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printOverview(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 2 : 0;
  }
  // Two-word verbs ("dataset info") first, then one-word ones.
  std::string name = args[0];
  size_t consumed = 1;
  if (args.size() >= 2 && registeredVerbs().count(args[0] + " " + args[1])) {
    name = args[0] + " " + args[1];
    consumed = 2;
  } else if (!registeredVerbs().count(name)) {
    bool group = false;
    for (const auto& [verbName, verb] : registeredVerbs())
      if (verbName.rfind(name + " ", 0) == 0) {
        group = true;
        (wantsHelp(args) ? std::cout : std::cerr) << verb.usage << "\n";
      }
    if (group) return wantsHelp(args) ? 0 : 2;
    std::cerr << "motionlab-cli: unknown command '" << name << "'\n";
    printOverview(std::cerr);
    return 2;
  }
  const auto& verb = registeredVerbs().at(name);
  const std::vector<std::string> rest(args.begin() + static_cast<std::ptrdiff_t>(consumed),
                                      args.end());
  if (wantsHelp(rest)) {
    std::cout << verb.usage;
    return 0;
  }
  try {
    return verb.run(rest);
  } catch (const motionlab::cli::UsageError& error) {
    std::cerr << "motionlab-cli " << name << ": " << error.what() << "\n" << verb.usage;
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "motionlab-cli " << name << ": error: " << error.what() << "\n";
    return 1;
  }
}
