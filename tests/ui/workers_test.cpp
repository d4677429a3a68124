// Background jobs end to end: processing a real video on the worker thread
// (progress to 100 %, cancel, the session opening), and the GUI's export
// against the headless pipeline::ExportSession on the saved session.
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "core/pipeline/assets.h"
#include "core/pipeline/export.h"
#include "tests/test_support.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/app/app_state.h"
#include "ui/app/workers.h"
#include "ui/commands/session_commands.h"

namespace egonav::ui {
namespace {

namespace fs = std::filesystem;


std::string ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ProcessingJob, ReportsProgressTo100PercentAndOpensTheSession) {
  egonav::testing::TempDir dir;
  testing::WriteTestVideo(dir / "v.avi", 45);
  AppState state;
  state.process_options.vo.process_width_px = 320;  // the video's own size: quick
  state.StartProcessing(dir / "v.avi", dir / "v.session.json");
  double max_fraction = 0;
  int64_t total = 0;
  while (state.job.running()) {
    const JobSnapshot s = state.job.Snapshot();
    max_fraction = std::max(max_fraction, s.fraction());
    total = std::max(total, s.total);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const JobSnapshot last = state.job.Snapshot();
  max_fraction = std::max(max_fraction, last.fraction());
  EXPECT_EQ(last.total, 45);
  EXPECT_EQ(last.done, 45);
  EXPECT_DOUBLE_EQ(max_fraction, 1.0);
  state.PollJobs();
  ASSERT_TRUE(state.error_message.empty()) << state.error_message;
  ASSERT_TRUE(state.doc.has_value());
  EXPECT_TRUE(fs::exists(dir / "v.session.json"));
  EXPECT_EQ(state.frame_count(), 45);
  EXPECT_EQ(state.doc->path, dir / "v.session.json");
  // Labelled with the bundled default preset, as `egonav process` labels it,
  // not with MotionOptions' built-in values.
  EXPECT_EQ(motion::ToJson(state.doc->session.motion), motion::ToJson(pipeline::LoadPreset("default")));
  EXPECT_NE(motion::ToJson(motion::MotionOptions{}), motion::ToJson(pipeline::LoadPreset("default")));
}

// Processing a video onto the open session's own file: refused while it has
// unsaved changes; edits made while it runs are not saved over the new
// session (the question offers Discard, and a save is refused).
TEST(ProcessingJob, OntoTheOpenEditedSessionLosesNeitherTheEditsNorTheNewSession) {
  egonav::testing::TempDir dir;
  testing::WriteTestVideo(dir / "v.avi", 45);
  AppState state;
  state.process_options.vo.process_width_px = 320;
  auto process = [&] {
    state.StartProcessing(dir / "v.avi", dir / "v.session.json");
    state.job.Join();
    state.PollJobs();
  };
  process();
  ASSERT_TRUE(state.doc.has_value());
  state.PaintFrames({5, 15}, testing::kStop.Index());
  for (const fs::path& spelling : {dir / "v.session.json", dir / "." / "v.session.json"}) {
    const std::string refused = egonav::testing::ErrorOf([&] { state.StartProcessing(dir / "v.avi", spelling); });
    EXPECT_NE(refused.find("is the open session's file, and the session has unsaved changes"), std::string::npos)
        << refused;
  }
  EXPECT_FALSE(state.job.running());
  state.Save();
  state.StartProcessing(dir / "v.avi", dir / "v.session.json");
  state.PaintFrames({20, 30}, testing::kStop.Index());  // while it runs
  state.job.Join();
  state.PollJobs();
  ASSERT_TRUE(state.pending_replace);
  EXPECT_TRUE(state.pending_replace_is_own_file);
  EXPECT_THROW(state.Save(), Error) << "the edits had been saved over the new session";
  EXPECT_TRUE(state.doc->dirty());
  EXPECT_TRUE(OpenDocument(dir / "v.session.json").session.corrections.empty()) << "the new session";
}

TEST(ProcessingJob, CancelStopsItAndWritesNothing) {
  egonav::testing::TempDir dir;
  testing::WriteTestVideo(dir / "v.avi", 400);
  AppState state;
  state.StartProcessing(dir / "v.avi", dir / "v.session.json");
  while (state.job.Snapshot().done < 3 && state.job.running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  state.job.Cancel();
  const auto t0 = std::chrono::steady_clock::now();
  state.job.Join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_LT(state.job.Snapshot().done, 400);
  state.PollJobs();
  EXPECT_FALSE(state.doc.has_value());
  EXPECT_FALSE(fs::exists(dir / "v.session.json"));
  ASSERT_FALSE(state.log.empty());
  EXPECT_EQ(state.log.back(), "process cancelled");
  EXPECT_TRUE(state.error_message.empty());
}

TEST(ExportParity, GuiExportEqualsHeadlessExportOfTheSavedSession) {
  egonav::testing::TempDir dir;
  const testing::SyntheticSpec spec = testing::TestVideoSpec(dir / "walk.avi", 120);  // turn 30-60, stop at 100
  testing::WriteTestVideo(spec.video_path, 120);
  AppState state;
  Document doc;
  doc.session = testing::MakeSession(spec);
  doc.path = dir / "session.json";
  state.SetDocument(std::move(doc));
  // Edits a person makes: a correction, a parameter, an instruction, a split.
  state.PaintFrames({70, 90}, testing::kStop.Index());
  motion::MotionOptions o = state.doc->session.motion;
  o.turn_threshold *= 0.8;
  state.Do(std::make_unique<SetMotionOptionsCommand>(o, "turn threshold"));
  state.Do(SetInstruction(state.doc->session, 0, "Walk to the door, then stop."));
  state.Do(SplitEpisode(state.doc->session, 0, 64));
  state.Save();
  state.StartExport("hdf5,folder,tum", dir / "gui");
  state.job.Join();
  state.PollJobs();
  ASSERT_TRUE(state.error_message.empty()) << state.error_message;
  // The log says where the episodes went, how many, and in how many files
  // and folders (2 episodes x 3 formats).
  ASSERT_FALSE(state.log.empty());
  EXPECT_EQ(state.log.back(), "exported 2 episodes (6 files and folders) to " + (dir / "gui").string());
  // Unless told otherwise, a session's exports go to a folder of its own beside it.
  EXPECT_EQ(state.DefaultExportDir(), dir / "session_export");

  const dataset::Session reloaded = pipeline::LoadSessionFrom(dir / "session.json");
  pipeline::ExportSession(reloaded, dir / "cli", GuiExportOptions("hdf5,folder,tum"));
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "gui")) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), dir / "gui");
    ASSERT_TRUE(fs::exists(dir / "cli" / rel)) << rel;
    const std::string a = ReadAll(e.path()), b = ReadAll(dir / "cli" / rel);
    // Byte for byte, HDF5 included (object time stamps are off in core/dataset/hdf5_io.cpp).
    EXPECT_TRUE(a == b) << rel << " differs";
    ++files;
  }
  size_t cli_files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "cli")) cli_files += e.is_regular_file();
  EXPECT_EQ(files, cli_files);
  EXPECT_GE(files, 6u);  // 2 episodes x (hdf5 + tum + folder files)

  // ep000 split again: its second part, ep002, is the second HDF5 file. The
  // summary says which file holds which, where the number and the id differ.
  state.Do(SplitEpisode(state.doc->session, 0, 32));
  state.StartExport("hdf5", dir / "renumbered");
  state.job.Join();
  state.PollJobs();
  ASSERT_TRUE(state.error_message.empty()) << state.error_message;
  EXPECT_EQ(state.log.back(), "exported 3 episodes (3 files and folders) to " + (dir / "renumbered").string() +
                                  "; episode_1.hdf5 holds ep002, episode_2.hdf5 holds ep001");
  // What the export warns of is one message each, and the Messages window
  // opens to show them: appended to the summary, they had been cut off in
  // the status bar.
  state.Do(AddEpisode(state.doc->session, {10, 20}));  // inside ep000: exported twice
  state.StartExport("tum", dir / "overlap");
  state.job.Join();
  state.PollJobs();
  ASSERT_GE(state.log.size(), 2u);
  EXPECT_EQ(state.log.back(), "exported 4 episodes (4 files and folders) to " + (dir / "overlap").string() +
                                  "; 1 warning (Messages)");
  EXPECT_EQ(state.log[state.log.size() - 2].rfind("warning: episodes ep000 and ep003 share frames 10 to 19", 0), 0u)
      << state.log[state.log.size() - 2];
  EXPECT_TRUE(state.view.show_messages);
}

