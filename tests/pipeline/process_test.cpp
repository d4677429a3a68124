#include "core/pipeline/process.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "core/dataset/actions_csv.h"
#include "core/dataset/episodes.h"
#include "core/geometry/tum.h"
#include "core/pipeline/assets.h"
#include "core/pipeline/evaluate.h"
#include "core/pipeline/export.h"
#include "core/pipeline/export_manifest.h"
#include "core/pipeline/outputs.h"
#include "core/pipeline/summary.h"
#include "core/util/atomic_file.h"
#include "core/util/json_io.h"
#include "core/video/content_signature.h"
#include "core/video/frame_source.h"
#include "core/vo/feature_log.h"
#include "tests/pipeline/pipeline_fixtures.h"

namespace egonav::pipeline {
namespace {
namespace fs = std::filesystem;
using testing::ErrorOf;
using testing::TempDir;

ProcessOptions DefaultOptions() {
  ProcessOptions options;
  options.motion = LoadPreset("default");
  options.instruction = "Move to find a red apple in the room.";
  return options;
}

// The whole headless chain on a rendered walk: process -> outputs -> export -> eval.
TEST(Pipeline, WalkToEpisodesAndLabelAccuracy) {
  TempDir dir;
  fs::path walk = testing::SmallWalk(dir.path());
  dataset::Session session = ProcessVideo(walk / "video.mp4", DefaultOptions());

  ASSERT_EQ(session.frames.size(), 180u);
  EXPECT_EQ(session.egonav_version, EGONAV_VERSION);
  EXPECT_EQ(session.id.size(), 16u);
  std::set<std::string> ids = {session.id};
  for (int i = 0; i < 1000; ++i) ids.insert(dataset::NewSessionId());
  EXPECT_EQ(ids.size(), 1001u) << "ids do not repeat";
  EXPECT_EQ(session.source.width, 640);
  EXPECT_NEAR(session.source.fps, 30.0, 0.01);
  EXPECT_EQ(session.episodes.size(), 1u);
  EXPECT_EQ(session.episodes[0].range, (dataset::FrameRange{0, 180}));
  EXPECT_EQ(session.episodes[0].instruction, "Move to find a red apple in the room.");
  int ok = 0;
  for (const auto& f : session.frames) ok += f.vo.status == vo::FrameStatus::kOk;
  EXPECT_GT(ok, 40) << "the walking parts must give translation directions";

  WriteProcessOutputs(session, dir / "out", false);
  EXPECT_TRUE(IsCompleteOutput(dir / "out"));
  EXPECT_TRUE(fs::exists(dir / "out" / "diagnostics.csv"));
  EXPECT_EQ(geometry::ReadTum(dir / "out" / "trajectory.tum").size(), 180u);
  EXPECT_THROW(WriteProcessOutputs(session, dir / "out", false), Error) << "finished output must be kept";

  // Labels: the walk, the stop and the turn in place must mostly agree with ground truth.
  LabelEvalRequest request;
  request.labels = dir / "out";
  request.ground_truth = walk;
  LabelEvalResult eval = EvaluateLabelsAgainstGroundTruth(request);
  EXPECT_EQ(eval.frames_compared, 180);
  EXPECT_GT(eval.evaluation.accuracy, 0.75) << eval.ToText();
  EXPECT_EQ(eval.evaluation.sign_flips, 0) << eval.ToText();
  EXPECT_TRUE(eval.warnings.empty()) << eval.ToText();
  EXPECT_FALSE(eval.ToJson().contains("preset_file"));
  // The mounting the labels rest on, against the walk's exact poses.
  ASSERT_TRUE(eval.mounting.has_value());
  EXPECT_NEAR(eval.mounting->ground_truth.pitch_down_rad * 180 / std::numbers::pi, 12.0, 1.0)
      << "the hand-held walker holds the phone 12 deg down, nodding about that";
  EXPECT_NEAR(eval.mounting->ground_truth.roll_rad, 0.0, 0.01);
  EXPECT_TRUE(eval.mounting->session.estimated);
  // 6 s of this walk are little to go on: 2.4 deg measured (8.8 when each
  // window had its own frame; 10.2 with its 3 windows' plane over the turn's axis).
  EXPECT_LT(eval.mounting->error_deg, 4.0) << eval.ToText();
  EXPECT_NEAR(eval.ToJson()["mounting"]["error_deg"].get<double>(), eval.mounting->error_deg, 1e-9);
  EXPECT_NE(eval.ToText().find("camera mounting"), std::string::npos);

  // Relabelled with another preset, the score carries that preset's warnings,
  // as `process` would print them; a preset file is named.
  request.preset = "paper";
  LabelEvalResult paper = EvaluateLabelsAgainstGroundTruth(request);
  EXPECT_EQ(paper.preset, "paper");
  ASSERT_FALSE(paper.warnings.empty());
  EXPECT_NE(paper.warnings[0].find("forward can never fire"), std::string::npos) << paper.warnings[0];
  fs::copy_file(testing::SourceDir() / "assets" / "presets" / "default.json", dir / "mine.json");
  request.preset = (dir / "mine.json").string();
  LabelEvalResult mine = EvaluateLabelsAgainstGroundTruth(request);
  EXPECT_EQ(mine.ToJson()["preset_file"], request.preset);
  EXPECT_NE(mine.ToText().find("(preset 'default' from " + request.preset + ")"), std::string::npos) << mine.ToText();
  request.preset.clear();
  // Labels made with that preset and saved carry its warnings when scored as they are.
  dataset::Session paper_session = LoadSessionFrom(dir / "out");
  paper_session.motion = LoadPreset("paper");
  dataset::RecomputeAutomaticLabels(paper_session);
  dataset::SaveSession(paper_session, dir / "paper_session.json");
  request.labels = dir / "paper_session.json";
  EXPECT_EQ(EvaluateLabelsAgainstGroundTruth(request).warnings, paper.warnings);
  request.labels = dir / "out";

  // A ground truth that covers half the walk, beside another video: the score
  // is over the frames in common, and says what it left out and of what.
  fs::create_directories(dir / "other_walk");
  {
    std::ifstream in(walk / "actions.csv");
    std::ofstream out(dir / "other_walk" / "actions.csv");
    std::string line;
    for (int row = 0; row <= 90 && std::getline(in, line); ++row) out << line << "\n";  // header + 90 frames
    std::ofstream(dir / "other_walk" / "video.mp4") << "not the session's video";
  }
  request.ground_truth = dir / "other_walk";
  LabelEvalResult partial = EvaluateLabelsAgainstGroundTruth(request);
  EXPECT_EQ(partial.frames_compared, 90);
  ASSERT_EQ(partial.warnings.size(), 2u);
  EXPECT_EQ(partial.warnings[0].rfind("90 of the session's 180 frames have no ground truth", 0), 0u)
      << partial.warnings[0];
  EXPECT_NE(partial.warnings[1].find("another video?"), std::string::npos) << partial.warnings[1];
  EXPECT_EQ(partial.ToJson()["warnings"], partial.warnings);
  // Labels a preset made of exact poses (sim walk --trajectory) are scored with a word on what that measures.
  {
    std::vector<dataset::ActionRow> rows = dataset::ReadActionsCsv(walk / "actions.csv");
    for (dataset::ActionRow& row : rows) row.source = dataset::kLabelsFromExactPoses;
    fs::create_directories(dir / "along_poses");
    dataset::WriteActionsCsv(dir / "along_poses" / "actions.csv", rows);
    LabelEvalRequest along = request;
    along.ground_truth = dir / "along_poses";
    const std::vector<std::string> w = EvaluateLabelsAgainstGroundTruth(along).warnings;
    EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const std::string& s) {
      return s.find("holds a motion preset's labels of the exact poses (sim walk --trajectory)") != std::string::npos;
    })) << ::testing::PrintToString(w);
  }
  // A session as the ground truth: its final labels, corrections included
  // (a preset scored against the labels a person corrected).
  {
    dataset::Session corrected = LoadSessionFrom(dir / "out");
    const std::vector<motion::Action> before = corrected.FinalActions();
    const motion::Action other = before[10] == motion::Action{motion::Linear::kBackward, motion::Angular::kRight}
                                     ? motion::Action{motion::Linear::kStop, motion::Angular::kStraight}
                                     : motion::Action{motion::Linear::kBackward, motion::Angular::kRight};
    corrected.corrections.push_back({{0, 30}, other});
    dataset::SaveSession(corrected, dir / "corrected.json");
    const std::vector<motion::Action> after = corrected.FinalActions();
    int64_t differ = 0;
    for (size_t k = 0; k < after.size(); ++k) differ += after[k] != before[k];
    ASSERT_GT(differ, 0);
    LabelEvalRequest against = request;
    against.labels = dir / "out";
    against.preset.clear();
    against.ground_truth = dir / "out";
    EXPECT_DOUBLE_EQ(EvaluateLabelsAgainstGroundTruth(against).evaluation.accuracy, 1.0) << "itself";
    against.ground_truth = dir / "corrected.json";
    const LabelEvalResult scored = EvaluateLabelsAgainstGroundTruth(against);
    EXPECT_NEAR(scored.evaluation.accuracy, 1.0 - static_cast<double>(differ) / static_cast<double>(after.size()), 1e-12);
    EXPECT_TRUE(scored.warnings.empty() || scored.warnings[0].find("no ground truth") == std::string::npos);
  }
  // A folder export's actions.csv is numbered by sample, not by video frame: refused.
  fs::create_directories(dir / "exported" / "ep000");
  fs::copy_file(walk / "actions.csv", dir / "exported" / "ep000" / "actions.csv");
  WriteFileAtomic(dir / "exported" / "ep000" / "episode.json", "{}");
  request.ground_truth = dir / "exported" / "ep000";
  EXPECT_NE(ErrorOf([&] { EvaluateLabelsAgainstGroundTruth(request); })
                .find("ep000/actions.csv: is a folder export's actions.csv (its frames are sample numbers"),
            std::string::npos);

  ExportOptions export_options;
  EXPECT_TRUE(ExportWarnings(LoadSessionFrom(dir / "out"), export_options).empty()) << "30 Hz from 30 fps";
  ExportOptions somewhat_faster = export_options;
  somewhat_faster.rate_hz = 40;  // a frame repeated now and then: what resampling is for
  EXPECT_TRUE(ExportWarnings(LoadSessionFrom(dir / "out"), somewhat_faster).empty());
  ExportOptions too_fast = export_options;
  too_fast.rate_hz = 1000;
  const std::vector<std::string> repeat = ExportWarnings(LoadSessionFrom(dir / "out"), too_fast);
  ASSERT_EQ(repeat.size(), 1u);
  EXPECT_EQ(repeat[0].rfind("the export rate 1000 Hz is above the video's 30 fps: each frame is written 33.3 times", 0),
            0u)
      << repeat[0];
  too_fast.formats = {"tum"};
  EXPECT_TRUE(ExportWarnings(LoadSessionFrom(dir / "out"), too_fast).empty()) << "TUM writes poses, not frames";
  dataset::Session overlapping = LoadSessionFrom(dir / "out");
  dataset::Episode inner = overlapping.episodes[0];
  inner.id = "ep001";
  inner.range = {100, 150};
  overlapping.episodes.push_back(inner);
  const std::vector<std::string> twice = ExportWarnings(overlapping, export_options);
  ASSERT_EQ(twice.size(), 1u);
  EXPECT_EQ(twice[0], "episodes ep000 and ep001 share frames 100 to 149, which are exported in both");
  // A prompt on one frame between two 10 Hz samples is in no exported file
  // (it had vanished in silence); one holding a sample is.
  dataset::Session prompted = LoadSessionFrom(dir / "out");
  prompted.episodes[0].prompts = {{{31, 32}, "glance left"}, {{60, 61}, "stop here"}};
  ExportOptions ten_hz = export_options;
  ten_hz.rate_hz = 10;  // every third frame of 30 fps: 0, 3, ..., 30, 33, ..., 60
  const std::vector<std::string> unsampled = ExportWarnings(prompted, ten_hz);
  ASSERT_EQ(unsampled.size(), 1u);
  EXPECT_EQ(unsampled[0], "episode ep000: the prompt 'glance left' on frames 31 to 31 falls between the 10 Hz samples, "
                          "so no exported sample holds it: widen it");
  ten_hz.formats = {"tum"};
  EXPECT_TRUE(ExportWarnings(prompted, ten_hz).empty()) << "TUM holds no prompts";
  // A portrait video loses more than half its picture to the HDF5's 4:3 crop: said.
  dataset::Session portrait = LoadSessionFrom(dir / "out");
  std::swap(portrait.camera.width, portrait.camera.height);
  const std::vector<std::string> cropped = ExportWarnings(portrait, export_options);
  ASSERT_EQ(cropped.size(), 1u);
  EXPECT_NE(cropped[0].find("keep a centre crop of 42 % of the 360x640 picture (its top and bottom cut off)"),
            std::string::npos)
      << cropped[0];
  std::set<std::string> stages;
  Progress progress;
  progress.report = [&](std::string_view stage, int64_t, int64_t) { stages.insert(std::string(stage)); };
  auto written = ExportSession(LoadSessionFrom(dir / "out"), dir / "episodes", export_options, progress);
  ASSERT_EQ(written.size(), 3u);
  EXPECT_EQ(stages, (std::set<std::string>{"hdf5", "folder"})) << "progress names the format being written";
  for (const fs::path& p : written)
    EXPECT_EQ(p.string().rfind((dir / "episodes").string(), 0), 0u) << p << " lies under the folder as given";
  // A relative folder gives relative paths, as the user typed them (HDF5 and
  // folder paths had been absolute, TUM relative).
  const fs::path relative = fs::relative(dir / "episodes_rel", fs::current_path());
  ASSERT_TRUE(relative.is_relative());
  for (const fs::path& p : ExportSession(LoadSessionFrom(dir / "out"), relative, export_options)) {
    EXPECT_TRUE(p.is_relative()) << p;
    EXPECT_EQ(p.string().rfind(relative.string(), 0), 0u) << p;
    EXPECT_TRUE(fs::exists(p)) << p;
  }
  dataset::AlohaEpisode episode = dataset::ReadAlohaEpisode(dir / "episodes" / "hdf5" / "episode_0.hdf5");
  EXPECT_EQ(episode.num_samples, 180);  // 30 Hz source exported at 30 Hz
  EXPECT_EQ(episode.image_width, 640);
  EXPECT_EQ(episode.image_height, 480);
  EXPECT_EQ(episode.instruction, "Move to find a red apple in the room.");
  EXPECT_TRUE(fs::exists(dir / "episodes" / "folder" / "ep000" / "actions.csv"));
  EXPECT_TRUE(fs::exists(dir / "episodes" / "tum" / "ep000.tum"));
  // A second export into the same folder is refused without overwrite.
  EXPECT_THROW(ExportSession(LoadSessionFrom(dir / "out"), dir / "episodes", export_options), Error);
  // Refused before anything is written: with only a TUM file there, the
  // HDF5 and folder formats had been written first, then the TUM one refused.
  {
    ExportOptions tum_only = export_options;
    tum_only.formats = {"tum"};
    ExportSession(LoadSessionFrom(dir / "out"), dir / "tum_first", tum_only);
    const std::string refused =
        ErrorOf([&] { ExportSession(LoadSessionFrom(dir / "out"), dir / "tum_first", export_options); });
    EXPECT_NE(refused.find("ep000.tum: exists"), std::string::npos) << refused;
    EXPECT_FALSE(fs::exists(dir / "tum_first" / "hdf5"));
    EXPECT_FALSE(fs::exists(dir / "tum_first" / "folder"));
  }

  // The folder names its session and what it holds. Another session's export
  // is refused even with overwrite (its ep000 and episode_0.hdf5 would replace
  // these and leave a mix); the same session split in two and merged back
  // leaves no file of the second episode.
  std::optional<ExportManifest> manifest = ReadExportManifest(dir / "episodes");
  ASSERT_TRUE(manifest.has_value());
  EXPECT_EQ(manifest->session_video, session.source.path);
  EXPECT_EQ(manifest->files.at("hdf5"), std::vector<std::string>{"hdf5/episode_0.hdf5"});
  EXPECT_EQ(manifest->files.at("folder"), std::vector<std::string>{"folder/ep000"});
  EXPECT_EQ(manifest->files.at("tum"), std::vector<std::string>{"tum/ep000.tum"});
  ExportOptions replace;
  replace.formats = {"folder", "tum"};
  replace.overwrite = true;
  dataset::Session other = session;
  other.source.path = (dir / "other_walk.mp4").string();
  other.id = dataset::NewSessionId();
  ExportOptions other_tum = replace;
  other_tum.formats = {"tum"};  // needs no video
  EXPECT_NE(ErrorOf([&] { ExportSession(other, dir / "episodes", other_tum); }).find("another session"),
            std::string::npos);
  // The same video processed again (with another preset, say) is another session.
  dataset::Session reprocessed = session;
  reprocessed.id = dataset::NewSessionId();
  EXPECT_NE(ErrorOf([&] { ExportSession(reprocessed, dir / "episodes", other_tum); })
                .find("another session (of the same video, processed separately)"),
            std::string::npos);
  EXPECT_EQ(ReadExportManifest(dir / "episodes")->session_id, session.id);
  // Nor are another session's files "an earlier cut" of its episodes: no
  // warning of them before the refusal.
  dataset::Session recut = reprocessed;
  recut.episodes[0].range.end -= 10;
  for (const std::string& warning : ExportWarnings(recut, other_tum, dir / "episodes"))
    EXPECT_EQ(warning.find("earlier cut"), std::string::npos) << warning;
  // The video processed again into the same folder (process --overwrite)
  // replaces that session: it keeps its id, and so its export folder.
  dataset::AdoptIdOfReplacedSession(reprocessed, dir / "out" / kSessionFileName);
  EXPECT_EQ(reprocessed.id, session.id);
  EXPECT_NO_THROW(ExportSession(reprocessed, dir / "episodes", other_tum));
  dataset::Session unrelated = reprocessed;
  dataset::AdoptIdOfReplacedSession(unrelated, dir / "no_such_folder" / kSessionFileName);
  EXPECT_EQ(unrelated.id, session.id) << "nothing replaced: the id stays";
  dataset::Session other_video = other;  // other_walk.mp4, its own id
  dataset::AdoptIdOfReplacedSession(other_video, dir / "out" / kSessionFileName);
  EXPECT_EQ(other_video.id, other.id) << "another video processed into the folder is another session";

  // Processing again over a session a person edited keeps the edited one
  // beside it and says so in the new session's warnings.
  {
    dataset::Session edited = session;
    edited.corrections.push_back({{10, 40}, motion::Action{motion::Linear::kStop, motion::Angular::kStraight}});
    edited.vo_feature_log = (dir / "edited" / "session.vo_features.bin").string();
    WriteProcessOutputs(edited, dir / "edited", false);
    dataset::Session again = session;
    again.id = dataset::NewSessionId();
    again.vo_feature_log = edited.vo_feature_log;  // the new run has rewritten the folder's log
    PrepareToReplace(again, dir / "edited");
    EXPECT_EQ(again.id, session.id);
    const dataset::Session kept = dataset::LoadSession(dir / "edited" / kPreviousSessionFileName);
    EXPECT_EQ(kept.corrections, edited.corrections);
    EXPECT_EQ(kept.vo_feature_log, "") << "the kept session must not draw the new run's features";
    // Otherwise it is the file as it was, value for value (no round trip through Session).
    nlohmann::json replaced_doc = ReadJsonFile(dir / "edited" / kSessionFileName, "session");
    replaced_doc.erase("vo_feature_log");
    EXPECT_EQ(ReadJsonFile(dir / "edited" / kPreviousSessionFileName, "session"), replaced_doc);
    // A log elsewhere was not replaced: the kept session still names it.
    edited.vo_feature_log = (dir / "logs" / "elsewhere.bin").string();
    dataset::SaveSession(edited, dir / "edited" / kSessionFileName);
    PrepareToReplace(again, dir / "edited");
    EXPECT_EQ(dataset::LoadSession(dir / "edited" / kPreviousSessionFileName).vo_feature_log, edited.vo_feature_log);
    // A field of the wrong type in the replaced file is no reason to fail after the VO run.
    nlohmann::json odd = ReadJsonFile(dir / "edited" / kSessionFileName, "session");
    odd["vo_feature_log"] = nullptr;
    WriteFileAtomic(dir / "edited" / kSessionFileName, odd.dump());
    EXPECT_NO_THROW(PrepareToReplace(again, dir / "edited"));
    ASSERT_FALSE(again.warnings.empty());
    const std::string kept_as = "output: the session this replaced had 1 label correction; it is kept as " +
                                (dir / "edited" / kPreviousSessionFileName).string();
    EXPECT_EQ(again.warnings.front(), kept_as) << "the first replacement: nothing kept before";
    // Each later one over edited work moved the backup before it aside, numbered.
    EXPECT_EQ(again.warnings.back(), kept_as + "; the one kept before, with 1 label correction, is now " +
                                         (dir / "edited" / "session.previous.3.json").string());
    EXPECT_TRUE(fs::exists(dir / "edited" / "session.previous.2.json"));
    dataset::Session unedited = session;
    PrepareToReplace(unedited, dir / "out");
    EXPECT_EQ(unedited.warnings, session.warnings) << "nothing a person made is lost: no warning";
    // A second run over the unedited result never replaces the backup of the edits...
    dataset::SaveSession(session, dir / "edited" / kSessionFileName);
    dataset::Session third = session;
    PrepareToReplace(third, dir / "edited");
    EXPECT_EQ(dataset::LoadSession(dir / "edited" / kPreviousSessionFileName).corrections, edited.corrections);
    // ...and a run over newly edited work moves it aside rather than over it.
    dataset::Session edited_again = session;
    edited_again.corrections.push_back({{50, 60}, motion::Action{motion::Linear::kStop, motion::Angular::kLeft}});
    dataset::SaveSession(edited_again, dir / "edited" / kSessionFileName);
    dataset::Session fourth = session;
    PrepareToReplace(fourth, dir / "edited");
    EXPECT_EQ(dataset::LoadSession(dir / "edited" / kPreviousSessionFileName).corrections, edited_again.corrections);
    EXPECT_EQ(dataset::LoadSession(dir / "edited" / "session.previous.4.json").corrections, edited.corrections);
    ASSERT_FALSE(fourth.warnings.empty());
    EXPECT_NE(fourth.warnings.back().find("is now " + (dir / "edited" / "session.previous.4.json").string()),
              std::string::npos)
        << fourth.warnings.back();
    EXPECT_EQ(PreviousSessionPath("a/walk.session.json"), fs::path("a/walk.session.previous.json"));
  }
  // A session from before ids is told by its video, as before.
  dataset::Session without_id = session;
  without_id.id.clear();
  EXPECT_NO_THROW(ExportSession(without_id, dir / "episodes", other_tum));
  EXPECT_EQ(ReadExportManifest(dir / "episodes")->session_id, session.id) << "the folder keeps its session's id";
  dataset::Session split = session;
  split.episodes = dataset::SplitEpisode(split, "ep000", 90);
  // Exporting the folder and TUM formats of the new cut leaves the HDF5 file
  // of the old one: said before the export, and after it.
  const std::string old_cut = "hdf5/episode_0.hdf5 holds ep000 as frames 0-" +
                              std::to_string(session.episodes[0].range.end - 1) + ", now 0-89";
  for (int when = 0; when < 2; ++when) {
    const std::vector<std::string> warnings = ExportWarnings(split, replace, dir / "episodes");
    ASSERT_FALSE(warnings.empty());
    EXPECT_NE(warnings.back().find(old_cut), std::string::npos) << warnings.back();
    EXPECT_EQ(warnings.back().find("folder/"), std::string::npos) << "the folder format is exported now";
    if (when == 0) ExportSession(split, dir / "episodes", replace);
  }
  EXPECT_TRUE(fs::exists(dir / "episodes" / "folder" / "ep001" / "actions.csv"));
  EXPECT_TRUE(fs::exists(dir / "episodes" / "tum" / "ep001.tum"));
  // The first episode removed, the second's HDF5 file is named episode_0 (by
  // its place), which the manifest read before the export still gives ep000:
  // the export of ep001 alone rewrites that file, which is not said to hold a
  // removed episode.
  ExportOptions hdf5_only = replace;
  hdf5_only.formats = {"hdf5"};
  ExportSession(split, dir / "renamed", hdf5_only);
  dataset::Session without_first = split;
  without_first.episodes.erase(without_first.episodes.begin());
  hdf5_only.episode_ids = {"ep001"};
  const std::vector<std::string> renamed = ExportWarnings(without_first, hdf5_only, dir / "renamed");
  for (const std::string& warning : renamed)
    EXPECT_EQ(warning.find("episode_0.hdf5 holds ep000"), std::string::npos) << warning;
  ASSERT_FALSE(renamed.empty());
  EXPECT_NE(renamed.back().find("hdf5/episode_1.hdf5 holds ep001, written now as hdf5/episode_0.hdf5"),
            std::string::npos)
      << renamed.back();
  // Merged back (ep001 gone), an export of some formats or episodes leaves
  // ep001's files: said (they had stayed in silence).
  ExportOptions tum_of_ep000 = other_tum;
  tum_of_ep000.episode_ids = {"ep000"};
  const std::vector<std::string> gone = ExportWarnings(session, tum_of_ep000, dir / "episodes");
  ASSERT_FALSE(gone.empty());
  EXPECT_NE(gone.back().find("folder/ep001 holds ep001, an episode the session no longer has"), std::string::npos)
      << gone.back();
  for (const std::string& warning : ExportWarnings(session, replace, dir / "episodes"))
    EXPECT_EQ(warning.find("folder/ep001"), std::string::npos) << "exported whole, the folder format loses it";
  ExportSession(session, dir / "episodes", replace);
  EXPECT_FALSE(fs::exists(dir / "episodes" / "folder" / "ep001"));
  EXPECT_FALSE(fs::exists(dir / "episodes" / "tum" / "ep001.tum"));
  EXPECT_TRUE(fs::exists(dir / "episodes" / "folder" / "ep000" / "actions.csv"));
  EXPECT_TRUE(fs::exists(dir / "episodes" / "hdf5" / "episode_0.hdf5")) << "a format not exported again stays";
  EXPECT_EQ(ReadExportManifest(dir / "episodes")->files.at("folder"), std::vector<std::string>{"folder/ep000"});
  // The same session whose video moved (relocated in the studio) is still itself.
  dataset::Session moved = session;
  moved.source.path = (dir / "elsewhere" / fs::path(session.source.path).filename()).string();
  EXPECT_NO_THROW(ExportSession(moved, dir / "episodes", other_tum));

  // Exporting one episode of two keeps the other's files and numbers the
  // HDF5 file by the episode's place in the session.
  ExportOptions second_only;
  second_only.formats = {"hdf5"};
  second_only.episode_ids = {"ep001"};
  second_only.overwrite = true;
  ExportSession(split, dir / "episodes", second_only);
  EXPECT_EQ(ReadExportManifest(dir / "episodes")->files.at("hdf5"),
            (std::vector<std::string>{"hdf5/episode_0.hdf5", "hdf5/episode_1.hdf5"}));
  EXPECT_EQ(dataset::ReadAlohaEpisode(dir / "episodes" / "hdf5" / "episode_0.hdf5").num_samples, 180)
      << "ep000's file, untouched";
  // ep001 again at another rate would sit beside ep000's file at 30 Hz: said
  // (the folder had mixed rates in silence).
  {
    ExportOptions slower = second_only;
    slower.rate_hz = 10;
    const std::vector<std::string> mixed = ExportWarnings(split, slower, dir / "episodes");
    EXPECT_EQ(std::count(mixed.begin(), mixed.end(),
                         "hdf5/ would hold episodes sampled at 10 Hz (this export) beside others "
                         "(hdf5/episode_0.hdf5 at 30 Hz): one step would span another time in each; export "
                         "every episode at one rate"),
              1);
    for (const std::string& w : ExportWarnings(split, second_only, dir / "episodes"))
      EXPECT_EQ(w.find("sampled at"), std::string::npos) << "the same rate: " << w;
    slower.episode_ids.clear();
    for (const std::string& w : ExportWarnings(split, slower, dir / "episodes"))
      EXPECT_EQ(w.find("sampled at"), std::string::npos) << "all episodes at the new rate: " << w;
  }
  // Killed once its HDF5 files were in place (the manifest then as the kill
  // leaves it): those files keep their rate, so ep001 again at another rate
  // is said to mix rates. The plan had named the files alone, and the next
  // export adopted them without their rate, in silence.
  {
    const fs::path killed = dir / "killed";
    ExportOptions both;
    both.formats = {"hdf5", "folder"};
    both.rate_hz = 15;
    std::string manifest_at_kill;
    std::atomic<bool> cancel{false};
    const Progress kill_during_folder{[&](std::string_view stage, int64_t, int64_t) {
                                        if (stage != "folder" || cancel) return;
                                        manifest_at_kill = ReadFileBytes(killed / kExportManifestName, "manifest");
                                        cancel = true;
                                      },
                                      &cancel};
    EXPECT_THROW(ExportSession(split, killed, both, kill_during_folder), Cancelled);
    ASSERT_FALSE(manifest_at_kill.empty());
    WriteFileAtomic(killed / kExportManifestName, manifest_at_kill);
    ExportOptions again = second_only;  // hdf5, ep001, overwrite
    again.rate_hz = 30;
    const std::vector<std::string> warnings = ExportWarnings(split, again, killed);
    EXPECT_EQ(std::count(warnings.begin(), warnings.end(),
                         "hdf5/ would hold episodes sampled at 30 Hz (this export) beside others "
                         "(hdf5/episode_0.hdf5 at 15 Hz): one step would span another time in each; export "
                         "every episode at one rate"),
              1);
    // Rewritten at 30 Hz and killed again once the HDF5 files were replaced:
    // the manifest gives them their new rate (it had kept the old one).
    both.overwrite = true;
    ExportSession(split, killed, both);  // a whole export at 15 Hz first
    both.rate_hz = 30;
    cancel = false;
    manifest_at_kill.clear();
    EXPECT_THROW(ExportSession(split, killed, both, kill_during_folder), Cancelled);
    const nlohmann::json at_kill = nlohmann::json::parse(manifest_at_kill);
    EXPECT_EQ(at_kill["rates"]["hdf5/episode_0.hdf5"], 30.0) << at_kill.dump();
    EXPECT_EQ(at_kill["rates"]["folder/ep000"], 15.0) << "not replaced yet when killed";
  }
  // The manifest says which episode each entry holds: HDF5 files are numbered
  // by position, so once ep000 is split again its second part, ep002, is
  // episode_1.hdf5, the file that had held ep001.
  {
    const ExportManifest m = *ReadExportManifest(dir / "episodes");
    EXPECT_EQ(m.episode_of.at("hdf5/episode_0.hdf5"), "ep000");
    EXPECT_EQ(m.episode_of.at("hdf5/episode_1.hdf5"), "ep001");
    EXPECT_EQ(m.episode_of.at("folder/ep000"), "ep000");
    EXPECT_EQ(m.episode_of.count("folder/ep001"), 0u) << "its folder was removed with the merge";
    // Exporting ep002 alone would put it in episode_1.hdf5 and leave ep001
    // without an HDF5 file: refused, even with --overwrite, and nothing written.
    dataset::Session split_again = split;
    split_again.episodes = dataset::SplitEpisode(split_again, "ep000", 45);
    ExportOptions third_part = second_only;
    third_part.episode_ids = {"ep002"};
    const std::string refused = ErrorOf([&] { ExportSession(split_again, dir / "episodes", third_part); });
    EXPECT_NE(refused.find("episode_1.hdf5: holds episode ep001, which exporting ep002 would replace"),
              std::string::npos)
        << refused;
    EXPECT_EQ(dataset::ReadAlohaEpisode(dir / "episodes" / "hdf5" / "episode_1.hdf5").egonav_episode_id, "ep001");
    // With ep001 in the export too, ep001 moves on to episode_2.hdf5.
    third_part.episode_ids = {"ep002", "ep001"};
    ExportSession(split_again, dir / "episodes", third_part);
    const ExportManifest after = *ReadExportManifest(dir / "episodes");
    EXPECT_EQ(after.episode_of.at("hdf5/episode_1.hdf5"), "ep002");
    EXPECT_EQ(after.episode_of.at("hdf5/episode_2.hdf5"), "ep001");
    // A manifest from before the map: what each entry holds is filled in,
    // from the names and the HDF5 files' own ids.
    nlohmann::json old = ReadJsonFile(dir / "episodes" / kExportManifestName, "manifest");
    old.erase("episodes");
    WriteFileAtomic(dir / "episodes" / kExportManifestName, old.dump());
    ExportSession(split_again, dir / "episodes", other_tum);
    const ExportManifest filled = *ReadExportManifest(dir / "episodes");
    EXPECT_EQ(filled.episode_of.at("hdf5/episode_0.hdf5"), "ep000");
    EXPECT_EQ(filled.episode_of.at("hdf5/episode_2.hdf5"), "ep001");
    EXPECT_EQ(filled.episode_of.at("folder/ep000"), "ep000");
    EXPECT_EQ(filled.episode_of.at("tum/ep002.tum"), "ep002");
    size_t entries = 0;
    for (const auto& [format, list] : filled.files) entries += list.size();
    EXPECT_EQ(filled.episode_of.size(), entries) << "every entry says what it holds";

    // Merged back (ep002 gone), ep001 exported alone is episode_1.hdf5 again:
    // its old file, episode_2.hdf5, would be a second copy and is removed.
    ExportOptions merged_back = second_only;  // hdf5, ep001, overwrite
    ExportSession(split, dir / "episodes", merged_back);
    const ExportManifest merged = *ReadExportManifest(dir / "episodes");
    EXPECT_EQ(merged.episode_of.at("hdf5/episode_1.hdf5"), "ep001");
    EXPECT_FALSE(fs::exists(dir / "episodes" / "hdf5" / "episode_2.hdf5"));
    EXPECT_EQ(merged.episode_of.count("hdf5/episode_2.hdf5"), 0u);
  }

  // Robot-collected episodes put beside ours for co-training are never
  // replaced, --overwrite or not: the manifest does not list them.
  {
    const fs::path mixed = dir / "mixed";
    fs::create_directories(mixed / "hdf5");
    WriteFileAtomic(mixed / "hdf5" / "episode_0.hdf5", "a robot's recording");
    ExportOptions hdf5_only;
    hdf5_only.formats = {"hdf5"};
    EXPECT_NE(ErrorOf([&] { ExportSession(session, mixed, hdf5_only); })
                  .find("holds files no export of this session wrote (episode_0.hdf5), episode_0.hdf5 among them, "
                        "a name this export writes"),
              std::string::npos)
        << "not the hint that --overwrite would add beside it";
    hdf5_only.overwrite = true;
    EXPECT_NE(ErrorOf([&] { ExportSession(session, mixed, hdf5_only); })
                  .find("episode_0.hdf5: was not written by an export of this session"),
              std::string::npos);
    EXPECT_EQ(ReadFileBytes(mixed / "hdf5" / "episode_0.hdf5", "robot"), "a robot's recording");
    fs::rename(mixed / "hdf5" / "episode_0.hdf5", mixed / "hdf5" / "episode_7.hdf5");
    ExportOptions asked_first = hdf5_only;
    asked_first.overwrite = false;
    EXPECT_NE(ErrorOf([&] { ExportSession(session, mixed, asked_first); })
                  .find("(episode_7.hdf5); --overwrite adds this session's episodes beside them"),
              std::string::npos);
    ExportSession(session, mixed, hdf5_only);  // beside it
    EXPECT_EQ(ReadFileBytes(mixed / "hdf5" / "episode_7.hdf5", "robot"), "a robot's recording");
    EXPECT_EQ(dataset::ReadAlohaEpisode(mixed / "hdf5" / "episode_0.hdf5").egonav_episode_id, "ep000");
    // A robot's file copied over one the manifest lists is not replaced either.
    fs::copy_file(mixed / "hdf5" / "episode_7.hdf5", mixed / "hdf5" / "episode_0.hdf5",
                  fs::copy_options::overwrite_existing);
    EXPECT_NE(ErrorOf([&] { ExportSession(session, mixed, hdf5_only); })
                  .find("episode_0.hdf5: is not an episode file egonav wrote"),
              std::string::npos);
    EXPECT_EQ(ReadFileBytes(mixed / "hdf5" / "episode_0.hdf5", "robot"), "a robot's recording");
    fs::remove(mixed / "hdf5" / "episode_0.hdf5");
    WriteExportManifest(mixed, *ReadExportManifest(mixed));  // as read: without the file gone
    // An export that fails before writing anything leaves the manifest as it was
    // (while it runs, the manifest lists what it is about to write).
    const std::string manifest_before = ReadFileBytes(mixed / kExportManifestName, "manifest");
    dataset::Session no_instruction = session;
    no_instruction.episodes[0].instruction = "   ";  // blank is none
    EXPECT_NE(ErrorOf([&] { ExportSession(no_instruction, mixed, hdf5_only); }).find("episode has no instruction"),
              std::string::npos);
    EXPECT_EQ(ReadFileBytes(mixed / kExportManifestName, "manifest"), manifest_before);
    // An export killed part-way had left its plan listed as files never
    // written: what it was writing is read as the folder's where it exists
    // (a format it finished), and forgotten where it does not; so are files gone since.
    {
      nlohmann::json killed = nlohmann::json::parse(manifest_before);
      killed["writing"] = {{"hdf5", {"hdf5/episode_1.hdf5"}}, {"tum", {"tum/ep000.tum"}}};
      fs::create_directories(mixed / "tum");
      WriteFileAtomic(mixed / "tum" / "ep000.tum", "");
      WriteFileAtomic(mixed / kExportManifestName, killed.dump());
      const ExportManifest read = *ReadExportManifest(mixed);
      EXPECT_EQ(read.files, (std::map<std::string, std::vector<std::string>>{{"tum", {"tum/ep000.tum"}}}));
      EXPECT_TRUE(read.episode_of.empty()) << "nothing listed of files never written or gone";
      fs::remove_all(mixed / "tum");
      WriteFileAtomic(mixed / kExportManifestName, manifest_before);
    }
    // A format's folder that is a file is refused before any format is written.
    fs::create_directories(dir / "blocked");
    WriteFileAtomic(dir / "blocked" / "tum", "not a folder");
    ExportOptions with_tum = hdf5_only;
    with_tum.formats = {"hdf5", "tum"};
    EXPECT_NE(ErrorOf([&] { ExportSession(session, dir / "blocked", with_tum); })
                  .find("tum: exists and is not a folder; nothing was written"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "blocked" / "hdf5"));
  }

  // A manifest whose entries point outside its format's folder is refused
  // and nothing is removed.
  WriteFileAtomic(dir / "outside.txt", "the user's");
  WriteFileAtomic(dir / "episodes" / kExportManifestName,
                  nlohmann::json{{"egonav_export", 1},
                                 {"session_video", session.source.path},
                                 {"frame_count", session.frames.size()},
                                 {"files", {{"tum", {"tum/../../outside.txt"}}}}}
                      .dump());
  EXPECT_NE(ErrorOf([&] { ExportSession(session, dir / "episodes", other_tum); }).find("not a manifest egonav wrote"),
            std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "outside.txt"));
  // Exports that fail leave no folder behind: an unknown episode, a video
  // that is not there, and a failure after the output folder was made (the
  // HDF5 export's folder is a file).
  ExportOptions unknown_episode;
  unknown_episode.formats = {"tum"};
  unknown_episode.episode_ids = {"ep999"};
  EXPECT_NE(ErrorOf([&] { ExportSession(session, dir / "failed1", unknown_episode); })
                .find("ep999: no such episode in the session (it has ep000)"),
            std::string::npos);
  EXPECT_EQ(ParseFormats("HDF5, tum"), (std::set<std::string>{"hdf5", "tum"})) << "case and spaces forgiven";
  EXPECT_FALSE(fs::exists(dir / "failed1"));
  ExportOptions moved_video;
  moved_video.video_override = (dir / "nowhere.mp4").string();
  EXPECT_THROW(ExportSession(session, dir / "failed2", moved_video), Error);
  EXPECT_FALSE(fs::exists(dir / "failed2"));
  ExportOptions blocked;
  blocked.formats = {"hdf5"};
  fs::create_directories(dir / "failed3" / "keep");
  std::ofstream(dir / "failed3" / "hdf5") << "a file where the folder goes";
  EXPECT_THROW(ExportSession(session, dir / "failed3", blocked), Error);
  EXPECT_TRUE(fs::exists(dir / "failed3" / "keep")) << "the user's folder and its contents stay";
  ExportOptions junk_video;
  WriteFileAtomic(dir / "junk.mp4", std::string(4096, 'x'));
  junk_video.video_override = (dir / "junk.mp4").string();
  dataset::Session unrecorded = session;  // from before fingerprints: the video is opened, and fails
  unrecorded.source.fingerprint.clear();
  EXPECT_THROW(ExportSession(unrecorded, dir / "failed4", junk_video), Error);
  EXPECT_FALSE(fs::exists(dir / "failed4")) << "made, then the video failed to open: removed again";

  // The video is known by its contents, not its name or length: a copy
  // elsewhere is the same video, a file of the same size that differs is
  // another one, whose frames would be exported under these labels.
  ASSERT_FALSE(session.source.fingerprint.empty());
  fs::copy_file(session.source.path, dir / "copy.mp4");
  EXPECT_EQ(LocateSourceVideo(session, (dir / "copy.mp4").string()), dir / "copy.mp4");
  std::string bytes = ReadFileBytes(dir / "copy.mp4", "video");
  bytes[bytes.size() / 2 < (1u << 20) ? bytes.size() / 2 : 1000] ^= 0x55;
  WriteFileAtomic(dir / "other.mp4", bytes);
  EXPECT_NE(ErrorOf([&] { LocateSourceVideo(session, (dir / "other.mp4").string()); })
                .find("other.mp4: is not the video this session was made from"),
            std::string::npos);

  // A remuxed copy (other bytes, the same frames) is refused unless the user
  // says it is the same recording; then what can be checked must agree.
  const std::string remuxed = (dir / "remuxed.mkv").string(), cut = (dir / "cut.mp4").string();
  ASSERT_EQ(std::system(("ffmpeg -loglevel error -y -i '" + session.source.path + "' -c copy '" + remuxed + "'").c_str()), 0);
  ASSERT_EQ(std::system(("ffmpeg -loglevel error -y -i '" + session.source.path + "' -c copy -frames:v 20 '" + cut + "'").c_str()),
            0);
  EXPECT_NE(ErrorOf([&] { LocateSourceVideo(session, remuxed); })
                .find("(a remuxed or re-encoded copy of the same recording: add --same-recording)"),
            std::string::npos);
  EXPECT_EQ(LocateSourceVideo(session, remuxed, /*same_recording=*/true), remuxed);
  EXPECT_NE(ErrorOf([&] { LocateSourceVideo(session, cut, true); })
                .find("cut.mp4: is not the recording processed as " + session.source.path + ": frame count " +
                      std::to_string(session.source.frame_count) + " (this file: 20)"),
            std::string::npos);
  ExportOptions from_remux;
  from_remux.formats = {"folder"};
  from_remux.video_override = remuxed;
  EXPECT_THROW(ExportSession(session, dir / "from_remux", from_remux), Error);
  from_remux.same_recording = true;
  ExportSession(session, dir / "from_remux", from_remux);
  EXPECT_TRUE(fs::exists(dir / "from_remux" / "folder" / session.episodes[0].id / "episode.json"));
}

