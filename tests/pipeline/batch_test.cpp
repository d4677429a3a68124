#include "core/pipeline/batch.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "core/pipeline/assets.h"
#include "core/pipeline/outputs.h"
#include "core/util/atomic_file.h"
#include "core/util/folder_lock.h"
#include "core/video/frame_source.h"
#include "tests/pipeline/pipeline_fixtures.h"

namespace egonav::pipeline {
namespace {
namespace fs = std::filesystem;
using testing::TempDir;

// Still 20-frame videos named `names` in `folder` (made), and the options
// that process such a video (no motion allowed).
ProcessOptions StillVideos(const fs::path& folder, std::initializer_list<const char*> names) {
  fs::create_directories(folder);
  for (const char* name : names) testing::StaticVideo(folder / name, 20);
  ProcessOptions options;
  options.motion = LoadPreset("default");
  options.allow_no_motion = true;
  return options;
}

TEST(Batch, ListsFoldersAndManifestsWithUniqueOutputs) {
  TempDir dir;
  fs::create_directories(dir / "videos" / "sub");
  // "._b.mp4": the resource fork macOS writes beside a video copied to a foreign disk.
  for (const char* name : {"b.mp4", "a.MOV", "notes.txt", "._b.mp4"}) WriteFileAtomic(dir / "videos" / name, "x");
  WriteFileAtomic(dir / "videos" / "sub" / "a.mp4", "x");
  auto items = ListBatchInputs(dir / "videos", dir / "out");
  ASSERT_EQ(items.size(), 2u);
  // Videos only in subfolders: the error says where they are.
  const std::string nested = testing::ErrorOf([&] { ListBatchInputs(dir / "videos" / "..", dir / "out"); });
  EXPECT_NE(nested.find("only in its subfolders"), std::string::npos) << nested;
  EXPECT_EQ(items[0].input.filename(), "a.MOV");
  EXPECT_EQ(items[0].output_dir, dir / "out" / "a");

  // A byte-order mark first (Windows editors) is not part of the path.
  WriteFileAtomic(dir / "list.txt",
                  "\xEF\xBB\xBF# two videos with the same stem\nvideos/a.MOV\n  videos/sub/a.mp4\nvideos/b.mp4\tthird\n");
  items = ListBatchInputs(dir / "list.txt", dir / "out");
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[0].output_dir.filename(), "a");
  EXPECT_EQ(items[1].output_dir.filename(), "a_mp4");
  EXPECT_EQ(items[2].output_dir.filename(), "third");

  // Clashing stems never take a name another input has as its own: walk_1.mp4
  // had found its folder holding walk.mp4's session, on every run.
  fs::create_directories(dir / "clash");
  for (const char* name : {"walk.mov", "walk.mp4", "walk_1.mp4", "walk_mp4.mp4"}) WriteFileAtomic(dir / "clash" / name, "x");
  items = ListBatchInputs(dir / "clash", dir / "out");
  ASSERT_EQ(items.size(), 4u);
  std::set<std::string> outputs;
  for (const BatchItem& item : items) outputs.insert(item.output_dir.filename().string());
  EXPECT_EQ(outputs, (std::set<std::string>{"walk", "walk_mp4_2", "walk_1", "walk_mp4"}));
  EXPECT_EQ(items[1].input.filename(), "walk.mp4");
  EXPECT_EQ(items[1].output_dir.filename(), "walk_mp4_2");
  // A finished output keeps its name when a video joins the list before its
  // own: the names after it had shifted, and each of those inputs met
  // another's session and failed.
  for (const auto& [folder, input] : {std::pair{"walk", "walk.mp4"}, std::pair{"walk_mp4", "walk_1.mp4"}}) {
    fs::create_directories(dir / "kept" / folder);
    WriteFileAtomic(dir / "kept" / folder / kSessionFileName,
                    nlohmann::json{{"source", {{"path", (dir / "clash" / input).string()}}}}.dump());
  }
  items = ListBatchInputs(dir / "clash", dir / "kept");
  std::map<std::string, std::string> output_of;
  for (const BatchItem& item : items) output_of[item.input.filename().string()] = item.output_dir.filename().string();
  EXPECT_EQ(output_of, (std::map<std::string, std::string>{
                           {"walk.mp4", "walk"}, {"walk_1.mp4", "walk_mp4"}, {"walk.mov", "walk_mov"},
                           {"walk_mp4.mp4", "walk_mp4_mp4"}}));
  WriteFileAtomic(dir / "named.txt", "videos/a.MOV\tsame\nvideos/b.mp4\tsame\n");
  EXPECT_NE(testing::ErrorOf([&] { ListBatchInputs(dir / "named.txt", dir / "out"); }).find("names the output 'same' twice"),
            std::string::npos);

