// Names the flag a user mistyped, for both executables (egonav, egonav-gui):
// CLI11 reports a misspelt flag by what it could not place ("The following
// arguments were not expected: 320 --proces-width", or a required flag
// "missing" for --ground-truht), not by the flag itself.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace egonav::cli {

// "--proces-width is not a flag of egonav process (did you mean
// --process-width?); see egonav process --help", "-x is not a flag of ...",
// or "" when every flag typed is one of the commands given (the stray word is
// then a positional argument). Only flags at most two edits away are offered.
std::string UnknownFlag(CLI::App& app, int argc, char** argv);

// Levenshtein distance: insertions, deletions and substitutions of one character.
size_t EditDistance(const std::string& a, const std::string& b);

}  // namespace egonav::cli
