// egonav export SESSION -o OUT --format hdf5,folder,tum
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "app/cli_commands.h"
#include "core/dataset/export_common.h"
#include "core/pipeline/export.h"
#include "core/util/text.h"

namespace egonav::cli {
namespace {
// An id that is not in the session was a mistake in what was typed: a usage
// error naming --episodes (exit 2), not the bad input of a broken file.
void CheckEpisodeIdsTyped(const dataset::Session& session, const std::vector<std::string>& ids) {
  try {
    dataset::SelectEpisodes(session, ids, "export");
  } catch (const Error& e) {
    if (std::find(ids.begin(), ids.end(), e.where()) == ids.end()) throw;
    throw CLI::ValidationError("--episodes", e.where() + ": " + e.problem());
  }
}
}  // namespace

void AddExportCommand(CLI::App& app) {
  struct Args {
    std::string session, out_dir, formats = "all", episodes, instruction, arm_rest_from;
    pipeline::ExportOptions options;
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export", "Session -> episodes (Mobile-ALOHA HDF5, folder, TUM)");
  cmd->add_option("SESSION", args->session, "Process output folder or session JSON")->required();
  cmd->add_option("-o,--output", args->out_dir, "Output folder (hdf5/, folder/, tum/ inside)")
      ->required()
      ->check(NonEmptyPath());
  cmd->add_option("--format", args->formats, "Comma-separated: hdf5, folder, tum, all")->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Comma-separated episode ids (default: all)");
  AddFieldOption(*cmd, "--rate", args->options.rate_hz, "Resampling rate of image exports, Hz (0: every frame, folder format only)", "export options", "rate_hz");
  AddFieldOption(*cmd, "--hdf5-gzip", args->options.aloha.image_gzip_level,
                 "gzip level of HDF5 images, 0 (none, fastest to write) to 9", "aloha export options",
                 "image_gzip_level");
  AddFieldOption(*cmd, "--hdf5-camera", args->options.aloha.camera_name,
                 "HDF5 image dataset name under /observations/images (the robot's camera the policy reads)",
                 "aloha export options", "camera_name");
  cmd->add_option("--arm-rest-from", args->arm_rest_from,
                  "Robot episode (HDF5) whose first /observations/qpos the arms hold in /action and qpos (default: "
                  "all zeros), so that mixed episodes share the robot's statistics");
  cmd->add_option("--video", args->options.video_override, "Source video, if it moved since processing");
  cmd->add_flag("--same-recording", args->options.same_recording,
                "The video's bytes differ from the file processed, but it is the same recording, remuxed or "
                "re-encoded: its size, rotation and length are checked, and its picture on up to 8 frames where the "
                "session kept thumbnails of them (sessions of schema 5 and later)");
  cmd->add_option("--instruction", args->instruction, "Language prompt for episodes that have none");
  cmd->add_flag("--overwrite", args->options.overwrite, "Replace earlier exports");
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args, cmd] {
    args->options.formats = pipeline::ParseFormats(args->formats);
    for (const char* hdf5_only : {"--hdf5-gzip", "--hdf5-camera", "--arm-rest-from"})
      if (cmd->count(hdf5_only) > 0 && !args->options.formats.count("hdf5"))
        throw CLI::ValidationError(std::string(hdf5_only) + " is not used without the hdf5 format (--format " +
                                   args->formats + ")");
    // TUM files hold poses: the video is read only for images.
    for (const char* image_only : {"--video", "--same-recording"})
      if (cmd->count(image_only) > 0 && !args->options.formats.count("hdf5") && !args->options.formats.count("folder"))
        throw CLI::ValidationError(std::string(image_only) + " is not used without the hdf5 or folder format (--format " +
                                   args->formats + ")");
    if (!args->arm_rest_from.empty())
      args->options.aloha.arm_rest_qpos = dataset::AlohaArmPose(args->arm_rest_from);
    std::stringstream ids(args->episodes);
    for (std::string id; std::getline(ids, id, ',');)
      if (!Trimmed(id).empty()) args->options.episode_ids.push_back(Trimmed(id));  // "ep000, ep001"
    // "--episodes ''" (an empty shell variable) would have exported every episode.
    if (cmd->count("--episodes") > 0 && args->options.episode_ids.empty())
      throw CLI::ValidationError("--episodes", "no episode id given (leave the flag out to export all)");
    args->options.Check();  // what was typed first, before any file is read
    dataset::Session session = pipeline::LoadSessionFrom(args->session);
    // Named by the session file typed (the core's error can name only the video).
    if (session.episodes.empty())
      throw Error("export", args->session,
                  "the session has no episodes to export (the studio's Episodes tab makes them: 'whole video' or "
                  "'new from selection')");
    CheckEpisodeIdsTyped(session, args->options.episode_ids);
    for (dataset::Episode& episode : session.episodes)
      if (Trimmed(episode.instruction).empty()) episode.instruction = args->instruction;  // "   " is none
    const std::vector<std::string> warnings = pipeline::ExportWarnings(session, args->options, args->out_dir);
    // Said before the minutes of writing, when a wrong --rate can still be stopped (Ctrl+C).
    for (const std::string& warning : warnings) std::fprintf(stderr, "egonav: warning: %s\n", warning.c_str());
    auto written = pipeline::ExportSession(session, args->out_dir, args->options, MakeProgress(args->output));
    nlohmann::json files = nlohmann::json::array(), hdf5_episodes = nlohmann::json::object();
    std::string text;
    for (const auto& path : written) {
      files.push_back(path.string());
      const std::string held = pipeline::EpisodeOfHdf5File(session, path);
      if (!held.empty()) hdf5_episodes[path.string()] = held;
      text += "wrote " + path.string() + (held.empty() ? "" : " (" + held + ")") + "\n";
    }
    // Which episode each HDF5 file holds: they are numbered by position.
    PrintResult(args->output, {{"written", files}, {"hdf5_episodes", hdf5_episodes}, {"warnings", warnings}}, text);
  });
}

}  // namespace egonav::cli
