#include "app/cli_common.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "core/pipeline/assets.h"

namespace egonav::cli {
namespace {
std::atomic<bool> g_cancel{false};
extern "C" void OnInterrupt(int) { g_cancel = true; }
}  // namespace

void AddOutputFlags(CLI::App& command, OutputFlags& flags) {
  command.add_flag("--json", flags.json, "Print a machine-readable JSON summary on stdout");
  command.add_flag("-q,--quiet", flags.quiet, "No progress line on stderr");
}

Progress MakeProgress(const OutputFlags& flags) {
  std::signal(SIGINT, OnInterrupt);
  Progress progress;
  progress.cancel = &g_cancel;
  if (!flags.quiet) progress.report = StderrProgressLine();
  return progress;
}

void PrintResult(const OutputFlags& flags, const nlohmann::json& json, const std::string& text) {
  if (flags.json)
    std::cout << json.dump(2) << std::endl;
  else
    std::cout << text << std::flush;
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
        const bool parsed = end != text.c_str() && *end == 0 && std::isfinite(value);
        if (parsed && (inclusive ? value >= min : value > min)) return {};
        return std::string("must be ") + bound + ", got '" + text + "'";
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
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT, e.g. 1920x1080, got '" + text + "'");
  return {w, h};
}

}  // namespace egonav::cli
