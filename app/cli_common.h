// Shared pieces of the `egonav` subcommands: progress on stderr, Ctrl+C as
// cancellation, and printing results as text or JSON.
#pragma once

#include <atomic>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/util/progress.h"

namespace egonav::cli {

struct OutputFlags {
  bool json = false;   // machine-readable summary on stdout
  bool quiet = false;  // no progress line
};

void AddOutputFlags(CLI::App& command, OutputFlags& flags);

// Progress on stderr (unless quiet); Ctrl+C requests cancellation.
Progress MakeProgress(const OutputFlags& flags);

// Prints `json` when --json, otherwise `text`.
void PrintResult(const OutputFlags& flags, const nlohmann::json& json, const std::string& text);

// Parses "WxH" (e.g. "1920x1080"); throws CLI::ValidationError.
std::pair<int, int> ParseSize(const std::string& text);

}  // namespace egonav::cli
