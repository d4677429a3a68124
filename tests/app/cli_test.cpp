// The egonav executable as a user runs it: exit status, one-line errors that
// name the file, machine-readable --json output with the documented keys.
#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "core/util/atomic_file.h"
#include "tests/test_support.h"

namespace egonav {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

struct CliRun {
  int status = -1;
  std::string out;  // stdout and stderr
};

// merge_stderr false: `out` is stdout alone, and stderr goes to `stderr_file`.
CliRun Egonav(const std::string& args, bool merge_stderr = true, const std::string& stderr_file = "/dev/null") {
  std::string command = std::string(EGONAV_CLI) + " " + args + (merge_stderr ? " 2>&1" : " 2>" + stderr_file);
  CliRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) run.out.append(buf.data(), n);
  int raw = ::pclose(pipe);
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return run;
}

TEST(Cli, BadInputsExitNonZeroWithOneLineNamingTheFile) {
  TempDir dir;
  CliRun missing = Egonav("process " + (dir / "nope.mp4").string() + " -o " + (dir / "out").string() + " -q");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("egonav: error: video: " + (dir / "nope.mp4").string()), std::string::npos)
      << missing.out;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a failed run leaves no empty output folder behind";

  WriteFileAtomic(dir / "s.json", "{\"schema_version\": 99}");
  CliRun newer = Egonav("export " + (dir / "s.json").string() + " -o " + (dir / "e").string());
  EXPECT_EQ(newer.status, 1);
  EXPECT_NE(newer.out.find("s.json"), std::string::npos) << newer.out;
  EXPECT_NE(newer.out.find("newer"), std::string::npos) << newer.out;

  WriteFileAtomic(dir / "broken.json", "{\"schema_version\": 1,");
  CliRun broken = Egonav("export " + (dir / "broken.json").string() + " -o " + (dir / "e").string());
  EXPECT_EQ(broken.status, 1);
  EXPECT_NE(broken.out.find("broken.json"), std::string::npos) << broken.out;

  CliRun unknown_preset = Egonav("process x.mp4 -o " + (dir / "o").string() + " --preset nonesuch");
  EXPECT_EQ(unknown_preset.status, 1);
  EXPECT_NE(unknown_preset.out.find("nonesuch"), std::string::npos);

  CliRun bad_size = Egonav("sim walk -o " + (dir / "w").string() + " --size 640by360");
  EXPECT_NE(bad_size.status, 0);
  CliRun no_command = Egonav("");
  EXPECT_NE(no_command.status, 0);

  // FFmpeg's own lines ("moov atom not found") stay out of it: one line.
  WriteFileAtomic(dir / "text.mp4", "just some text, not a video");
  CliRun text = Egonav("process " + (dir / "text.mp4").string() + " -o " + (dir / "o2").string() + " -q");
  EXPECT_EQ(text.status, 1);
  EXPECT_EQ(text.out.rfind("egonav: error: video: " + (dir / "text.mp4").string(), 0), 0u) << text.out;
  EXPECT_EQ(std::count(text.out.begin(), text.out.end(), '\n'), 1) << text.out;
}