  // One video is not a manifest: it had been read as a list of its own bytes.
  EXPECT_NE(testing::ErrorOf([&] { ListBatchInputs(dir / "videos" / "b.mp4", dir / "out"); })
                .find("is a video; batch takes a folder of videos or a manifest"),
            std::string::npos);

  // A video listed twice had been processed twice, into a and a_1.
  WriteFileAtomic(dir / "twice.txt", "videos/b.mp4\n# again\nvideos/../videos/b.mp4\n");
  EXPECT_NE(testing::ErrorOf([&] { ListBatchInputs(dir / "twice.txt", dir / "out"); })
                .find("twice.txt:3: input '" + (dir / "videos/../videos/b.mp4").string() + "' is listed twice (line 1)"),
            std::string::npos);

  // '#' starts a comment only at the start of a line: "take #2.mp4" is a name.
  WriteFileAtomic(dir / "videos" / "take #2.mp4", "x");
  WriteFileAtomic(dir / "hash.txt", "# comment\n  # indented comment\nvideos/take #2.mp4\n");
  items = ListBatchInputs(dir / "hash.txt", dir / "out");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].input.filename(), "take #2.mp4");
  // An output name is a folder inside the output root, never a path out of it.
  for (const char* name : {"../escaped", "/tmp/elsewhere", "..", "a/b"}) {
    WriteFileAtomic(dir / "escape.txt", std::string("videos/b.mp4\t") + name + "\n");
    EXPECT_NE(testing::ErrorOf([&] { ListBatchInputs(dir / "escape.txt", dir / "out"); })
                  .find("escape.txt:1: output name '" + std::string(name) + "' must be a folder name inside the output root"),
              std::string::npos)
        << name;
  }

  WriteFileAtomic(dir / "bad.txt", "videos/missing.mp4\n");
  try {
    ListBatchInputs(dir / "bad.txt", dir / "out");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:1"), std::string::npos) << e.what();
  }
}

