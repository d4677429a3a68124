// egonav: the headless command line. Thin: parses arguments, calls core/pipeline,
// prints one clear line on error.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "app/cli_commands.h"
#include "core/util/error.h"

int main(int argc, char** argv) {
  CLI::App app{"egonav: egocentric walking videos -> robot navigation episodes"};
  app.require_subcommand(1);
  egonav::cli::AddProcessCommand(app);
  egonav::cli::AddBatchCommand(app);
  egonav::cli::AddExportCommand(app);
  egonav::cli::AddSimCommand(app);
  egonav::cli::AddEvalCommand(app);
  egonav::cli::AddInspectCommands(app);
  egonav::cli::AddProxyCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const egonav::Cancelled&) {
    std::fprintf(stderr, "\negonav: cancelled\n");
    return 130;
  } catch (const egonav::Error& e) {
    std::fprintf(stderr, "\negonav: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\negonav: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