// "The same recording" is checked on the picture where the session kept
// thumbnails of its frames: a re-encode passes, another walk of the same
// size and length (which the metadata cannot tell apart) is refused.
TEST(Pipeline, SameRecordingIsCheckedOnThePicture) {
  TempDir dir;
  const fs::path walk = testing::SmallWalk(dir.path());
  const dataset::Session session = ProcessVideo(walk / "video.mp4", DefaultOptions());
  const video::ContentSignature& content = session.source.content;
  ASSERT_EQ(content.width, 16);
  EXPECT_EQ(content.height, 9);
  ASSERT_EQ(content.samples.size(), 6u) << "one every 30 frames of 180";
  EXPECT_EQ(content.samples.back().frame, 150);

  const std::string ffmpeg = "ffmpeg -loglevel error -y -i '" + (walk / "video.mp4").string() + "' ";
  const std::string reencoded = (dir / "reencoded.mp4").string(), remuxed = (dir / "remuxed.mkv").string();
  ASSERT_EQ(std::system((ffmpeg + "-c:v libx264 -crf 35 -preset veryfast '" + reencoded + "'").c_str()), 0);
  ASSERT_EQ(std::system((ffmpeg + "-c copy '" + remuxed + "'").c_str()), 0);
  video::VideoReadOptions read{.resize_width_px = session.camera.width, .grayscale = true};
  EXPECT_EQ(video::CompareContent(content, *video::OpenFrameSource(remuxed, read)).worst_difference, 0.0)
      << "a remux decodes to the same pixels";
  const video::ContentMatch reencode = video::CompareContent(content, *video::OpenFrameSource(reencoded, read));
  EXPECT_EQ(reencode.compared, 6);
  EXPECT_LT(reencode.worst_difference, 3.0) << "crf 35 is rougher than any phone";
  EXPECT_EQ(LocateSourceVideo(session, reencoded, /*same_recording=*/true), reencoded);
  // Made brighter, it is the same picture; one frame added at its start, every
  // label would land on the frame before its own.
  const std::string brighter = (dir / "brighter.mp4").string(), padded = (dir / "padded.mp4").string();
  ASSERT_EQ(std::system((ffmpeg + "-vf eq=brightness=0.06 -c:v libx264 -crf 20 '" + brighter + "'").c_str()), 0);
  ASSERT_EQ(std::system((ffmpeg + "-vf tpad=start=1:start_mode=clone -c:v libx264 -crf 20 '" + padded + "'").c_str()),
            0);
  EXPECT_EQ(LocateSourceVideo(session, brighter, true), brighter);
  const std::string padded_error = ErrorOf([&] { LocateSourceVideo(session, padded, true); });
  EXPECT_NE(padded_error.find("(1 frame added before it)"), std::string::npos) << padded_error;

  // Another walk: the same room, size, rate and length, another path.
  sim::SimOptions other = testing::SmallWalkOptions();
  other.seed = 6;
  other.script = {{sim::Intent::kWalk, 3.0}, {sim::Intent::kTurnRight, 1.5}, {sim::Intent::kWalk, 1.5}};
  sim::SimulateWalk(other, dir / "other", {});
  const std::string other_video = (dir / "other" / "video.mp4").string();
  const video::ContentMatch another = video::CompareContent(content, *video::OpenFrameSource(other_video, read));
  EXPECT_GT(another.worst_difference, 3 * video::kSamePictureMaxDifference);
  EXPECT_NE(ErrorOf([&] { LocateSourceVideo(session, other_video, true); })
                .find("is not the recording processed as " + session.source.path + ": the picture: frame "),
            std::string::npos);
  dataset::Session older = session;  // from before schema 5: the metadata alone, which agrees
  older.source.content = {};
  EXPECT_EQ(LocateSourceVideo(older, other_video, true), other_video);

  // A phone's rotated video re-encoded: ffmpeg turns the frames upright and
  // drops the rotation tag; the picture is the same (the tag had been compared).
  const std::string rotated = (dir / "rotated.mp4").string(), upright = (dir / "upright.mp4").string();
  ASSERT_EQ(std::system((ffmpeg + "-c copy -metadata:s:v:0 rotate=90 '" + rotated + "'").c_str()), 0);
  const dataset::Session of_rotated = ProcessVideo(rotated, DefaultOptions());
  ASSERT_EQ(of_rotated.source.rotation_deg, 270) << "the tag is read (clockwise)";
  ASSERT_EQ(std::system(("ffmpeg -loglevel error -y -i '" + rotated + "' -c:v libx264 -crf 23 '" + upright + "'").c_str()),
            0);
  EXPECT_EQ(video::OpenFrameSource(upright)->Info().rotation_deg, 0);
  EXPECT_EQ(LocateSourceVideo(of_rotated, upright, true), upright);

  // A folder of images where a video file was processed is another input,
  // whatever frames it holds: refused, same recording or not.
  fs::create_directories(dir / "frames");
  ASSERT_EQ(std::system((ffmpeg + "'" + (dir / "frames").string() + "/%04d.png'").c_str()), 0);
  EXPECT_NE(ErrorOf([&] { LocateSourceVideo(session, (dir / "frames").string(), true); })
                .find("is a folder of images, not the video file this session was made from"),
            std::string::npos);
  // A session made from that folder has no fingerprint: it is known by its
  // picture, and another recording does not pass for it (any had).
  ProcessOptions folder_options = DefaultOptions();
  folder_options.folder_fps = 30;
  const dataset::Session from_folder = ProcessVideo(dir / "frames", folder_options);
  // Numbered frames carry no times: the rate they were read at is said,
  // unless someone named it (--folder-fps).
  const auto says_rate = [](const dataset::Session& s) {
    return std::any_of(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
      return w.find("numbered images carry no times: read as 30 fps, the default (egonav process --folder-fps)") != std::string::npos;
    });
  };
  EXPECT_TRUE(says_rate(from_folder)) << ::testing::PrintToString(from_folder.warnings);
  folder_options.folder_fps_assumed = false;
  EXPECT_FALSE(says_rate(ProcessVideo(dir / "frames", folder_options)));
  ASSERT_TRUE(from_folder.source.fingerprint.empty());
  ASSERT_FALSE(from_folder.source.content.empty());
  EXPECT_EQ(LocateSourceVideo(from_folder, ""), dir / "frames");
  EXPECT_NE(ErrorOf([&] { LocateSourceVideo(from_folder, other_video); }).find("the picture: frame "),
            std::string::npos);
}