// An output whose folder holds another video's session: an input named like
// it had been given that folder (its name free again once the other video
// was renamed) and failed on it, told to --overwrite the other's session.
TEST(Batch, AnInputPassesByAFolderThatHoldsAnotherVideo) {
  TempDir dir;
  fs::create_directories(dir / "v");
  fs::create_directories(dir / "elsewhere");
  WriteFileAtomic(dir / "v" / "a.mp4", "the a.mp4 video");
  WriteFileAtomic(dir / "elsewhere" / "a.mov", "another video");
  const auto finished = [&](const std::string& folder, const fs::path& video, const std::string& fingerprint) {
    fs::create_directories(dir / "out" / folder);
    WriteFileAtomic(dir / "out" / folder / kSessionFileName,
                    nlohmann::json{{"source", {{"path", video.string()}, {"fingerprint", fingerprint}}}}.dump());
  };
  finished("a", dir / "elsewhere" / "a.mov", video::FileFingerprint(dir / "elsewhere" / "a.mov"));
  auto items = ListBatchInputs(dir / "v", dir / "out");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].output_dir.filename(), "a_mp4");

  // A copy of a video done under a told-apart name is found by its contents.
  finished("a_mp4", dir / "v" / "a.mp4", video::FileFingerprint(dir / "v" / "a.mp4"));
  fs::create_directories(dir / "copy");
  fs::copy_file(dir / "v" / "a.mp4", dir / "copy" / "a.mp4");
  fs::remove(dir / "elsewhere" / "a.mov");  // its stem's folder now holds a video that is gone
  items = ListBatchInputs(dir / "copy", dir / "out");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].output_dir.filename(), "a_mp4");

  // Names do not depend on which outputs are finished (shards list alike
  // while others finish): y's own folder is not taken by its copy x.
  for (const char* d : {"w", "x", "y"}) fs::create_directories(dir / d);
  WriteFileAtomic(dir / "w" / "a.mp4", "G");
  WriteFileAtomic(dir / "x" / "a.mp4", "F");
  WriteFileAtomic(dir / "y" / "a.mp4", "F");
  WriteFileAtomic(dir / "three.txt", "w/a.mp4\nx/a.mp4\ny/a.mp4\n");
  const auto names = [&](const fs::path& out) {
    std::vector<std::string> n;
    for (const BatchItem& item : ListBatchInputs(dir / "three.txt", out)) n.push_back(item.output_dir.filename().string());
    return n;
  };
  const std::vector<std::string> fresh = names(dir / "out3");
  EXPECT_EQ(fresh, (std::vector<std::string>{"a", "a_mp4", "a_mp4_2"}));
  for (const auto& [folder, video] : {std::pair{"a", "w"}, std::pair{"a_mp4_2", "y"}}) {
    fs::create_directories(dir / "out3" / folder);
    WriteFileAtomic(dir / "out3" / folder / kSessionFileName,
                    nlohmann::json{{"source", {{"path", (dir / video / "a.mp4").string()},
                                               {"fingerprint", video::FileFingerprint(dir / video / "a.mp4")}}}}
                        .dump());
  }
  EXPECT_EQ(names(dir / "out3"), fresh);

  // The input itself, replaced since: its folder stays, to be refused when processed.
  finished("a", dir / "v" / "a.mp4", "1-0000000000000000");
  fs::remove_all(dir / "out" / "a_mp4");
  items = ListBatchInputs(dir / "v", dir / "out");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].output_dir.filename(), "a");
}

TEST(Batch, ShardsPartitionTheList) {
  std::vector<BatchItem> items(7);
  for (int i = 0; i < 7; ++i) items[i].input = std::to_string(i);
  size_t total = 0;
  for (int s = 0; s < 3; ++s) {
    auto shard = SelectShard(items, s, 3);
    total += shard.size();
    for (const auto& item : shard) EXPECT_EQ(std::stoi(item.input.string()) % 3, s);
  }
  EXPECT_EQ(total, 7u);
  EXPECT_EQ(ParseShard("2/8"), (std::pair<int, int>{2, 8}));
  EXPECT_THROW(ParseShard("8/8"), Error);
  EXPECT_THROW(ParseShard("x"), Error);
  EXPECT_THROW(ParseShard("1/2/3"), Error) << "nothing may follow N";
  EXPECT_THROW(ParseShard("1/2 "), Error);
}

