// egonav: the headless command line. Thin: parses arguments, calls core/pipeline,
// prints one clear line on error.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <regex>
#include <string>

#include <CLI/CLI.hpp>

#include "app/cli_commands.h"
#include "app/cli_common.h"
#include "app/unknown_flag.h"
#include "core/util/error.h"
#include "core/util/progress.h"
#include "core/video/library_log.h"

namespace {

// CLI11 reads a misspelt command ("egonav proces", "egonav eval lables") as a
// stray argument and answers "A subcommand is required". Returns the message
// naming it and the commands there are, or "" when the command words are known.
std::string UnknownCommand(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path = "egonav";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    std::vector<CLI::App*> commands = at->get_subcommands([](CLI::App*) { return true; });
    if (commands.empty() || word.empty() || word[0] == '-') return "";
    auto found = std::find_if(commands.begin(), commands.end(), [&](CLI::App* c) { return c->check_name(word); });
    if (found == commands.end()) {
      std::string names;
      for (CLI::App* c : commands) names += (names.empty() ? "" : ", ") + c->get_name();
      return "unknown command '" + word + "' (" + path + " has: " + names + "); see " + path + " --help";
    }
    at = *found;
    path += " " + word;
  }
  return "";
}

// CLI11 reports a value it cannot convert as "Could not convert: --jobs = abc";
// said the way the other flag errors are: "--jobs abc: must be a whole number".
std::string ConversionMessage(CLI::App& app, const std::string& message) {
  static const std::regex kCannotConvert("^Could not convert: (\\S+) = (.*)$");
  std::smatch m;
  if (!std::regex_match(message, m, kCannotConvert)) return message;
  const std::string flag = m[1], value = m[2];
  // The option of the innermost command given that has this flag.
  std::string type;
  for (CLI::App* at = &app; at;) {
    if (const CLI::Option* option = at->get_option_no_throw(flag)) type = option->get_type_name();
    const std::vector<CLI::App*> given = at->get_subcommands();
    at = given.empty() ? nullptr : given.front();
  }
  static const std::regex kWholeNumber("^[+-]?[0-9]+$");
  if (type.find("INT") != std::string::npos && std::regex_match(value, kWholeNumber))
    return flag + " " + value + ": is out of range";
  const std::string expected = type.find("INT") != std::string::npos ? "a whole number"
                               : type.find("FLOAT") != std::string::npos || type.find("NUMBER") != std::string::npos
                                   ? "a number"
                                   : "a valid value";
  return flag + " " + value + ": must be " + expected;
}

int Fail(const char* kind, const std::string& message, int status) {
  egonav::EndStderrProgressLine();
  std::fprintf(stderr, "egonav: %s: %s\n", kind, message.c_str());
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  egonav::video::QuietLibraryLogs();
  CLI::App app{"egonav: egocentric walking videos -> robot navigation episodes", "egonav"};
  app.set_version_flag("--version", "egonav " EGONAV_VERSION);
  app.require_subcommand(1);
  egonav::cli::AddProcessCommand(app);
  egonav::cli::AddBatchCommand(app);
  egonav::cli::AddExportCommand(app);
  egonav::cli::AddSimCommand(app);
  egonav::cli::AddEvalCommand(app);
  egonav::cli::AddInspectCommands(app);
  egonav::cli::AddProxyCommand(app);
  if (std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty())
    return Fail("error", unknown, 2);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ConversionError& e) {
    return Fail("error", ConversionMessage(app, e.what()) + " (see --help)", 2);
  } catch (const CLI::ParseError& e) {
    // A misspelt flag is the cause of what CLI11 says first: a stray value,
    // or a required flag "missing" (--ground-truht for --ground-truth).
    const std::string flag = egonav::cli::UnknownFlag(app, argc, argv);
    return Fail("error", flag.empty() ? std::string(e.what()) + " (see --help)" : flag, 2);
  } catch (const egonav::Cancelled& e) {
    egonav::EndStderrProgressLine();
    const std::string left = e.note().empty() ? "" : " (" + e.note() + ")";  // what the cancelled work left
    std::fprintf(stderr, "egonav: cancelled%s\n", left.c_str());
    const int signal = egonav::cli::CancellingSignal();
    return 128 + (signal ? signal : SIGINT);  // 130 for Ctrl+C, 143 for SIGTERM, as the shell reports them
  } catch (const egonav::Error& e) {
    const egonav::cli::FlagErrorReport report = egonav::cli::InTermsOfFlags(e);
    return Fail("error", report.message, report.usage_mistake ? 2 : 1);
  } catch (const std::exception& e) {
    return Fail("internal error", e.what(), 70);  // EX_SOFTWARE: a bug, not the user's input
  }
  return 0;
}
