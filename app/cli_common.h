// Shared pieces of the `egonav` subcommands: progress on stderr, Ctrl+C as
// cancellation, and printing results as text or JSON.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/util/error.h"
#include "core/util/progress.h"

namespace egonav::cli {

struct OutputFlags {
  bool json = false;   // machine-readable summary on stdout
  bool quiet = false;  // no progress line
};

void AddOutputFlags(CLI::App& command, OutputFlags& flags);

// Progress on stderr (unless quiet); Ctrl+C requests cancellation.
Progress MakeProgress(const OutputFlags& flags);
// The signal that cancelled the work (SIGINT from Ctrl+C, SIGTERM from a
// cluster scheduler's preemption); 0 when none came.
int CancellingSignal();

// Prints `json` when --json, otherwise `text`, on stdout, and then (without
// --json: the JSON carries them) each warning as "egonav: warning: ..." on
// stderr, beside the progress and errors, so that a summary piped to a file
// does not hide them.
void PrintResult(const OutputFlags& flags, const nlohmann::json& json, const std::string& text,
                 const std::vector<std::string>& warnings = {});

// Checks that a number is finite and > `min` (GreaterThan) or >= `min`
// (AtLeast), with a message in the option's unit ("must be > 0 GiB"); CLI11's
// own ranges print their bounds as 300-digit numbers.
CLI::Validator GreaterThan(double min, const std::string& unit);
CLI::Validator AtLeast(double min, const std::string& unit);
// A path that is not empty ("-o ''" had failed as "cannot create directory: Invalid argument").
CLI::Validator NonEmptyPath();

// A flag that turns a setting off: `--no-refine` sets `*on` to false. (CLI11's
// "!--no-refine" prints "{false}" into the help.)
void AddOffFlag(CLI::App& command, const std::string& name, bool& on, const std::string& help);

// "Motion preset: default, head-worn, paper (bundled) or a JSON file", from the
// presets there are; `what` replaces "Motion preset".
std::string PresetHelp(const std::string& what = "Motion preset");

// Core names a bad setting by its options struct and field ("vo options:
// field 'frame_stride' must be >= 0"); the user typed a flag. SetsField records
// that `option` sets `field` of the options core calls `what` (the text before
// the colon), so that InTermsOfFlags can name the flag and what was typed.
CLI::Option* SetsField(CLI::Option* option, const std::string& what, const std::string& field);
// add_option with its default shown in the help, setting `field` of core's
// `what` options (SetsField).
template <typename T>
CLI::Option* AddFieldOption(CLI::App& command, const std::string& name, T& value, const std::string& help,
                            const std::string& what, const std::string& field) {
  return SetsField(command.add_option(name, value, help)->capture_default_str(), what, field);
}
// What the command line says of a core Error: "--frame-stride -1: must be >= 0
// (...)" when a flag the user gave set the field `e` names, e.what() otherwise
// (the bad value came from elsewhere, a preset or a default). A bad flag value
// is a usage mistake (exit status 2, as for the values the parser itself
// checks), whether the parser or core found it; so is an Error whose `where`
// is a flag ("--shard"). Anything else is bad input, a file (status 1).
struct FlagErrorReport {
  std::string message;
  bool usage_mistake = false;
};
FlagErrorReport InTermsOfFlags(const Error& e);

// Parses "WxH" (e.g. "1920x1080"); throws CLI::ValidationError.
std::pair<int, int> ParseSize(const std::string& text);

}  // namespace egonav::cli
