// egonav sim walk -o DIR [--duration S] [--fps F] [--size WxH] [--seed N] [--trajectory FILE.tum]
#include "app/cli_commands.h"
#include "core/pipeline/assets.h"
#include "core/sim/simulate.h"

namespace egonav::cli {

void AddSimCommand(CLI::App& app) {
  struct Args {
    std::string out_dir, size = "1920x1080", trajectory, style = "head", preset = "default";
    sim::SimOptions options;
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sim = app.add_subcommand("sim", "Synthetic walks with ground truth");
  sim->require_subcommand(1);
  CLI::App* cmd = sim->add_subcommand("walk", "Render a walk through a room: video.mp4, groundtruth.tum, actions.csv");
  cmd->add_option("-o,--output", args->out_dir, "Output folder")->required()->check(NonEmptyPath());
  AddFieldOption(*cmd, "--duration", args->options.duration_s, "Length, seconds", "sim options", "duration_s");
  AddFieldOption(*cmd, "--fps", args->options.fps, "Frame rate", "sim options", "fps");
  CLI::Option* size = cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
  SetsField(SetsField(size, "sim options", "width"), "sim options", "height");
  // CLI11 reads "-1" into an unsigned as 2^64 - 1: refused before it converts.
  const CLI::Validator not_negative(
      [](std::string& text) {
        return text.rfind('-', 0) == 0 ? "must be a whole number >= 0, got '" + text + "'" : std::string();
      },
      "UINT");
  cmd->add_option("--seed", args->options.seed, "Walk seed (intents and camera motion), >= 0")
      ->check(not_negative)
      ->capture_default_str();
  cmd->add_option("--style", args->style,
                  "Camera style: head (glasses, looking around like the measured walk of the method's SPEC "
                  "section 7), handheld (a phone held in front of the chest, as the default preset expects) or chest "
                  "(a camera strapped to the chest: no gaze, turning with the torso)")
      ->capture_default_str();
  AddFieldOption(*cmd, "--hfov", args->options.hfov_deg,
                 "Field of view across the picture's long side, degrees (a portrait render's vertical one)",
                 "sim options", "hfov_deg");
  AddFieldOption(*cmd, "--keyframe-interval", args->options.video.keyframe_interval_s,
                 "Seconds between keyframes in the MP4 (phones: about 1)",
                 "video options", "keyframe_interval_s");
  cmd->add_option("--trajectory", args->trajectory,
                  "Render along this TUM trajectory (T_world_cam, optical frame, z-up world) instead");
  AddFieldOption(*cmd, "--camera-height", args->options.walker.camera_height_m,
                 "Camera height above the floor, m (trajectory mode: below the first pose)",
                 "walk options", "camera_height_m");
  cmd->add_option("--preset", args->preset, PresetHelp("Motion preset that labels a supplied trajectory"))
      ->capture_default_str();
  cmd->add_flag("--overwrite", args->options.overwrite,
                "Replace the walk in an existing output folder (a folder holding other files is refused)");
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args, cmd] {
    if (!args->trajectory.empty()) {
      // The trajectory is the walk: its length, its motion and its camera.
      for (const char* unused : {"--duration", "--seed", "--style"})
        if (cmd->count(unused) > 0)
          throw CLI::ValidationError(std::string(unused) + " is not used with --trajectory: the trajectory is the walk");
    }
    std::tie(args->options.width, args->options.height) = ParseSize(args->size);
    args->options.walker.style = sim::CameraStyleFromString(args->style, "--style");
    args->options.motion_preset_path = pipeline::ResolvePresetPath(args->preset).string();
    args->options.motion_preset = pipeline::LoadPreset(args->preset);
    Progress progress = MakeProgress(args->output);
    sim::SimResult result =
        args->trajectory.empty()
            ? sim::SimulateWalk(args->options, args->out_dir, progress)
            : sim::SimulateAlongTrajectory(args->trajectory, args->options, args->out_dir, progress);
    nlohmann::json summary = {{"output", result.out_dir.string()},
                              {"frames", result.poses.size()},
                              {"render_s", result.render_s},
                              {"total_s", result.total_s}};
    char text[512];
    std::snprintf(text, sizeof(text), "wrote %s: %zu frames (%dx%d at %.0f fps) in %.1f s\n",
                  result.out_dir.c_str(), result.poses.size(), args->options.width, args->options.height,
                  args->options.fps, result.total_s);
    PrintResult(args->output, summary, text);
  });
}

}  // namespace egonav::cli