TEST(WorkerPriority, LowersOnlyTheCallingThreadAndStopsAtNice19) {
  auto nice_of_this_thread = [] { return getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid))); };
  const int main_before = nice_of_this_thread();
  int worker_before = 0, worker_after = 0, worker_capped = 0;
  std::thread([&] {
    worker_before = nice_of_this_thread();
    LowerThisThreadPriority(5);
    worker_after = nice_of_this_thread();
    LowerThisThreadPriority(40);
    worker_capped = nice_of_this_thread();
  }).join();
  EXPECT_EQ(worker_after, std::min(19, worker_before + 5));
  EXPECT_EQ(worker_capped, 19);
  EXPECT_EQ(nice_of_this_thread(), main_before);
}

TEST(RedrawPolicy, ContinuousOnlyWhilePlayingSoonWhileWaitingElseOnInput) {
  AppState state;
  EXPECT_EQ(state.RedrawPolicy(), AppState::Redraw::kOnInput);
  state.awaiting_background = true;
  EXPECT_EQ(state.RedrawPolicy(), AppState::Redraw::kSoon);
  state.awaiting_background = false;
  std::atomic<bool> release{false};
  state.job.Start("test", [&](const Progress&) {
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  EXPECT_EQ(state.RedrawPolicy(), AppState::Redraw::kSoon);
  state.view.playing = true;
  EXPECT_EQ(state.RedrawPolicy(), AppState::Redraw::kContinuous);
  release = true;
  state.job.Join();
  state.view.playing = false;
  EXPECT_EQ(state.RedrawPolicy(), AppState::Redraw::kOnInput);
}

}  // namespace
}  // namespace egonav::ui