// Usage mistakes: exit status 2 and one line saying what to type instead.
TEST(Cli, UsageMistakesSayWhatIsWrong) {
  CliRun typo = Egonav("proces x.mp4 -o y");
  EXPECT_EQ(typo.status, 2);
  EXPECT_EQ(typo.out, "egonav: error: unknown command 'proces' (egonav has: process, batch, export, sim, eval, "
                      "features, match, episodes, proxy); see egonav --help\n");
  CliRun nested = Egonav("eval lables x");
  EXPECT_EQ(nested.status, 2);
  EXPECT_NE(nested.out.find("(egonav eval has: labels, relpose); see egonav eval --help"), std::string::npos)
      << nested.out;
  CliRun zero_frames = Egonav("process x.mp4 -o y --max-frames 0");
  EXPECT_EQ(zero_frames.status, 2);
  EXPECT_NE(zero_frames.out.find("--max-frames: must be >= 1 frames, got '0'"), std::string::npos) << zero_frames.out;
  EXPECT_NE(Egonav("process x.mp4 -o y --max-frames abc").out.find("--max-frames: must be a number >= 1 frames, got 'abc'"),
            std::string::npos);
  CliRun zero_cache = Egonav("proxy x.mp4 --cache-limit-gib 0");
  EXPECT_EQ(zero_cache.status, 2);
  EXPECT_NE(Egonav("proxy x.mp4 --cache-limit-gib inf").out.find("must be > 0 GiB, got 'inf'"), std::string::npos);
  EXPECT_NE(zero_cache.out.find("--cache-limit-gib: must be > 0 GiB"), std::string::npos) << zero_cache.out;
  CliRun both_cameras = Egonav("process x.mp4 -o y --calibration cam.json --hfov 90");
  EXPECT_EQ(both_cameras.status, 2) << "the calibration would win over --hfov in silence";
  EXPECT_NE(both_cameras.out.find("--calibration excludes --hfov"), std::string::npos) << both_cameras.out;
  CliRun no_source = Egonav("batch /nonexistent/videos -o y -q");
  EXPECT_EQ(no_source.out, "egonav: error: batch: /nonexistent/videos: does not exist\n");
  // A misspelt flag is named, with the nearest one there is (CLI11 had listed its value first:
  // "The following arguments were not expected: 320 --proces-width").
  CliRun misspelt = Egonav("process x.mp4 -o y --proces-width 320");
  EXPECT_EQ(misspelt.status, 2);
  EXPECT_EQ(misspelt.out, "egonav: error: --proces-width is not a flag of egonav process (did you mean "
                          "--process-width?); see egonav process --help\n");
  EXPECT_EQ(Egonav("eval labels x --ground-truht y").out,
            "egonav: error: --ground-truht is not a flag of egonav eval labels (did you mean --ground-truth?); see "
            "egonav eval labels --help\n");
  EXPECT_EQ(Egonav("process x.mp4 -o y --zzzzzz").out,
            "egonav: error: --zzzzzz is not a flag of egonav process; see egonav process --help\n");
  EXPECT_EQ(Egonav("export x -o ''").out, "egonav: error: --output: must not be empty (see --help)\n");
  EXPECT_EQ(Egonav("process x.mp4 -x y").out,
            "egonav: error: -x is not a flag of egonav process; see egonav process --help\n");
  EXPECT_EQ(Egonav("sim walk -o y --seed -1").out.find("is not a flag"), std::string::npos)
      << "a negative value is not a flag";
  CliRun version = Egonav("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("egonav 0.", 0), 0u) << version.out;
}

// Core checks option values and names the field it holds them in; what the
// user typed was a flag, so that is what the error names, with the value.
TEST(Cli, BadFlagValuesNameTheFlagTyped) {
  TempDir dir;
  const std::string out = " -o " + (dir / "o").string() + " -q";
  EXPECT_EQ(Egonav("process x.mp4" + out + " --frame-stride -1").out,
            "egonav: error: --frame-stride -1: must be >= 0 (1 measures every frame, 0 = auto from the frame rate)\n");
  EXPECT_EQ(Egonav("process x.mp4" + out + " --ratio 2").out, "egonav: error: --ratio 2: must be in (0, 1]\n");
  EXPECT_EQ(Egonav("sim walk" + out + " --size 15x16").out,
            "egonav: error: --size 15x16: must be an even number of pixels in [16, 8192], not 15\n");
  EXPECT_EQ(Egonav("sim walk" + out + " --size 640x36O").out,
            "egonav: error: --size: expected WIDTHxHEIGHT, e.g. 1920x1080, got '640x36O' (see --help)\n")
      << "the letter O had been dropped: 640x36";
  EXPECT_EQ(Egonav("sim walk" + out + " --size 16x15").out,
            "egonav: error: --size 16x15: must be an even number of pixels in [16, 8192], not 15\n");
  EXPECT_EQ(Egonav("process x.mp4" + out + " --features foo").out,
            "egonav: error: --features foo: unknown feature extractor 'foo' (known: orb, sift, superpoint)\n");
  EXPECT_EQ(Egonav("process x.mp4" + out + " --matcher foo").out,
            "egonav: error: --matcher foo: unknown matcher 'foo' (known: mnn, lightglue)\n");
  CliRun lightglue_on_orb = Egonav("process x.mp4" + out + " --matcher lightglue");
  EXPECT_EQ(lightglue_on_orb.out, "egonav: error: --matcher lightglue: lightglue matches SuperPoint features only, "
                                  "and the extractor is 'orb' (use superpoint)\n")
      << "with or without libtorch: the pairing is wrong either way";
  EXPECT_EQ(lightglue_on_orb.status, 2);
  EXPECT_EQ(Egonav("process x.mp4" + out + " --features ORB --matcher lightglue").out,
            "egonav: error: --features ORB: unknown feature extractor 'ORB' (known: orb, sift, superpoint)\n")
      << "the unknown name is the mistake to name";
  EXPECT_EQ(Egonav("export x" + out + " --rate 0").out,
            "egonav: error: --rate 0: 0 (every frame) is for the folder format: HDF5 episodes are at one fixed rate, "
            "the robot's (default 30 Hz)\n");
  EXPECT_EQ(Egonav("export x" + out + " --rate -1").out,
            "egonav: error: --rate -1: must be a finite number >= 0 Hz (0: every frame, folder format only)\n");
  CliRun huge_rate = Egonav("export x" + out + " --rate 1e9");
  EXPECT_EQ(huge_rate.out,
            "egonav: error: --rate 1e9: must be at most 1000 Hz (the robot's control rate, typically 30; 0: every "
            "frame)\n")
      << "it had run out of memory planning the samples (an internal error, exit 70)";
  EXPECT_EQ(huge_rate.status, 2);
  CliRun zero_jobs = Egonav("batch x" + out + " -j 0");
  EXPECT_EQ(zero_jobs.out, "egonav: error: --jobs 0: must be in [1, 64]\n");
  EXPECT_EQ(zero_jobs.status, 2) << "core checked the value, but the mistake is the flag's: a usage error, "
                                    "as when the parser checks it (--jobs abc)";
  CliRun bad_shard = Egonav("batch x" + out + " --shard 3/2");
  EXPECT_EQ(bad_shard.out, "egonav: error: batch: --shard: expected i/N with 0 <= i < N, got '3/2'\n");
  EXPECT_EQ(bad_shard.status, 2);
  EXPECT_EQ(Egonav("process x.mp4" + out + " --ransac-threshold inf").out,
            "egonav: error: --ransac-threshold inf: must be a finite number > 0 pixels\n");
  EXPECT_EQ(Egonav("export x" + out + " --rate 1e999").out,
            "egonav: error: --rate 1e999: must be a finite number >= 0 Hz (0: every frame, folder format only)\n");
  // A value that is not a number at all: the parser's error, worded the same way (exit 2, a usage error).
  CliRun not_a_number = Egonav("batch x" + out + " --jobs abc");
  EXPECT_EQ(not_a_number.status, 2);
  EXPECT_EQ(not_a_number.out, "egonav: error: --jobs abc: must be a whole number (see --help)\n");
  EXPECT_EQ(Egonav("process x.mp4" + out + " --ratio x").out, "egonav: error: --ratio x: must be a number (see --help)\n");
  // Flags that would be ignored are refused: the run would not be the one asked for.
  EXPECT_EQ(Egonav("sim walk" + out + " --seed -1").out,
            "egonav: error: --seed: must be a whole number >= 0, got '-1' (see --help)\n");
  EXPECT_EQ(Egonav("sim walk" + out + " --trajectory t.tum --duration 5").out,
            "egonav: error: --duration is not used with --trajectory: the trajectory is the walk (see --help)\n");
  EXPECT_EQ(Egonav("sim walk" + out + " --duration 0.01").out,
            "egonav: error: --duration 0.01: must last at least two frames (0.0333 s at 60 fps)\n");
  WriteFileAtomic(dir / "walk.mp4", "not a video");
  EXPECT_EQ(Egonav("process " + (dir / "walk.mp4").string() + out + " --folder-fps 25").out,
            "egonav: error: --folder-fps is for numbered image folders; " + (dir / "walk.mp4").string() +
                " is a file, a video with its own frame rate (see --help)\n");
  EXPECT_EQ(Egonav("process x.mp4" + out + " --features sift --superpoint-weights sp.pth").out,
            "egonav: error: --superpoint-weights sp.pth: is given but the extractor is 'sift' (only superpoint "
            "reads them)\n");
  EXPECT_EQ(Egonav("eval relpose pairs.txt --images-root x --features sift --superpoint-weights sp.pth").out,
            "egonav: error: --superpoint-weights sp.pth: is given but the extractor is 'sift' (only superpoint "
            "reads them)\n")
      << "every command that builds features checks it";
  fs::create_directories(dir / "one_video");
  WriteFileAtomic(dir / "one_video" / "walk.mp4", "not a video");
  EXPECT_EQ(Egonav("batch " + (dir / "one_video").string() + out + " --folder-fps 25").out,
            "egonav: error: --folder-fps is for numbered image folders; none of the 1 input is a folder (see --help)\n");
  // A bad value in a preset file is that file's field, not a flag's.
  WriteFileAtomic(dir / "preset.json", "{\"base\": \"default\", \"kalman_q\": -1}");
  CliRun bad_preset = Egonav("process x.mp4" + out + " --preset " + (dir / "preset.json").string());
  EXPECT_EQ(bad_preset.out,
            "egonav: error: motion options: " + (dir / "preset.json").string() + ": field 'kalman_q' must be > 0\n");
  EXPECT_EQ(bad_preset.status, 1) << "bad input (a file), not a usage mistake";
  // A batch with a bad flag fails once, before any video, and makes nothing.
  fs::create_directories(dir / "videos");
  WriteFileAtomic(dir / "videos" / "a.mp4", "not a video");
  CliRun batch = Egonav("batch " + (dir / "videos").string() + " -o " + (dir / "b").string() + " -q --ratio 3");
  EXPECT_EQ(batch.status, 2);
  EXPECT_EQ(batch.out, "egonav: error: --ratio 3: must be in (0, 1]\n");
  EXPECT_FALSE(fs::exists(dir / "b"));
}

TEST(Cli, SimProcessEvalJsonHasTheDocumentedKeys) {
  TempDir dir;
  std::string walk = (dir / "walk").string(), session = (dir / "session").string();
  ASSERT_EQ(Egonav("sim walk -o " + walk + " --duration 4 --fps 30 --size 320x180 --seed 2 -q").status, 0);
  for (const char* name : {"video.mp4", "groundtruth.tum", "actions.csv"}) EXPECT_TRUE(fs::exists(dir / "walk" / name));
  ASSERT_EQ(Egonav("process " + walk + "/video.mp4 -o " + session + " -q --process-width 320").status, 0);
  CliRun again = Egonav("process " + walk + "/video.mp4 -o " + session + " -q --process-width 320");
  EXPECT_EQ(again.status, 1) << "a finished output must not be overwritten silently";
  EXPECT_TRUE(fs::exists(dir / "session" / "session.vo_features.bin")) << "the studio's overlays read it";
  // An edited copy of a bundled preset keeps the name inside it; the summary
  // says which file was read.
  const std::string preset_copy = (dir / "my_default.json").string();
  fs::copy_file(testing::SourceDir() / "assets" / "presets" / "default.json", preset_copy);
  CliRun bare = Egonav("process " + walk + "/video.mp4 -o " + (dir / "bare").string() +
                       " -q --process-width 320 --no-feature-log --preset " + preset_copy, false);
  ASSERT_EQ(bare.status, 0) << bare.out;
  EXPECT_NE(bare.out.find("preset 'default'\n  preset read from " + preset_copy + "\n"), std::string::npos)
      << bare.out;
  EXPECT_FALSE(fs::exists(dir / "bare" / "session.vo_features.bin"));

  CliRun eval = Egonav("eval labels " + session + " --ground-truth " + walk + " --json", false);
  ASSERT_EQ(eval.status, 0) << eval.out;
  nlohmann::json j = nlohmann::json::parse(eval.out);
  EXPECT_GE(j["accuracy"].get<double>(), 0.0);
  EXPECT_LE(j["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(j["confusion"].size(), 9u);
  EXPECT_TRUE(j.contains("segment_f1"));
  EXPECT_TRUE(j.contains("turn_onset_latency_frames"));
  int64_t total = 0;
  for (const auto& row : j["confusion"]) for (const auto& c : row) total += c.get<int64_t>();
  EXPECT_EQ(total, 120);

  // The confusion table's columns line up under their heads, the longest
  // name ("backward_straight") included.
  {
    const CliRun table = Egonav("eval labels " + session + " --ground-truth " + walk, false);
    std::istringstream lines(table.out);
    std::vector<size_t> widths;
    for (std::string line; std::getline(lines, line);)
      if (line.find("FL    F-") != std::string::npos || line.rfind("  forward_", 0) == 0 ||
          line.rfind("  stop_", 0) == 0 || line.rfind("  backward_", 0) == 0)
        widths.push_back(line.size());
    ASSERT_EQ(widths.size(), 10u) << table.out;
    EXPECT_EQ(std::count(widths.begin(), widths.end(), widths[0]), 10) << table.out;
  }
  // Warnings go to stderr, so that a summary piped to a file does not hide them.
  {
    std::ifstream in(dir / "walk" / "actions.csv");
    std::ofstream half(dir / "half.csv");
    std::string line;
    for (int row = 0; row <= 60 && std::getline(in, line); ++row) half << line << "\n";
  }
  const fs::path err = dir / "stderr.txt";
  CliRun warned = Egonav("eval labels " + session + " --ground-truth " + (dir / "half.csv").string(), false, err);
  ASSERT_EQ(warned.status, 0) << warned.out;
  EXPECT_EQ(warned.out.find("warning"), std::string::npos) << warned.out;
  EXPECT_EQ(ReadFileBytes(err, "stderr").rfind("egonav: warning: 60 of the session's 120 frames have no ground truth", 0), 0u)
      << ReadFileBytes(err, "stderr");

  // An HDF5 file is named by its episode's place; the line says which episode it holds.
  const std::string episodes = (dir / "episodes").string();
  CliRun exported = Egonav("export " + session + " -o " + episodes + " --format hdf5,folder -q --instruction Go.", false);
  ASSERT_EQ(exported.status, 0) << exported.out;
  EXPECT_EQ(exported.out, "wrote " + episodes + "/hdf5/episode_0.hdf5 (ep000)\nwrote " + episodes + "/folder/ep000\n");
  // --json says it too; --hdf5-gzip without the hdf5 format would be ignored: refused.
  CliRun json = Egonav("export " + session + " -o " + episodes + " --format hdf5 -q --overwrite --json --hdf5-gzip 0 "
                       "--instruction Go.", false);
  ASSERT_EQ(json.status, 0) << json.out;
  EXPECT_EQ(nlohmann::json::parse(json.out)["hdf5_episodes"],
            (nlohmann::json{{episodes + "/hdf5/episode_0.hdf5", "ep000"}}));
  EXPECT_EQ(Egonav("export " + session + " -o " + episodes + " --format folder --hdf5-gzip 3").out,
            "egonav: error: --hdf5-gzip is not used without the hdf5 format (--format folder) (see --help)\n");
  EXPECT_EQ(Egonav("export " + session + " -o " + episodes + " --format tum --video /nonexistent.mp4").out,
            "egonav: error: --video is not used without the hdf5 or folder format (--format tum) (see --help)\n");
  // --rate 0 writes every frame (the folder format).
  ASSERT_EQ(Egonav("export " + session + " -o " + (dir / "every").string() + " --format folder --rate 0 -q --instruction Go.").status, 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "every" / "folder" / "ep000" / "frames"), fs::directory_iterator()), 120);
  // An episode id that is not there was mistyped: a usage error, before anything is written.
  CliRun no_episode = Egonav("export " + session + " -o " + (dir / "none").string() + " --episodes ep000,ep07 -q");
  EXPECT_EQ(no_episode.status, 2);
  EXPECT_EQ(no_episode.out, "egonav: error: --episodes: ep07: no such episode in the session (it has ep000) (see --help)\n");
  EXPECT_FALSE(fs::exists(dir / "none"));
  CliRun no_ids = Egonav("export " + session + " -o " + (dir / "none").string() + " --episodes ' , ' -q");
  EXPECT_EQ(no_ids.status, 2);
  EXPECT_EQ(no_ids.out, "egonav: error: --episodes: no episode id given (leave the flag out to export all) (see --help)\n");
  // A session without episodes is named by its own file, not by its video.
  {
    nlohmann::json bare_session = nlohmann::json::parse(ReadFileBytes(dir / "session" / "session.json", "session"));
    bare_session["episodes"] = nlohmann::json::array();
    WriteFileAtomic(dir / "no_episodes.json", bare_session.dump());
  }
  CliRun empty = Egonav("export " + (dir / "no_episodes.json").string() + " -o " + (dir / "none").string() + " -q");
  EXPECT_EQ(empty.status, 1);
  EXPECT_EQ(empty.out.rfind("egonav: error: export: " + (dir / "no_episodes.json").string() +
                                ": the session has no episodes to export", 0), 0u) << empty.out;
  EXPECT_FALSE(fs::exists(dir / "none"));

  // `egonav episodes` reads them as co-training will; a file that is no
  // episode is named, the others still listed, and the status is 1.
  CliRun listed = Egonav("episodes " + episodes + "/hdf5 --json", false);
  ASSERT_EQ(listed.status, 0) << listed.out;
  const nlohmann::json list = nlohmann::json::parse(listed.out)["episodes"];
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["egonav_episode_id"], "ep000");
  EXPECT_GT(list[0]["samples"].get<int>(), 0);
  EXPECT_EQ(list[0]["qpos_dim"], 14);
  EXPECT_EQ(list[0]["image_gzip_level"], 0) << "exported with --hdf5-gzip 0 above";
  EXPECT_EQ(list[0]["image_shape"], nlohmann::json::array({480, 640, 3}));
  EXPECT_EQ(list[0]["instruction"], "Go.");
  // The export's own folder is pointed to its hdf5/.
  CliRun root = Egonav("episodes " + episodes);
  EXPECT_EQ(root.status, 1);
  EXPECT_NE(root.out.find("folder holds no .hdf5 files (an export folder? its episodes are in " + episodes + "/hdf5)"),
            std::string::npos)
      << root.out;
  // Beside a robot's episode whose arms rest elsewhere, egonav's (arms at
  // the default pose) is flagged, with the flag that fixes it; exported with
  // --arm-rest-from that file, it is not.
  const std::string robot = (dir / "robot.hdf5").string();
  ASSERT_EQ(std::system(("/usr/bin/python3 -I -c 'import h5py, numpy as np\n"
                         "with h5py.File(\"" + robot + "\", \"w\") as f:\n"
                         "  f.attrs[\"sim\"] = False\n"
                         "  f[\"/observations/images/cam_high\"] = np.zeros((2, 480, 640, 3), np.uint8)\n"
                         "  f[\"/observations/qpos\"] = np.full((2, 14), 0.3)\n"
                         "  f[\"/action\"] = np.full((2, 14), 0.3)\n"
                         "  f[\"/base_action\"] = np.zeros((2, 2))\n'")
                            .c_str()),
            0);
  CliRun apart = Egonav("episodes " + robot + " " + episodes + "/hdf5 --json", false);
  const nlohmann::json apart_list = nlohmann::json::parse(apart.out)["episodes"];
  ASSERT_EQ(apart_list.size(), 2u);
  EXPECT_NE(apart_list[1]["warnings"].dump().find("arm rest pose 0.30 rad off robot.hdf5's in qpos[0] (the robot's: "
                                                  "export with --arm-rest-from that file"),
            std::string::npos)
      << apart_list[1]["warnings"].dump();
  // A robot file whose qvel is short would fail a loader at a random step: unusable, said now.
  const std::string short_qvel = (dir / "short_qvel.hdf5").string();
  ASSERT_EQ(std::system(("cp " + robot + " " + short_qvel + " && /usr/bin/python3 -I -c 'import h5py, numpy as np\n"
                         "with h5py.File(\"" + short_qvel + "\", \"a\") as f:\n"
                         "  f[\"/observations/qvel\"] = np.zeros((1, 14))\n'")
                            .c_str()),
            0);
  CliRun short_run = Egonav("episodes " + short_qvel);
  EXPECT_EQ(short_run.status, 1);
  EXPECT_NE(short_run.out.find("dataset '/observations/qvel' has 1 rows, '/base_action' 2"), std::string::npos)
      << short_run.out;
  ASSERT_EQ(Egonav("export " + session + " -o " + (dir / "rested").string() + " --format hdf5 -q --instruction Go. "
                   "--arm-rest-from " + robot).status,
            0);
  const nlohmann::json rested = nlohmann::json::parse(
      Egonav("episodes " + robot + " " + (dir / "rested" / "hdf5").string() + " --json", false).out)["episodes"];
  ASSERT_EQ(rested.size(), 2u);
  EXPECT_EQ(rested[1]["warnings"].dump().find("arm rest pose"), std::string::npos) << rested[1]["warnings"].dump();
  // Every image is decoded: a compressed robot file whose middle JPEG is
  // damaged is unusable (loaders read a random step; the first and the last
  // image alone had been read, and it passed).
  const std::string jpeg = (dir / "frame.jpg").string(), damaged = (dir / "damaged.hdf5").string();
  ASSERT_EQ(std::system(("ffmpeg -v error -y -f lavfi -i color=red:s=64x48 -frames:v 1 " + jpeg +
                         " && /usr/bin/python3 -I -c 'import h5py, numpy as np\n"
                         "jpeg = np.frombuffer(open(\"" + jpeg + "\", \"rb\").read(), np.uint8)\n"
                         "rows = np.zeros((3, jpeg.size + 16), np.uint8)\n"
                         "rows[0, :jpeg.size] = jpeg; rows[2, :jpeg.size] = jpeg; rows[1, :] = 7\n"
                         "with h5py.File(\"" + damaged + "\", \"w\") as f:\n"
                         "  f.attrs[\"sim\"] = False; f.attrs[\"compress\"] = True\n"
                         "  f[\"/observations/images/cam_high\"] = rows\n"
                         "  f[\"/observations/qpos\"] = np.zeros((3, 14)); f[\"/action\"] = np.zeros((3, 14))\n"
                         "  f[\"/base_action\"] = np.zeros((3, 2))\n'")
                            .c_str()),
            0);
  CliRun damaged_run = Egonav("episodes " + damaged);
  EXPECT_EQ(damaged_run.status, 1);
  EXPECT_NE(damaged_run.out.find(damaged + ": cannot be used: "), std::string::npos) << damaged_run.out;
  EXPECT_NE(damaged_run.out.find("image 1"), std::string::npos) << damaged_run.out;
  // Episodes exported at another rate beside these are flagged.
  ASSERT_EQ(Egonav("export " + session + " -o " + (dir / "slow").string() + " --format hdf5 -q --instruction Go. "
                   "--rate 15").status,
            0);
  const nlohmann::json rates = nlohmann::json::parse(
      Egonav("episodes " + robot + " " + episodes + "/hdf5 " + (dir / "slow" / "hdf5").string() + " --json", false)
          .out)["episodes"];
  ASSERT_EQ(rates.size(), 3u);
  EXPECT_NE(rates[2]["warnings"].dump().find("sampled at 15 Hz (episode_0.hdf5: 30 Hz): one step spans another time"),
            std::string::npos)
      << "against the first egonav file, the robot's listed first: " << rates[2]["warnings"].dump();
  WriteFileAtomic(dir / "broken.hdf5", "not an episode");
  CliRun mixed = Egonav("episodes " + episodes + "/hdf5/episode_0.hdf5 " + (dir / "broken.hdf5").string());
  EXPECT_EQ(mixed.status, 1);
  EXPECT_NE(mixed.out.find(episodes + "/hdf5/episode_0.hdf5: 1"), std::string::npos) << mixed.out;
  EXPECT_NE(mixed.out.find((dir / "broken.hdf5").string() + ": cannot be used: aloha episode: " +
                           (dir / "broken.hdf5").string() + ": not an HDF5 file"),
            std::string::npos)
      << mixed.out;
  EXPECT_NE(mixed.out.find("egonav: error: episodes: 1 of 2 files cannot be used"), std::string::npos) << mixed.out;
}