// Cancelled (Ctrl+C), the batch still reports what it did: --json had
// printed nothing, though videos were finished.
TEST(Batch, CancelledReportsWhatWasDone) {
  TempDir dir;
  const ProcessOptions options = StillVideos(dir / "videos", {"a.avi", "b.avi"});
  std::atomic<bool> cancel{false};
  const Progress after_the_first{[&](std::string_view, int64_t done, int64_t) { cancel = cancel || done >= 1; },
                                 &cancel};
  const BatchReport report =
      RunBatch(ListBatchInputs(dir / "videos", dir / "out"), options, {.jobs = 1}, after_the_first);
  EXPECT_TRUE(report.cancelled);
  EXPECT_EQ(report.processed, 1);
  const nlohmann::json j = report.ToJson();
  EXPECT_EQ(j["cancelled"], true);
  EXPECT_EQ(j["items"][0]["result"], "processed");
  EXPECT_EQ(j["items"][1]["result"], "") << "not done";
  EXPECT_TRUE(IsCompleteOutput(dir / "out" / "a"));
  EXPECT_FALSE(fs::exists(dir / "out" / "b"));
}

// Two runs over one output root: a video whose folder another run holds is
// left to it (both had processed every video, each replacing the other's
// session and keeping it aside as session.previous.json).
TEST(Batch, AVideoAnotherRunIsProcessingIsLeftToIt) {
  TempDir dir;
  const ProcessOptions options = StillVideos(dir / "videos", {"a.avi", "b.avi"});
  const auto items = ListBatchInputs(dir / "videos", dir / "out");
  fs::create_directories(dir / "out");
  BatchReport report;
  {
    const FolderLock other_run(dir / "out" / "a");  // the folder need not exist yet
    ASSERT_EQ(other_run.state(), FolderLock::kHeld);
    EXPECT_EQ(other_run.lock_file(), dir / "out" / ".a.lock");
    EXPECT_EQ(FolderLock(dir / "out" / "a").state(), FolderLock::kBusy) << "one holder at a time";
    report = RunBatch(items, options, {.jobs = 2});
  }
  EXPECT_FALSE(fs::exists(dir / "out" / ".a.lock")) << "removed on release";
  EXPECT_FALSE(fs::exists(dir / "out" / ".b.lock"));
  EXPECT_EQ(report.busy, 1);
  EXPECT_EQ(report.processed, 1);
  EXPECT_EQ(report.ToJson()["items"][0]["result"], "busy");
  EXPECT_FALSE(fs::exists(dir / "out" / "a")) << "not touched";
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_NE(report.warnings[0].find("another egonav run is processing it"), std::string::npos) << report.warnings[0];
  // Released (the other run ended or was killed): the next run does it.
  const BatchReport next = RunBatch(items, options, {.jobs = 1});
  EXPECT_EQ(next.processed, 1);
  EXPECT_EQ(next.skipped, 1);
  EXPECT_TRUE(IsCompleteOutput(dir / "out" / "a"));
}