// Spread (standard deviation of the log, after removing its median) of each
// keyframe interval's speed proxy against the camera's true mean speed over
// the interval, for intervals walking faster than 0.3 m/s.
double SpeedProxyLogSpread(const dataset::Session& session, const std::vector<geometry::TimedPose>& truth) {
  std::vector<double> errors;
  const auto& frames = session.frames;
  for (size_t b = 1; b < frames.size();) {
    const double rate = frames[b].motion.parallax_rate_px_s;
    size_t e = b + 1;
    while (e < frames.size() && frames[e].motion.parallax_rate_px_s == rate) ++e;
    if (rate > 0 && frames[b].motion.translation_valid) {
      const auto& p0 = truth[b - 1].world_from_cam.translation();
      const auto& p1 = truth[e - 1].world_from_cam.translation();
      const double speed = (p1 - p0).norm() / (truth[e - 1].t_s - truth[b - 1].t_s);
      if (speed > 0.3) errors.push_back(std::log(rate / speed));
    }
    b = e;
  }
  EXPECT_GE(errors.size(), 8u);
  std::vector<double> sorted = errors;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  double sq = 0;
  for (double x : errors) sq += (x - median) * (x - median);
  return std::sqrt(sq / errors.size());
}

// The scale chain makes the speed proxy follow the true walking speed more
// closely than each interval's own parallax rate does.
TEST(Pipeline, ScaleChainMakesTheSpeedProxyTrackTheWalkingSpeed) {
  TempDir dir;
  fs::path walk = testing::SmallWalk(dir.path());
  const auto truth = geometry::ReadTum(walk / "groundtruth.tum");
  ProcessOptions options = DefaultOptions();
  ASSERT_TRUE(options.vo.speed_chain);
  const double with_floor = SpeedProxyLogSpread(ProcessVideo(walk / "video.mp4", options), truth);
  options.vo.speed_floor = false;
  const double chained = SpeedProxyLogSpread(ProcessVideo(walk / "video.mp4", options), truth);
  options.vo.speed_chain = false;
  const double per_interval = SpeedProxyLogSpread(ProcessVideo(walk / "video.mp4", options), truth);
  // Measured: 0.074 chained, 0.121 per interval (0.060 / 0.124 before E was
  // polished on its inliers); with the floor speeds 0.090 on this short walk
  // (0.205 -> 0.171 over the 30 s walks: VoOptions::speed_floor).
  EXPECT_LT(chained, 0.7 * per_interval) << "chained " << chained << ", per interval " << per_interval;
  EXPECT_LT(chained, 0.09);
  EXPECT_LT(with_floor, 0.8 * per_interval) << "with the floor " << with_floor;
}