TEST(Cli, RelposeJsonOnRealPairs) {
  EGONAV_REQUIRE_SHARED_DATA(tum, "tum_fr3_office");
  TempDir dir;
  // The first four pairs keep the test quick.
  std::string pairs;
  {
    std::string all = ReadFileBytes(tum / "pairs_with_gt.txt", "pairs");
    size_t pos = 0;
    for (int i = 0; i < 4; ++i) pos = all.find('\n', pos) + 1;
    pairs = all.substr(0, pos);
  }
  WriteFileAtomic(dir / "pairs.txt", pairs);
  CliRun run = Egonav("eval relpose " + (dir / "pairs.txt").string() + " --images-root " + tum.string() + " --json -q",
                   false);
  ASSERT_EQ(run.status, 0) << run.out;
  nlohmann::json j = nlohmann::json::parse(run.out);
  for (const char* key : {"auc5", "auc10", "auc20", "median_rot_err_deg", "median_t_err_deg", "sign_flips", "failures"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["failures"].get<int>(), 0);
  EXPECT_LT(j["median_rot_err_deg"].get<double>(), 2.0);
}

TEST(Cli, ProxyMakesMissingScrubProxiesOnce) {
  TempDir dir;
  const std::string walk = (dir / "walk").string(), folder = (dir / "proxies").string();
  ASSERT_EQ(Egonav("sim walk -o " + walk + " --duration 1 --fps 30 --size 320x180 --seed 3 -q").status, 0);
  const std::string args = "proxy " + walk + "/video.mp4 --folder " + folder + " --width 160 -q --json";
  CliRun first = Egonav(args, false);
  ASSERT_EQ(first.status, 0) << first.out;
  const auto made = nlohmann::json::parse(first.out).at("proxies").at(0);
  EXPECT_TRUE(made.at("made").get<bool>());
  EXPECT_EQ(made.at("frames").get<int>(), 30);
  EXPECT_TRUE(fs::exists(made.at("proxy").get<std::string>()));
  const auto found = nlohmann::json::parse(Egonav(args, false).out).at("proxies").at(0);
  EXPECT_FALSE(found.at("made").get<bool>());
  EXPECT_EQ(found.at("proxy"), made.at("proxy"));
  CliRun missing = Egonav("proxy " + (dir / "nope.mp4").string() + " --folder " + folder);
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("nope.mp4"), std::string::npos) << missing.out;
}

}  // namespace
}  // namespace egonav