TEST(Batch, ResumesSkippingFinishedAndRedoingPartialOutputs) {
  TempDir dir;
  const ProcessOptions options = StillVideos(dir / "videos", {"one.avi", "two.avi"});
  WriteFileAtomic(dir / "videos" / "broken.avi", "not a video");
  auto items = ListBatchInputs(dir / "videos", dir / "out");
  ASSERT_EQ(items.size(), 3u);

  BatchReport first = RunBatch(items, options, {.jobs = 2});
  EXPECT_EQ(first.processed, 2);
  ASSERT_EQ(first.failures.size(), 1u);
  EXPECT_NE(first.failures[0].second.find("broken.avi"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "one" / "session.vo_features.bin"));
  EXPECT_FALSE(fs::exists(dir / "out" / "broken")) << "a failed video leaves no log and no empty folder";
  // Each input's output folder and what became of it, in the list's order (jobs 2 or not).
  const nlohmann::json listed = first.ToJson()["items"];
  ASSERT_EQ(listed.size(), 3u);
  EXPECT_EQ(listed[0], (nlohmann::json{{"input", (dir / "videos" / "broken.avi").string()},
                                       {"output", (dir / "out" / "broken").string()},
                                       {"result", "failed"}}));
  EXPECT_EQ(listed[1]["result"], "processed");
  EXPECT_EQ(listed[2]["output"], (dir / "out" / "two").string());
  for (const auto& entry : fs::recursive_directory_iterator(dir / "out"))
    EXPECT_EQ(entry.path().filename().string().find(".tmp."), std::string::npos) << entry.path();

  // A partial output (no session.json: the process died before the end) is redone.
  fs::remove(dir / "out" / "two" / kSessionFileName);
  BatchReport second = RunBatch(items, options, {.jobs = 1});
  EXPECT_EQ(second.skipped, 1);
  EXPECT_EQ(second.processed, 1);
  EXPECT_TRUE(IsCompleteOutput(dir / "out" / "two"));
  EXPECT_TRUE(second.warnings.empty()) << second.warnings.front();

  // Other settings: finished outputs are still skipped (they may hold tuned
  // labels), but the batch says they were not made with them, by value: a
  // preset file that keeps the name "default" but changes a value is caught,
  // a renamed copy of the same values is not another setting.
  auto one = std::find_if(items.begin(), items.end(), [](const BatchItem& i) { return i.input.filename() == "one.avi"; });
  ASSERT_NE(one, items.end());
  ProcessOptions tuned = options;
  tuned.motion.kalman_q = 0.01;
  tuned.extractor.type = "sift";
  BatchReport other_settings = RunBatch({*one}, tuned, {.jobs = 1});
  EXPECT_EQ(other_settings.skipped, 1);
  ASSERT_EQ(other_settings.warnings.size(), 1u);
  const std::string& warning = other_settings.warnings[0];
  EXPECT_NE(warning.find("was made with other settings: motion kalman_q " + nlohmann::json(options.motion.kalman_q).dump() +
                         " (this batch: 0.01), extractor type \"orb\" (this batch: \"sift\")"),
            std::string::npos)
      << warning;
  EXPECT_NE(warning.find("--overwrite' with this batch's flags (--preset and the rest) redoes it alone"), std::string::npos)
      << warning;
  // Floats as typed, flags that change the run but not a preset, the batch's
  // instruction: all said (they had been skipped in silence, or as 0.800000011920929).
  ProcessOptions flags = options;
  flags.matcher.ratio = 0.7f;
  flags.instruction = "Find the apple.";
  flags.vo.frame_stride = 3;
  const std::vector<std::string> said = RunBatch({*one}, flags, {.jobs = 1}).warnings;
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("matcher ratio 0.8 (this batch: 0.7)"), std::string::npos) << said[0];
  EXPECT_NE(said[0].find("vo frame_stride 1 (this batch: 3)"), std::string::npos) << said[0];
  EXPECT_NE(said[0].find("instruction \"\" (this batch: \"Find the apple.\")"), std::string::npos) << said[0];
  // What a processed session says of its video reaches the batch's report:
  // a truncated video had gone into the dataset unnoticed.
  {
    fs::create_directories(dir / "cut");
    testing::StaticVideo(dir / "whole.avi", 40);
    const std::string bytes = ReadFileBytes(dir / "whole.avi", "video");
    WriteFileAtomic(dir / "cut" / "cut.avi", bytes.substr(0, bytes.size() / 2));
    const BatchReport cut = RunBatch(ListBatchInputs(dir / "cut", dir / "cut_out"), options, {.jobs = 1});
    ASSERT_EQ(cut.processed, 1);
    ASSERT_FALSE(cut.warnings.empty());
    EXPECT_NE(cut.warnings[0].find("cut.avi: truncated or corrupt"), std::string::npos) << cut.warnings[0];
  }
  ProcessOptions renamed = options;
  renamed.motion.name = "my-copy";
  EXPECT_TRUE(RunBatch({*one}, renamed, {.jobs = 1}).warnings.empty());
  // The camera, by field of view (--hfov, or a --calibration in either
  // orientation), and the feature log the studio's overlays read: both had
  // passed in silence.
  ProcessOptions wider = options;
  wider.hfov_deg = 80;
  const std::vector<std::string> camera = RunBatch({*one}, wider, {.jobs = 1}).warnings;
  ASSERT_EQ(camera.size(), 1u);
  EXPECT_NE(camera[0].find("other settings: camera hfov 67 deg (this batch: 80);"), std::string::npos) << camera[0];
  // A portrait video's field of view is across its long side, as processing
  // takes it: its finished session is not "other settings" on a rerun.
  fs::create_directories(dir / "portrait");
  testing::StaticVideo(dir / "portrait" / "upright.avi", 20, cv::Size(360, 640));
  const auto upright = ListBatchInputs(dir / "portrait", dir / "portrait_out");
  ASSERT_EQ(RunBatch(upright, options, {.jobs = 1}).processed, 1);
  const BatchReport again = RunBatch(upright, options, {.jobs = 1});
  EXPECT_EQ(again.skipped, 1);
  EXPECT_TRUE(again.warnings.empty()) << again.warnings.front();
  const std::vector<std::string> upright_wider = RunBatch(upright, wider, {.jobs = 1}).warnings;
  ASSERT_EQ(upright_wider.size(), 1u);
  EXPECT_NE(upright_wider[0].find("camera field of view 67 deg across the long side (this batch: 80)"),
            std::string::npos)
      << upright_wider[0];
  ProcessOptions calibrated = options;
  calibrated.calibration_path = (dir / "cam.json").string();
  const double fx_67deg = 320 / std::tan(33.5 * M_PI / 180);  // one.avi is 640x360
  WriteFileAtomic(calibrated.calibration_path, nlohmann::json{{"width", 360}, {"height", 640}, {"fx", 500.0},
                                                              {"fy", fx_67deg}, {"cx", 180.0}, {"cy", 320.0}}
                                                   .dump());
  EXPECT_TRUE(RunBatch({*one}, calibrated, {.jobs = 1}).warnings.empty()) << "the sensor's orientation, rotated";
  WriteFileAtomic(calibrated.calibration_path, nlohmann::json{{"width", 640}, {"height", 360}, {"fx", 400.0},
                                                              {"fy", 400.0}, {"cx", 320.0}, {"cy", 180.0}}
                                                   .dump());
  const std::vector<std::string> calibration = RunBatch({*one}, calibrated, {.jobs = 1}).warnings;
  ASSERT_EQ(calibration.size(), 1u);
  EXPECT_NE(calibration[0].find("camera hfov 67 deg (this batch's calibration: 77.32)"), std::string::npos)
      << calibration[0];
  const fs::path log = dir / "out" / "one" / "session.vo_features.bin";
  const std::string log_bytes = ReadFileBytes(log, "log");
  fs::remove(log);
  const std::vector<std::string> no_log = RunBatch({*one}, options, {.jobs = 1}).warnings;
  ASSERT_EQ(no_log.size(), 1u);
  EXPECT_NE(no_log[0].find("other settings: no VO feature log (this batch writes one)"), std::string::npos) << no_log[0];
  EXPECT_TRUE(RunBatch({*one}, options, {.jobs = 1, .feature_logs = false}).warnings.empty());
  WriteFileAtomic(log, log_bytes);
  // An output root that cannot hold folders fails each video before its VO,
  // without a feature log too (the output error, not the video's own).
  WriteFileAtomic(dir / "a_file", "not a folder");
  WriteFileAtomic(dir / "broken.mp4", "not a video");
  const BatchReport blocked = RunBatch({{dir / "broken.mp4", dir / "a_file" / "broken"}}, options,
                                       {.jobs = 1, .feature_logs = false});
  ASSERT_EQ(blocked.failures.size(), 1u);
  EXPECT_NE(blocked.failures[0].second.find("output: " + (dir / "a_file" / "broken").string()), std::string::npos)
      << blocked.failures[0].second;

  // The folder's videos changed (two.avi replaced by another video, so its
  // output holds the session of one that is gone): that output is not "done".
  fs::rename(dir / "videos" / "two.avi", dir / "videos" / "zz_two.avi");
  testing::StaticVideo(dir / "videos" / "twin.avi", 21);
  std::vector<BatchItem> changed = items;
  changed[2].input = dir / "videos" / "twin.avi";  // into out/two, as a renamed input would be
  BatchReport third = RunBatch(changed, options, {.jobs = 1});
  EXPECT_EQ(third.skipped, 1) << "one.avi is still done";
  ASSERT_EQ(third.failures.size(), 2u);  // broken.avi, and twin.avi refused
  EXPECT_NE(third.failures[1].second.find("holds the session of " + (dir / "videos" / "two.avi").string() +
                                          ", not of this video"),
            std::string::npos)
      << third.failures[1].second;
}