// A run that fails while writing its outputs over an earlier run's (a disk
// filling up) leaves the earlier run's three files as they were: it had left
// its own diagnostics and trajectory beside the earlier session, a folder that
// still read as finished.
TEST(Pipeline, AFailedOverwriteLeavesTheEarlierOutputWhole) {
  TempDir dir;
  fs::path walk = testing::SmallWalk(dir.path());
  ProcessOptions options = DefaultOptions();
  options.max_frames = 30;
  const dataset::Session session = ProcessVideo(walk / "video.mp4", options);
  WriteProcessOutputs(session, dir / "out", false);
  auto bytes = [&](const char* name) { return ReadFileBytes(dir / "out" / name, "output"); };
  const std::string diagnostics = bytes("diagnostics.csv"), trajectory = bytes("trajectory.tum"),
                    saved = bytes(kSessionFileName);
  dataset::Session later = session;
  later.frames.resize(20);                    // other diagnostics and trajectory
  later.source.path = "walk\xff\xfe.mp4";   // not UTF-8: the session file cannot be written
  const std::string error = egonav::testing::ErrorOf([&] { WriteProcessOutputs(later, dir / "out", true); });
  EXPECT_NE(error.find((dir / "out" / kSessionFileName).string() + ": "), std::string::npos) << error;
  EXPECT_EQ(error.find(".tmp."), std::string::npos) << "named by its temporary file: " << error;
  EXPECT_EQ(bytes("diagnostics.csv"), diagnostics);
  EXPECT_EQ(bytes("trajectory.tum"), trajectory);
  EXPECT_EQ(bytes(kSessionFileName), saved);
  for (const auto& entry : fs::directory_iterator(dir / "out"))
    EXPECT_NE(entry.path().filename().string()[0], '.') << "left behind: " << entry.path();
}

