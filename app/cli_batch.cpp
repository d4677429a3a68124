// egonav batch SOURCE -o OUT_ROOT [--jobs N] [--shard i/N]
#include <algorithm>

#include "app/cli_commands.h"
#include "core/pipeline/assets.h"
#include "core/pipeline/batch.h"
#include "core/util/text.h"

namespace egonav::cli {

void AddBatchCommand(CLI::App& app) {
  struct Args {
    std::string source, out_root, preset = "default", shard = "0/1";
    pipeline::ProcessOptions options;
    pipeline::BatchOptions batch;
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Process a folder or manifest of videos (resumable: finished outputs are skipped)");
  cmd->add_option("SOURCE", args->source,
                  "Folder of videos (not its subfolders; hidden files skipped), or manifest (one path per line, "
                  "optionally a tab and the output's name; lines starting with '#' are comments)")
      ->required();
  cmd->add_option("-o,--output", args->out_root,
                  "Root folder; one subfolder per video, named by its stem (clashing stems: walk, walk_mp4, ...)")
      ->required()
      ->check(NonEmptyPath());
  AddFieldOption(*cmd, "-j,--jobs", args->batch.jobs, "Videos processed at once", "batch options", "jobs");
  cmd->add_option("--shard", args->shard,
                  "i/N: take every N-th video starting at the i-th, 0 <= i < N (cluster job arrays)")
      ->capture_default_str();
  cmd->add_option("--preset", args->preset, PresetHelp())->capture_default_str();
  cmd->add_option("--instruction", args->options.instruction, "Language prompt of every episode");
  cmd->add_flag("--overwrite", args->batch.overwrite, "Redo finished outputs too");
  cmd->add_flag("--no-feature-log", [args](int64_t) { args->batch.feature_logs = false; },
                "Do not write each session's session.vo_features.bin (the keypoints and matches the studio overlays draw)");
  cmd->add_flag("--allow-no-motion", args->options.allow_no_motion, "Keep videos in which nothing moves");
  AddFeatureFlags(*cmd, args->options);
  AddVoFlags(*cmd, args->options);
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args, cmd] {
    args->options.motion = pipeline::LoadPreset(args->preset);
    args->batch.Check();  // what was typed first, before the source is listed
    auto [shard_index, shard_count] = pipeline::ParseShard(args->shard);
    auto items = pipeline::SelectShard(pipeline::ListBatchInputs(args->source, args->out_root),
                                       shard_index, shard_count);
    std::error_code ec;
    if (cmd->count("--folder-fps") > 0 &&
        std::none_of(items.begin(), items.end(),
                     [&](const pipeline::BatchItem& item) { return std::filesystem::is_directory(item.input, ec); }))
      throw CLI::ValidationError("--folder-fps is for numbered image folders; none of the " +
                                 CountOf(static_cast<int64_t>(items.size()), "input") + " is a folder");
    args->options.folder_fps_assumed = cmd->count("--folder-fps") == 0;
    pipeline::BatchReport report =
        pipeline::RunBatch(items, args->options, args->batch, MakeProgress(args->output));
    std::string text = std::to_string(report.processed) + " processed, " +
                       std::to_string(report.skipped) + " skipped (already done), " +
                       (report.busy ? std::to_string(report.busy) + " left to another run (busy), " : "") +
                       std::to_string(report.failures.size()) + " failed\n";
    for (const auto& [input, error] : report.failures) text += "  failed: " + error + "\n";
    if (report.cancelled) text = "cancelled: " + text;
    PrintResult(args->output, report.ToJson(), text, report.warnings);
    if (report.cancelled) throw Cancelled();  // exit 130, after saying what was done
    if (!report.failures.empty())
      throw Error("batch", args->source,
                  std::to_string(report.failures.size()) + " of " + std::to_string(items.size()) +
                      (items.size() == 1 ? " input" : " inputs") + " failed");
  });
}

}  // namespace egonav::cli