// A session knows its video by contents: a video replaced under the same
// name is not done, and the same video moved or copied elsewhere still is.
TEST(Batch, KnowsTheVideoOfAnOutputByItsContents) {
  TempDir dir;
  const ProcessOptions options = StillVideos(dir / "videos", {"walk.avi"});
  const std::vector<BatchItem> items = ListBatchInputs(dir / "videos", dir / "out");
  ASSERT_EQ(RunBatch(items, options, {.jobs = 1}).processed, 1);

  fs::create_directories(dir / "elsewhere");
  fs::copy_file(dir / "videos" / "walk.avi", dir / "elsewhere" / "renamed.avi");
  const BatchReport copied = RunBatch({{dir / "elsewhere" / "renamed.avi", dir / "out" / "walk"}}, options, {.jobs = 1});
  EXPECT_EQ(copied.skipped, 1) << "the same bytes under another name are the same video";
  EXPECT_TRUE(copied.failures.empty());

  testing::StaticVideo(dir / "videos" / "walk.avi", 21);  // another recording, the same name
  const BatchReport replaced = RunBatch(items, options, {.jobs = 1});
  EXPECT_EQ(replaced.skipped, 0) << "its labels are not this video's";
  ASSERT_EQ(replaced.failures.size(), 1u);
  EXPECT_NE(replaced.failures[0].second.find("holds the session of an earlier " + (dir / "videos" / "walk.avi").string() +
                                             ": the file's contents changed since"),
            std::string::npos)
      << replaced.failures[0].second;
  EXPECT_EQ(RunBatch(items, options, {.jobs = 1, .overwrite = true}).processed, 1);
  EXPECT_EQ(RunBatch(items, options, {.jobs = 1}).skipped, 1);

  // A session whose head has a field of the wrong type is that video's
  // failure (it had ended the program: an exception out of a worker thread).
  const fs::path session_file = dir / "out" / "walk" / kSessionFileName;
  const std::string session_text = ReadFileBytes(session_file, "session");
  nlohmann::json edited = nlohmann::json::parse(session_text);
  edited["source"]["fingerprint"] = nullptr;
  WriteFileAtomic(session_file, edited.dump());
  const BatchReport wrong_type = RunBatch(items, options, {.jobs = 2});
  ASSERT_EQ(wrong_type.failures.size(), 1u);
  EXPECT_NE(wrong_type.failures[0].second.find("cannot be checked against this batch"), std::string::npos)
      << wrong_type.failures[0].second;
  EXPECT_EQ(ReadFileBytes(session_file, "session"), edited.dump()) << "nothing was changed";
  WriteFileAtomic(session_file, session_text);

  // A broken calibration fails the batch once, before any video, even when every output is done.
  ProcessOptions broken = options;
  broken.calibration_path = (dir / "cam.json").string();
  WriteFileAtomic(broken.calibration_path, "{\"width\": 640");
  EXPECT_NE(testing::ErrorOf([&] { RunBatch(items, broken, {.jobs = 1}); }).find(broken.calibration_path),
            std::string::npos);
}

}  // namespace
}  // namespace egonav::pipeline