// The feature log holds every measured frame; the session finds it again
// after its folder moves; a cancelled run leaves none.
TEST(Pipeline, FeatureLogTravelsWithTheSessionFolder) {
  TempDir dir;
  fs::path walk = testing::SmallWalk(dir.path());
  ProcessOptions options = DefaultOptions();
  options.max_frames = 60;
  fs::create_directories(dir / "out");
  options.feature_log_path = FeatureLogPathFor(dir / "out" / kSessionFileName);
  EXPECT_EQ(options.feature_log_path, dir / "out" / "session.vo_features.bin");
  dataset::Session session = ProcessVideo(walk / "video.mp4", options);
  EXPECT_EQ(session.vo_feature_log, fs::absolute(options.feature_log_path).lexically_normal().string());
  WriteProcessOutputs(session, dir / "out", false);
  EXPECT_NE(ReadFileBytes(dir / "out" / kSessionFileName, "session").find("\"vo_feature_log\": \"session.vo_features.bin\""),
            std::string::npos)
      << "a log beside the session is written relative to it";

  fs::copy(dir / "out", dir / "moved", fs::copy_options::recursive);
  fs::remove_all(dir / "out");
  dataset::Session moved = dataset::LoadSession(dir / "moved" / kSessionFileName);
  EXPECT_EQ(moved.vo_feature_log, (dir / "moved" / "session.vo_features.bin").lexically_normal().string());
  vo::FeatureLogReader log(moved.vo_feature_log);
  size_t measured = 0;
  for (const auto& f : moved.frames) measured += f.vo.measured;
  EXPECT_EQ(log.RecordCount(), measured);
  EXPECT_EQ(log.Footer().at("frame_count"), 60);
  EXPECT_EQ(log.Footer().at("camera_width"), moved.camera.width);

  // A log that cannot be written costs the log, not the VO run: a warning says so.
  options.feature_log_path = dir / "no_such_folder" / "session.vo_features.bin";
  dataset::Session without = ProcessVideo(walk / "video.mp4", options);
  EXPECT_TRUE(without.vo_feature_log.empty());
  ASSERT_FALSE(without.warnings.empty());
  EXPECT_NE(without.warnings.back().find("no VO feature log"), std::string::npos) << without.warnings.back();
  EXPECT_NE(without.warnings.back().find("no_such_folder"), std::string::npos) << without.warnings.back();

  std::atomic<bool> cancel{true};
  options.feature_log_path = dir / "cancelled" / "session.vo_features.bin";
  fs::create_directories(dir / "cancelled");
  EXPECT_THROW(ProcessVideo(walk / "video.mp4", options, Progress{nullptr, &cancel}), Cancelled);
  EXPECT_TRUE(fs::is_empty(dir / "cancelled"));
}

