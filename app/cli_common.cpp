#include "app/cli_common.h"

#include <csignal>
#include <cstdio>
#include <iostream>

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

std::pair<int, int> ParseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw CLI::ValidationError("--size", "expected WIDTHxHEIGHT, e.g. 1920x1080, got '" + text + "'");
  return {w, h};
}

}  // namespace egonav::cli
