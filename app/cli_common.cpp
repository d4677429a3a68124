#include "app/cli_common.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <vector>

#include "core/pipeline/assets.h"

namespace egonav::cli {
namespace {
std::atomic<bool> g_cancel{false};
std::atomic<int> g_signal{0};
// The first signal asks the work to stop cleanly; a second one (the work did
// not stop soon enough for someone) ends the process as the signal would.
extern "C" void OnInterrupt(int signal) {
  if (g_cancel.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_signal = signal;
}
}  // namespace

void AddOutputFlags(CLI::App& command, OutputFlags& flags) {
  command.add_flag("--json", flags.json, "Print a machine-readable JSON summary on stdout");
  command.add_flag("-q,--quiet", flags.quiet, "No progress line on stderr");
}

Progress MakeProgress(const OutputFlags& flags) {
  // Ctrl+C and a scheduler's SIGTERM end the work the same way: what it has
  // written so far is left whole, its temporary files removed.
  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  Progress progress;
  progress.cancel = &g_cancel;
  if (!flags.quiet) progress.report = StderrProgressLine();
  return progress;
}

int CancellingSignal() { return g_signal; }

void PrintResult(const OutputFlags& flags, const nlohmann::json& json, const std::string& text,
                 const std::vector<std::string>& warnings) {
  EndStderrProgressLine();
  if (flags.json) std::cout << json.dump(2) << std::endl;  // the JSON carries the warnings too
  else std::cout << text << std::flush;
  // Also with --json: a script's stdout goes to a file, and a truncated video
  // or a preset that can never label forward must still reach the terminal.
  for (const std::string& warning : warnings) std::fprintf(stderr, "egonav: warning: %s\n", warning.c_str());
}

CLI::Validator NonEmptyPath() {
  return CLI::Validator([](std::string& text) -> std::string { return text.empty() ? "must not be empty" : ""; },
                        "PATH");
}

namespace {
CLI::Validator Bounded(double min, const std::string& unit, bool inclusive) {
  char bound[64];
  std::snprintf(bound, sizeof bound, "%s %g%s%s", inclusive ? ">=" : ">", min, unit.empty() ? "" : " ", unit.c_str());
  const std::string description = std::string("NUMBER ") + bound;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool numeric = end != text.c_str() && *end == 0;  // "inf" is one, "abc" is not
        if (numeric && std::isfinite(value) && (inclusive ? value >= min : value > min)) return {};
        return std::string(numeric ? "must be " : "must be a number ") + bound + ", got '" + text + "'";
      },
      description);
}
}  // namespace

CLI::Validator GreaterThan(double min, const std::string& unit) { return Bounded(min, unit, false); }
CLI::Validator AtLeast(double min, const std::string& unit) { return Bounded(min, unit, true); }

void AddOffFlag(CLI::App& command, const std::string& name, bool& on, const std::string& help) {
  command.add_flag_callback(name, [&on] { on = false; }, help);
}

std::string PresetHelp(const std::string& what) {
  std::string names;
  for (const std::string& n : pipeline::BundledPresetNames()) names += (names.empty() ? "" : ", ") + n;
  return what + ": " + (names.empty() ? std::string("a bundled name") : names + " (bundled)") + " or a JSON file";
}

std::pair<int, int> ParseSize(const std::string& text) {
  int w = 0, h = 0, used = 0;
  char x = 0;
  // %n: the whole text must be read ("640x36O" had been taken as 640x36).
  if (std::sscanf(text.c_str(), "%d%c%d%n", &w, &x, &h, &used) != 3 || used != static_cast<int>(text.size()) ||
      (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT, e.g. 1920x1080, got '" + text + "'");
  return {w, h};
}

namespace {
struct FieldFlag {
  CLI::Option* option;
  std::string what, field;
};
std::vector<FieldFlag>& FieldFlags() {
  static std::vector<FieldFlag> flags;  // the options live as long as the program's CLI::App
  return flags;
}
}  // namespace

CLI::Option* SetsField(CLI::Option* option, const std::string& what, const std::string& field) {
  FieldFlags().push_back({option, what, field});
  return option;
}

FlagErrorReport InTermsOfFlags(const Error& e) {
  // Two shapes: Error(what, "", "field 'x' problem") and Error(what, "x", problem).
  static const std::regex kFieldFirst("^field '([^']+)' (.*)$");
  const std::string message = e.what();
  std::string field = e.where(), problem = e.problem();
  if (std::smatch m; std::regex_match(problem, m, kFieldFirst)) {
    field = m[1];
    problem = m[2];
  }
  for (const FieldFlag& flag : FieldFlags()) {
    if (flag.field != field || flag.option->count() == 0) continue;
    if (message.rfind(flag.what + ": ", 0) != 0) continue;
    std::string typed;
    for (const std::string& value : flag.option->results()) typed += " " + value;
    return {flag.option->get_name() + typed + ": " + problem, true};
  }
  return {message, e.where().rfind("--", 0) == 0};
}

}  // namespace egonav::cli
