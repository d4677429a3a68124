// egonav proxy VIDEO... [--folder DIR]: makes the studio's scrub proxies ahead
// of a curation session (core/video/scrub_proxy.h), so that the first opening
// of a video already seeks instantly. Proxies that exist are left alone, and
// videos no wider than a proxy are skipped (the studio makes none for them).
#include <filesystem>

#include "app/cli_commands.h"
#include "core/util/atomic_file.h"
#include "core/video/frame_source.h"
#include "core/video/scrub_proxy.h"

namespace egonav::cli {

void AddProxyCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> videos;
    std::string folder = video::DefaultScrubProxyFolder().string();
    video::ScrubProxyOptions options;  // the studio's defaults
    double cache_limit_gib = 20;       // the studio's
    OutputFlags output;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("proxy", "Make the studio's scrub proxies (small copies for instant seeks)");
  cmd->add_option("VIDEO", args->videos, "Video files")->required();
  cmd->add_option("--folder", args->folder, "Proxy folder (the studio's: $EGONAV_PROXY_DIR or ~/.cache/egonav/proxies)")
      ->capture_default_str();
  AddFieldOption(*cmd, "--width", args->options.width_px,
                 "Proxy width, pixels (the studio reads 640)",
                 "scrub proxy options", "width_px");
  cmd->add_option("--cache-limit-gib", args->cache_limit_gib,
                  "Before making a proxy, remove those used longest ago until the folder holds at most this "
                  "many GiB")
      ->capture_default_str()
      ->check(GreaterThan(0, "GiB"));
  AddOutputFlags(*cmd, args->output);
  cmd->callback([args] {
    // An unwritable folder fails now, not after the first video is probed.
    EnsureWritableDirectory(args->folder, "proxy folder");
    const Progress progress = MakeProgress(args->output);
    nlohmann::json proxies = nlohmann::json::array();
    std::string text;
    for (const std::string& video : args->videos) {
      const std::filesystem::path path = video::ScrubProxyPath(video, args->folder, args->options);
      nlohmann::json entry = {{"video", video}, {"proxy", path.string()}, {"made", false}, {"frames", -1}};
      if (std::filesystem::exists(path)) {
        video::TouchScrubProxy(path);
        entry["found"] = true;
        text += "found " + path.string() + "\n";
      } else if (video::OpenFrameSource(video)->Info().width <= args->options.width_px) {
        entry["proxy"] = nullptr;
        entry["skipped"] = "not wider than a proxy: the studio seeks in it directly";
        text += "skipped " + video + " (" + entry["skipped"].get<std::string>() + ")\n";
      } else {
        video::PruneScrubProxyFolder(args->folder, static_cast<uintmax_t>(args->cache_limit_gib * (1ull << 30)), path);
        const int64_t frames = video::BuildScrubProxy(video, path, args->options, progress);
        entry["made"] = true;
        entry["frames"] = frames;
        text += "made " + path.string() + " (" + std::to_string(frames) + " frames)\n";
      }
      proxies.push_back(std::move(entry));
    }
    PrintResult(args->output, {{"proxies", proxies}}, text);
  });
}

}  // namespace egonav::cli