TEST(Pipeline, VideoWithNoMotionIsAClearError) {
  TempDir dir;
  fs::path video = testing::StaticVideo(dir / "still.avi");
  std::string message = ErrorOf([&] { ProcessVideo(video, DefaultOptions()); });
  EXPECT_NE(message.find("still.avi"), std::string::npos) << message;
  EXPECT_NE(message.find("no camera motion"), std::string::npos) << message;

  ProcessOptions keep = DefaultOptions();
  keep.allow_no_motion = true;
  dataset::Session session = ProcessVideo(video, keep);
  for (motion::Action a : session.FinalActions()) EXPECT_EQ(a.linear, motion::Linear::kStop);
}

// process prints (and --json gives) the mounting the labels rest on.
TEST(Pipeline, SummarySaysTheCameraMounting) {
  dataset::Session session;
  session.mounting = {0.2, -0.05, true};
  const nlohmann::json j = SessionSummary(session);
  EXPECT_NEAR(j["mounting"]["pitch_down_deg"].get<double>(), 11.459, 1e-3);
  EXPECT_NEAR(j["mounting"]["roll_deg"].get<double>(), -2.865, 1e-3);
  EXPECT_EQ(j["mounting"]["estimated"], true);
  EXPECT_NE(FormatSummary(j).find("camera mounting: pitch 11.5 deg down, roll -2.9 deg (+ = right side down), "
                                  "estimated from the trajectory"),
            std::string::npos)
      << FormatSummary(j);
  session.mounting.estimated = false;  // asked for, none found
  EXPECT_NE(FormatSummary(SessionSummary(session)).find("not estimated: level assumed"), std::string::npos);
  session.motion.estimate_mounting = false;
  EXPECT_NE(FormatSummary(SessionSummary(session)).find("as the preset gives it"), std::string::npos);
  EXPECT_EQ(SessionSummary(session)["mounting"]["source"], "preset");
}

