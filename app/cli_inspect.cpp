// egonav features IMAGE -o OUT; egonav match IMAGE0 IMAGE1 -o OUT (NumPy arrays);
// egonav episodes FILE_OR_FOLDER... (what ALOHA episode files hold).
#include "app/cli_commands.h"
#include "core/pipeline/episode_check.h"
#include "core/pipeline/inspect.h"

namespace egonav::cli {

void AddInspectCommands(CLI::App& app) {
  struct Args {
    std::string image0, image1, out_dir;
    bool overwrite = false;
    pipeline::ProcessOptions options;
    OutputFlags output;
  };
  auto features_args = std::make_shared<Args>();
  CLI::App* features = app.add_subcommand("features", "Keypoints, scores, descriptors of one image as .npy");
  features->add_option("IMAGE", features_args->image0, "Image file")->required();
  features->add_option("-o,--output", features_args->out_dir, "Output folder")->required()->check(NonEmptyPath());
  features->add_flag("--overwrite", features_args->overwrite, "Replace the arrays of an earlier run");
  AddExtractorFlags(*features, features_args->options);
  AddOutputFlags(*features, features_args->output);
  features->callback([features_args] {
    nlohmann::json j = pipeline::WriteFeatures(features_args->options, features_args->image0, features_args->out_dir,
                                               features_args->overwrite);
    PrintResult(features_args->output, j,
                std::to_string(j["keypoints"].get<size_t>()) + " keypoints -> " + features_args->out_dir + "\n");
  });

  auto match_args = std::make_shared<Args>();
  CLI::App* match = app.add_subcommand("match", "Matches, scores and the log-assignment matrix of a pair as .npy");
  match->add_option("IMAGE0", match_args->image0, "First image")->required();
  match->add_option("IMAGE1", match_args->image1, "Second image")->required();
  match->add_option("-o,--output", match_args->out_dir, "Output folder")->required()->check(NonEmptyPath());
  match->add_flag("--overwrite", match_args->overwrite, "Replace the arrays of an earlier run");
  AddFeatureFlags(*match, match_args->options);
  AddOutputFlags(*match, match_args->output);
  match->callback([match_args] {
    nlohmann::json j =
        pipeline::WriteMatches(match_args->options, match_args->image0, match_args->image1, match_args->out_dir,
                               match_args->overwrite);
    PrintResult(match_args->output, j,
                std::to_string(j["matches"].get<size_t>()) + " matches -> " + match_args->out_dir + "\n");
  });

  struct EpisodesArgs {
    std::vector<std::string> inputs;
    std::string camera = "cam_high";
    OutputFlags output;
  };
  auto episodes_args = std::make_shared<EpisodesArgs>();
  CLI::App* episodes = app.add_subcommand(
      "episodes", "What Mobile-ALOHA HDF5 episodes hold (robot-collected or exported), before co-training on them");
  episodes->add_option("PATH", episodes_args->inputs, "Episode files, or folders of them")->required();
  episodes->add_option("--camera", episodes_args->camera, "Camera the policy reads (under /observations/images)")
      ->capture_default_str();
  AddOutputFlags(*episodes, episodes_args->output);
  episodes->callback([episodes_args] {
    std::vector<std::filesystem::path> inputs(episodes_args->inputs.begin(), episodes_args->inputs.end());
    const auto checks = pipeline::CheckAlohaEpisodes(pipeline::AlohaEpisodeFiles(inputs), episodes_args->camera,
                                                     MakeProgress(episodes_args->output));
    nlohmann::json list = nlohmann::json::array();
    std::string text;
    size_t unusable = 0;
    for (const auto& check : checks) {
      list.push_back(pipeline::ToJson(check));
      text += pipeline::ToText(check) + "\n";
      unusable += !check.episode;
    }
    PrintResult(episodes_args->output, {{"episodes", list}, {"unusable", unusable}}, text);
    if (unusable > 0)
      throw Error("episodes", "", std::to_string(unusable) + " of " + std::to_string(checks.size()) +
                                      " files cannot be used (see above)");
  });
}

}  // namespace egonav::cli
