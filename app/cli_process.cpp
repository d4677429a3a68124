// egonav process INPUT -o DIR: video or image folder -> session + diagnostics.
#include <filesystem>

#include "app/cli_commands.h"
#include "core/pipeline/assets.h"
#include "core/pipeline/outputs.h"
#include "core/pipeline/process.h"
#include "core/pipeline/summary.h"

namespace egonav::cli {

void AddExtractorFlags(CLI::App& cmd, pipeline::ProcessOptions& o) {
  AddFieldOption(cmd, "--features", o.extractor.type,
                 "Keypoint extractor: orb, sift, superpoint",
                 "extractor options", "type");
  AddFieldOption(cmd, "--max-keypoints", o.extractor.max_keypoints,
                 "Keypoints per frame (-1 = all)",
                 "extractor options", "max_keypoints");
  SetsField(cmd.add_option("--superpoint-weights", o.superpoint_weights, "SuperPoint weights (.pth)"), "options",
            "superpoint_weights");
}

void AddFeatureFlags(CLI::App& cmd, pipeline::ProcessOptions& o) {
  AddExtractorFlags(cmd, o);
  AddFieldOption(cmd, "--matcher", o.matcher.type,
                 "Matcher: mnn (mutual NN + ratio test), lightglue",
                 "matcher options", "type");
  AddFieldOption(cmd, "--ratio", o.matcher.ratio,
                 "Lowe ratio of the mnn matcher (1 = off)",
                 "matcher options", "ratio");
  SetsField(cmd.add_option("--lightglue-weights", o.lightglue_weights, "LightGlue weights (.pth)"), "options",
            "lightglue_weights");
}

void AddVoFlags(CLI::App& cmd, pipeline::ProcessOptions& o) {
  AddFieldOption(cmd, "--ransac", o.vo.ransac_method,
                 "Essential-matrix estimator: ransac, magsac",
                 "vo options", "ransac_method");
  AddFieldOption(cmd, "--ransac-threshold", o.vo.ransac_threshold_px,
                 "Inlier threshold, pixels at VO resolution",
                 "vo options", "ransac_threshold_px");
  AddOffFlag(cmd, "--no-refine", o.vo.refine_essential,
             "Keep RANSAC's best-sample pose per keyframe interval (no polishing on the inliers)");
  AddOffFlag(cmd, "--no-track-refine", o.vo.track_refine,
             "Keep the matched keypoints where the detector put them (no sub-pixel tracking refinement)");
  AddFieldOption(cmd, "--process-width", o.vo.process_width_px,
                 "Frames are shrunk to this width for VO, pixels (0 = the video's own; never enlarged)",
                 "vo options", "process_width_px");
  AddFieldOption(cmd, "--frame-stride", o.vo.frame_stride,
                 "Measure every Nth frame, rotations in between interpolated (0 = auto: about 30 Hz, 2 at 60 fps; 4 "
                 "suits SuperPoint+LightGlue at 60 fps)",
                 "vo options", "frame_stride");
  CLI::Option* calibration =
      cmd.add_option("--calibration", o.calibration_path, "Camera intrinsics JSON (default: from --hfov)");
  // Both at once: the calibration wins, so an --hfov given with it was a mistake.
  AddFieldOption(cmd, "--hfov", o.hfov_deg,
                 "Field of view across the picture's long side without calibration, degrees (a phone's "
                 "horizontal one; a portrait video's vertical one)",
                 "options", "hfov_deg")->excludes(calibration);
  AddFieldOption(cmd, "--folder-fps", o.folder_fps, "Frame rate of numbered image folders", "options", "folder_fps");
}

void AddProcessCommand(CLI::App& app) {
  struct Args {
    std::string input, out_dir, preset = "default";
    bool overwrite = false, no_feature_log = false;
    pipeline::ProcessOptions options;
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("process", "Video or image folder -> VO -> actions -> session");
  cmd->add_option("INPUT", args->input, "Video file (mp4/mov, H.264/HEVC) or image folder")->required();
  cmd->add_option("-o,--output", args->out_dir,
                  "Output folder (session.json, diagnostics.csv, trajectory.tum, session.vo_features.bin)")
      ->required()->check(NonEmptyPath());
  cmd->add_option("--preset", args->preset, PresetHelp())
      ->capture_default_str();
  cmd->add_option("--instruction", args->options.instruction, "Language prompt of the episode");
  cmd->add_option("--max-frames", args->options.max_frames, "Stop after N frames (default: all)")
      ->check(AtLeast(1, "frames"));
  cmd->add_flag("--allow-no-motion", args->options.allow_no_motion, "Keep a video in which nothing moves");
  cmd->add_flag("--overwrite", args->overwrite, "Replace a finished output folder");
  cmd->add_flag("--no-feature-log", args->no_feature_log,
                "Do not write session.vo_features.bin (the keypoints and matches the studio overlays draw)");
  AddFeatureFlags(*cmd, args->options);
  AddVoFlags(*cmd, args->options);
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args, cmd] {
    // A video carries its own frame rate; the flag was meant for something else.
    std::error_code ec;
    if (cmd->count("--folder-fps") > 0 && std::filesystem::is_regular_file(args->input, ec))
      throw CLI::ValidationError("--folder-fps is for numbered image folders; " + args->input +
                                 " is a file, a video with its own frame rate");
    args->options.folder_fps_assumed = cmd->count("--folder-fps") == 0;
    args->options.motion = pipeline::LoadPreset(args->preset);
    std::filesystem::path out(args->out_dir);
    if (pipeline::IsCompleteOutput(out) && !args->overwrite)
      throw Error("output", out.string(), "already holds a processed session (use --overwrite to replace it)");
    // Made before minutes of VO (an unwritable folder fails now, and the
    // feature log is written into it); removed again if the run fails.
    const bool made_folder = !std::filesystem::exists(out);
    pipeline::PrepareOutputFolder(out);
    if (!args->no_feature_log) args->options.feature_log_path = pipeline::FeatureLogPathFor(out / pipeline::kSessionFileName);
    dataset::Session session;
    try {
      session = pipeline::ProcessVideo(args->input, args->options, MakeProgress(args->output));
    } catch (...) {
      std::error_code ec;
      if (made_folder && std::filesystem::is_empty(out, ec)) std::filesystem::remove(out, ec);
      throw;
    }
    if (args->overwrite) pipeline::PrepareToReplace(session, out);
    pipeline::WriteProcessOutputs(session, out, args->overwrite);
    nlohmann::json summary = pipeline::SessionSummary(session);
    summary["output"] = out.string();
    if (pipeline::NamesPresetFile(args->preset)) summary["preset_file"] = args->preset;
    PrintResult(args->output, summary,
                pipeline::FormatSummary(summary) + "  wrote " + (out / pipeline::kSessionFileName).string() + "\n",
                session.warnings);
  });
}

}  // namespace egonav::cli