// A stall while recording: from frame 30 on, every frame is shown 1 s later
// than the rate says. The session says where, and the other frames' steps
// are no jump.
TEST(Pipeline, AJumpInTheFrameTimesIsWarnedAbout) {
  TempDir dir;
  const fs::path still = testing::StaticVideo(dir / "still.avi", 60);
  const fs::path stalled = dir / "stalled.mp4";
  ASSERT_EQ(std::system(("ffmpeg -loglevel error -y -i '" + still.string() +
                         "' -vf \"setpts='PTS+gte(N,30)*1/TB'\" -fps_mode passthrough -c:v mjpeg -q:v 3 '" +
                         stalled.string() + "'")
                            .c_str()),
            0);
  ProcessOptions keep = DefaultOptions();
  keep.allow_no_motion = true;
  const auto has_jump = [](const dataset::Session& s) {
    return std::count_if(s.warnings.begin(), s.warnings.end(), [](const std::string& w) {
      return w.find("the frame times jump 1 time (the largest a step of 1.03 s between frames, to frame 30 at 2.00 s)") !=
             std::string::npos;
    });
  };
  EXPECT_EQ(has_jump(ProcessVideo(stalled, keep)), 1);
  EXPECT_EQ(has_jump(ProcessVideo(still, keep)), 0);
}

