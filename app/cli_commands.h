// Registration of the `egonav` subcommands. Each adds itself to the app and
// runs in its callback; errors propagate to main() as egonav::Error.
#pragma once

#include <CLI/CLI.hpp>

#include "app/cli_common.h"
#include "core/pipeline/process.h"
#include "core/util/error.h"

namespace egonav::cli {

// The keypoint extractor's flags (--features, --max-keypoints,
// --superpoint-weights); AddFeatureFlags adds the matcher's to them.
void AddExtractorFlags(CLI::App& command, pipeline::ProcessOptions& options);
void AddFeatureFlags(CLI::App& command, pipeline::ProcessOptions& options);
void AddVoFlags(CLI::App& command, pipeline::ProcessOptions& options);

void AddProcessCommand(CLI::App& app);
void AddBatchCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddSimCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddEvalRelposeCommand(CLI::App& eval);
void AddInspectCommands(CLI::App& app);
void AddProxyCommand(CLI::App& app);

}  // namespace egonav::cli