// A video cut short with little left to see: the error says it was cut short
// (what the user can act on), not only that nothing moved.
TEST(Pipeline, TruncatedVideoWithNoMotionLeftSaysItIsTruncated) {
  TempDir dir;
  fs::path full = testing::StaticVideo(dir / "full.avi", 90);
  std::string bytes;
  {
    std::ifstream in(full, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  {
    std::ofstream out(dir / "cut.avi", std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 3));
  }
  std::string message = ErrorOf([&] { ProcessVideo(dir / "cut.avi", DefaultOptions()); });
  EXPECT_NE(message.find("cut.avi"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated or corrupt"), std::string::npos) << message;
  EXPECT_NE(message.find("of the 90 frames"), std::string::npos) << message;
  // The whole video, motionless, keeps the plain message.
  EXPECT_EQ(ErrorOf([&] { ProcessVideo(full, DefaultOptions()); }).find("truncated"), std::string::npos);
}

// Enlarging frames for VO adds only work: a width past the video's own runs
// VO at the video's width, and the session says so; an absurd width is an
// error before anything is decoded.
TEST(Pipeline, ProcessWidthNeverEnlargesFrames) {
  TempDir dir;
  ProcessOptions wide = DefaultOptions();
  wide.vo.process_width_px = 1280;
  wide.max_frames = 20;
  wide.allow_no_motion = true;
  const fs::path video = testing::SmallWalk(dir.path()) / "video.mp4";
  dataset::Session session = ProcessVideo(video, wide);
  EXPECT_EQ(session.camera.width, 640);
  EXPECT_EQ(session.vo.process_width_px, 0);
  wide.vo.process_width_px = 100000;
  EXPECT_NE(ErrorOf([&] { ProcessVideo(video, wide); }).find("process_width_px"),
            std::string::npos);
}

TEST(Pipeline, BadInputsNameTheFile) {
  TempDir dir;
  EXPECT_NE(ErrorOf([&] { ProcessVideo(dir / "missing.mp4", DefaultOptions()); }).find("missing.mp4"),
            std::string::npos);
  WriteFileAtomic(dir / "junk.mp4", std::string(4096, 'x'));
  EXPECT_NE(ErrorOf([&] { ProcessVideo(dir / "junk.mp4", DefaultOptions()); }).find("junk.mp4"),
            std::string::npos);
  WriteFileAtomic(dir / "empty.mp4", "");
  EXPECT_NE(ErrorOf([&] { ProcessVideo(dir / "empty.mp4", DefaultOptions()); }).find("empty.mp4"),
            std::string::npos);

  ProcessOptions with_calibration = DefaultOptions();
  WriteFileAtomic(dir / "cam.json", "{\"width\": 640, \"height\": \"360\"}");
  with_calibration.calibration_path = (dir / "cam.json").string();
  fs::path video = testing::StaticVideo(dir / "v.avi");
  std::string message = ErrorOf([&] { ProcessVideo(video, with_calibration); });
  EXPECT_NE(message.find("cam.json"), std::string::npos) << message;
  EXPECT_NE(message.find("height"), std::string::npos) << message;

  EXPECT_NE(ErrorOf([&] { LoadPreset("no_such_preset"); }).find("no_such_preset"), std::string::npos);
  ProcessOptions unknown = DefaultOptions();
  unknown.extractor.type = "brisk";
  EXPECT_NE(ErrorOf([&] { CreateExtractor(unknown); }).find("brisk"), std::string::npos);
}

// A preset file names every field, or a base preset and what it changes: a
// partial file would otherwise take the struct's defaults (the behaviour
// before each field existed) in silence.
TEST(Pipeline, PresetFilesNameEveryFieldOrABase) {
  TempDir dir;
  for (const std::string& name : BundledPresetNames()) EXPECT_NO_THROW(LoadPreset(name)) << name;
  WriteFileAtomic(dir / "partial.json", R"({"kalman_q": 0.001, "turn_threshold": 0.35})");
  const std::string partial = ErrorOf([&] { LoadPreset((dir / "partial.json").string()); });
  EXPECT_NE(partial.find((dir / "partial.json").string()), std::string::npos) << partial;
  // Every field but the two given and the descriptive name, notes and v_unit, the first five by name.
  const size_t lacking = motion::ToJson(motion::MotionOptions{}).size() - 2 - 3;
  EXPECT_NE(partial.find("lacks " + std::to_string(lacking) + " fields (backward_threshold, "), std::string::npos)
      << partial;
  EXPECT_NE(partial.find(" and " + std::to_string(lacking - 5) + " more)"), std::string::npos) << partial;
  EXPECT_NE(partial.find("\"base\": \"default\""), std::string::npos) << partial;

  WriteFileAtomic(dir / "quick.json", R"({"base": "head-worn", "kalman_q": 0.001})");
  motion::MotionOptions expected = LoadPreset("head-worn");
  expected.kalman_q = 0.001;
  expected.name = "quick";
  expected.notes = "preset 'head-worn' with kalman_q changed";  // the base's notes measured the base
  EXPECT_EQ(motion::ToJson(LoadPreset((dir / "quick.json").string())), motion::ToJson(expected));
  // A base file is found beside the preset; a cycle is an error, not a hang.
  WriteFileAtomic(dir / "quicker.json", R"({"base": "quick.json", "turn_threshold": 0.45})");
  expected.turn_threshold = 0.45;
  expected.name = "quicker";
  expected.notes = "preset 'quick.json' with turn_threshold changed";
  EXPECT_EQ(motion::ToJson(LoadPreset((dir / "quicker.json").string())), motion::ToJson(expected));
  WriteFileAtomic(dir / "loop.json", R"({"base": "loop.json"})");
  EXPECT_NE(ErrorOf([&] { LoadPreset((dir / "loop.json").string()); }).find("in a cycle: loop.json -> loop.json"),
            std::string::npos);
  // A base that is not there: the error names the file that named it.
  WriteFileAtomic(dir / "typo.json", R"({"base": "defualt"})");
  const std::string typo = ErrorOf([&] { LoadPreset((dir / "typo.json").string()); });
  EXPECT_EQ(typo.rfind("motion preset: " + (dir / "typo.json").string() + ": base 'defualt': preset: defualt: no such", 0),
            0u)
      << typo;
  // $EGONAV_ASSETS adds presets; the bundled ones are still found by name.
  fs::create_directories(dir / "assets" / "presets");
  WriteFileAtomic(dir / "assets" / "presets" / "mine.json", R"({"base": "default", "kalman_q": 0.003})");
  ::setenv("EGONAV_ASSETS", (dir / "assets").c_str(), 1);
  EXPECT_EQ(LoadPreset("mine").kalman_q, 0.003);
  EXPECT_EQ(LoadPreset("default").name, "default");
  const std::vector<std::string> names = BundledPresetNames();
  EXPECT_EQ(std::count(names.begin(), names.end(), "mine"), 1);
  EXPECT_EQ(std::count(names.begin(), names.end(), "default"), 1);
  ::unsetenv("EGONAV_ASSETS");
  WriteFileAtomic(dir / "bad_base.json", R"({"base": 3})");
  EXPECT_NE(ErrorOf([&] { LoadPreset((dir / "bad_base.json").string()); }).find("'base'"), std::string::npos);
}

// Without a calibration the phone's field of view spans the long side, also
// of a portrait video (it had spanned the width: focal length 1.78x too short).
TEST(Pipeline, DefaultFieldOfViewSpansThePortraitVideosHeight) {
  TempDir dir;
  ProcessOptions options = DefaultOptions();
  options.allow_no_motion = true;
  const dataset::Session landscape = ProcessVideo(testing::StaticVideo(dir / "l.avi"), options);
  const dataset::Session portrait = ProcessVideo(testing::StaticVideo(dir / "p.avi", 45, cv::Size(360, 640)), options);
  EXPECT_NEAR(landscape.camera.fx, 320 / std::tan(33.5 * M_PI / 180), 1e-6);
  EXPECT_EQ(portrait.camera.width, 360);
  EXPECT_NEAR(portrait.camera.fx, landscape.camera.fx, 1e-6);
  EXPECT_NEAR(portrait.camera.cy, 319.5, 1e-9);
}

TEST(Pipeline, CalibrationForTheRotatedSensorIsRotated) {
  TempDir dir;
  fs::path video = testing::StaticVideo(dir / "v.avi");
  // Calibrated at 360x640 (portrait sensor) for a 640x360 video: wrong aspect, not rotated -> error.
  WriteFileAtomic(dir / "cam.json", R"({"width": 360, "height": 640, "fx": 500, "fy": 500, "cx": 180, "cy": 320})");
  ProcessOptions options = DefaultOptions();
  options.allow_no_motion = true;
  options.calibration_path = (dir / "cam.json").string();
  EXPECT_NE(ErrorOf([&] { ProcessVideo(video, options); }).find("360x640"), std::string::npos);
  // Same aspect at another resolution: scaled.
  WriteFileAtomic(dir / "cam.json", R"({"width": 1280, "height": 720, "fx": 1000, "fy": 1000, "cx": 639.5, "cy": 359.5})");
  dataset::Session session = ProcessVideo(video, options);
  EXPECT_NEAR(session.camera.fx, 500.0, 1e-9);
  EXPECT_NEAR(session.camera.cx, 319.5, 1e-9);

  // A video filmed upside down (tag 180): the aspect cannot say which frames
  // were calibrated; "orientation": "stored" says the file's, and the
  // principal point turns with the picture. By default it is the displayed one.
  const fs::path upside_down = dir / "upside_down.mp4";
  ASSERT_EQ(std::system(("ffmpeg -loglevel error -y -i '" + video.string() + "' -c copy -metadata:s:v:0 rotate=180 '" +
                         upside_down.string() + "'")
                            .c_str()),
            0);
  const std::string off_centre = R"("width": 640, "height": 360, "fx": 500, "fy": 500, "cx": 300, "cy": 170)";
  WriteFileAtomic(dir / "cam.json", "{" + off_centre + "}");
  session = ProcessVideo(upside_down, options);
  ASSERT_EQ(session.source.rotation_deg, 180);
  EXPECT_NEAR(session.camera.cx, 300, 1e-9);
  WriteFileAtomic(dir / "cam.json", "{" + off_centre + R"(, "orientation": "stored"})");
  session = ProcessVideo(upside_down, options);
  EXPECT_NEAR(session.camera.cx, 639 - 300, 1e-9);
  EXPECT_NEAR(session.camera.cy, 359 - 170, 1e-9);
  WriteFileAtomic(dir / "cam.json", "{" + off_centre + R"(, "orientation": "sideways"})");
  EXPECT_NE(ErrorOf([&] { ProcessVideo(upside_down, options); }).find("'orientation' must be"), std::string::npos);
}

}  // namespace
}  // namespace egonav::pipeline
