// The studio's dialogs, clicked as a user would (UiGeometry::modal_buttons).
// The video dialog: "Video not found" when the session's video is gone, "Not
// the video processed" when another file is in its place; files chosen in it,
// typed, picked in the Files window or dropped on the window are all checked
// the same way, and a remux is taken only when the user says it is the same
// recording. The export dialog: an earlier export is replaced when asked.
#include <cstdlib>
#include <filesystem>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "core/pipeline/export_manifest.h"
#include "core/util/atomic_file.h"
#include "core/video/content_signature.h"
#include "core/video/frame_source.h"
#include "tests/test_support.h"
#include "tests/ui/panel_harness.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/commands/session_commands.h"
#include "ui/model/document.h"

namespace egonav::ui {
namespace {
namespace fs = std::filesystem;

// Remuxes `from` into `to` with the ffmpeg CLI (the same frames, other bytes).
void Remux(const fs::path& from, const fs::path& to) {
  const std::string command = "ffmpeg -loglevel error -y -i '" + from.string() + "' -c copy -f avi '" + to.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  ASSERT_NE(video::FileFingerprint(from), video::FileFingerprint(to)) << "a remux that kept every byte tests nothing";
}

// A session saved in `dir` of a video processed there and then deleted.
void OpenSessionWhoseVideoIsGone(AppState& state, const fs::path& dir) {
  testing::WriteTestVideo(dir / "walk.avi", 60);
  dataset::SaveSession(testing::MakeSessionOfVideo(dir / "walk.avi", 60), dir / "s.json");
  fs::remove(dir / "walk.avi");
  state.OpenSession(dir / "s.json");
}

// A session of a 60-frame video in `dir`, saved there as `name`, open in `state`.
void OpenSessionOfVideo(AppState& state, const fs::path& dir, const std::string& name) {
  testing::WriteTestVideo(dir / "walk.avi", 60);
  dataset::SaveSession(testing::MakeSessionOfVideo(dir / "walk.avi", 60), dir / name);
  state.OpenSession(dir / name);
}

// The autosave interval passed with edits unsaved, and the write it started done.
void AutosaveNow(AppState& state) {
  state.Tick(state.autosave_interval_s + 1);
  state.doc->FinishAutosave();  // written on the autosave thread
}

// Clicks the dialog's button labelled `label`; fails when it is not shown.
void ClickDialogButton(OffscreenStudio& studio, AppState& state, const std::string& label) {
  const auto& buttons = state.geometry.modal_buttons;
  const auto it = buttons.find(label);
  ASSERT_NE(it, buttons.end()) << "no '" << label << "' button in the video dialog";
  const auto [x, y] = it->second;
  studio.Render(4, testing::ClickAt(x, y));
  studio.Render(2);
}

// A remux put in the video's own place (the session's path unchanged) is
// asked about when the session opens, and accepted from the dialog as the
// same recording: the session takes its fingerprint, undoably.
TEST(VideoDialog, ARemuxInTheVideosPlaceIsAcceptedAsTheSameRecording) {
  egonav::testing::TempDir dir;
  const fs::path video = dir / "walk.avi";
  testing::WriteTestVideo(video, 60);
  dataset::SaveSession(testing::MakeSessionOfVideo(video, 60), dir / "s.json");
  const std::string processed_fingerprint = video::FileFingerprint(video);
  Remux(video, dir / "remuxed.avi");
  fs::rename(dir / "remuxed.avi", video);

  AppState state;
  state.OpenSession(dir / "s.json");
  EXPECT_FALSE(state.video_missing);
  EXPECT_NE(state.video_other_file.find("is not the video this session was made from"), std::string::npos)
      << state.video_other_file;
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal_buttons.count("Keep this file"), 1u);
  ClickDialogButton(studio, state, "It is the same recording");
  EXPECT_TRUE(state.video_other_file.empty());
  EXPECT_TRUE(state.geometry.modal_buttons.empty()) << "the dialog closed";
  EXPECT_EQ(state.doc->session.source.fingerprint, video::FileFingerprint(video));
  EXPECT_EQ(state.doc->session.source.path, fs::absolute(video).string());
  EXPECT_TRUE(state.doc->dirty()) << "an edit, saved with the session";
  // Undone, the session knows the processed file again, and asks again.
  state.Undo();
  state.Refresh();
  EXPECT_EQ(state.doc->session.source.fingerprint, processed_fingerprint);
  EXPECT_FALSE(state.video_other_file.empty());
  studio.Render(3);
  ClickDialogButton(studio, state, "Keep this file");
  EXPECT_TRUE(state.geometry.modal_buttons.empty()) << "the dialog closed";
  EXPECT_EQ(state.doc->session.source.fingerprint, processed_fingerprint) << "kept as it is, not taken";
  EXPECT_FALSE(state.video_other_file.empty()) << "still another file: File > Locate video asks again";
  state.video_other_file_kept = false;  // what Locate video does
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Not the video processed###video");
}

// Where the session kept thumbnails of its frames, "the same recording" has
// the picture compared on the job thread (seconds for a long video; the
// studio had stood still): the dialog shows the check and can stop it, and
// the relocation is made when it passes.
TEST(VideoDialog, TheSameRecordingsPictureIsComparedOnTheJobThread) {
  egonav::testing::TempDir dir;
  const fs::path video = dir / "walk.avi";
  testing::WriteTestVideo(video, 60);
  dataset::Session session = testing::MakeSessionOfVideo(video, 60);
  {
    video::VideoReadOptions read;  // as processing reads the frames it keeps thumbnails of
    read.grayscale = true;
    read.resize_width_px = session.camera.width;
    auto source = video::OpenFrameSource(video, read);
    video::ContentSignatureBuilder builder;
    while (auto frame = source->Next()) builder.Offer(frame->index, frame->image);
    session.source.content = builder.Finish();
  }
  ASSERT_FALSE(session.source.content.empty());
  dataset::SaveSession(session, dir / "s.json");
  Remux(video, dir / "remuxed.avi");
  fs::rename(dir / "remuxed.avi", video);

  AppState state;
  state.OpenSession(dir / "s.json");
  ASSERT_FALSE(state.video_other_file.empty());
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(3);
  const auto [x, y] = state.geometry.modal_buttons.at("It is the same recording");
  studio.Render(4, testing::ClickAt(x, y));  // released on the last frame
  EXPECT_TRUE(state.relocation.checking);
  studio.Render(1);
  if (state.relocation.checking)  // unless it ended already: then the dialog has closed
    EXPECT_EQ(state.geometry.modal_buttons.count("Stop the check"), 1u) << "the check shows, and can be stopped";
  state.job.Join();
  studio.Render(3);
  EXPECT_FALSE(state.relocation.checking);
  EXPECT_TRUE(state.relocation.error.empty()) << state.relocation.error;
  EXPECT_EQ(state.doc->session.source.fingerprint, video::FileFingerprint(video)) << "taken as the same recording";
  EXPECT_TRUE(state.video_other_file.empty());
  EXPECT_TRUE(state.geometry.modal.empty()) << "the dialog closed";
}

// A video dropped on the window while the video is missing is checked as a
// file chosen in the dialog (it had been taken without a look): another
// recording is refused with the reason in the dialog, the moved one taken.
TEST(VideoDialog, ADroppedVideoIsCheckedAsOneChosenInTheDialog) {
  egonav::testing::TempDir dir;
  const fs::path video = dir / "walk.avi", moved = dir / "moved.avi", other = dir / "other.avi";
  testing::WriteTestVideo(video, 60);
  dataset::SaveSession(testing::MakeSessionOfVideo(video, 60), dir / "s.json");
  fs::rename(video, moved);
  testing::WriteTestVideo(other, 30);

  AppState state;
  state.OpenSession(dir / "s.json");
  ASSERT_TRUE(state.video_missing);
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal_buttons.count("Work without video"), 1u);
  EXPECT_EQ(state.geometry.modal_buttons.count("It is the same recording"), 0u);

  state.HandleDroppedPath(other);
  EXPECT_NE(state.relocation.error.find("is not the video this session was made from"), std::string::npos)
      << state.relocation.error;
  EXPECT_EQ(state.doc->session.source.path, video.string());
  EXPECT_FALSE(state.doc->dirty());
  studio.Render(2);
  // Said to be the same recording, it is still refused: it is 30 frames long.
  ClickDialogButton(studio, state, "It is the same recording");
  EXPECT_NE(state.relocation.error.find("It is not the recording processed: frame count 60 (this file: 30)"),
            std::string::npos)
      << state.relocation.error;
  EXPECT_EQ(state.doc->session.source.path, video.string());
  EXPECT_TRUE(state.video_missing);

  state.HandleDroppedPath(moved);
  EXPECT_EQ(state.doc->session.source.path, fs::absolute(moved).string());
  EXPECT_FALSE(state.video_missing);
  studio.Render(2);
  EXPECT_TRUE(state.geometry.modal_buttons.empty()) << "the dialog closed";
}

// "Browse..." hides the dialog behind the Files window; closing that window
// without a choice brings the question back (it had been answered "work
// without video" in silence).
TEST(VideoDialog, ClosingTheFilesWindowWithoutAChoiceAsksAgain) {
  egonav::testing::TempDir dir;
  AppState state;
  OpenSessionWhoseVideoIsGone(state, dir.path());
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(3);
  ClickDialogButton(studio, state, "Browse...");
  EXPECT_TRUE(state.geometry.modal_buttons.empty()) << "the Files window is in front";
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_ESCAPE};
  });
  studio.Render(3);
  EXPECT_TRUE(state.video_missing);
  EXPECT_EQ(state.geometry.modal_buttons.count("Work without video"), 1u) << "asked again";
}

// Double-clicks the Files window's entry `name` ("dir/" for a folder); fails when it is not shown.
void DoubleClickEntry(OffscreenStudio& studio, AppState& state, const std::string& name) {
  const auto& entries = state.geometry.browser_entries;
  const auto it = entries.find(name);
  ASSERT_NE(it, entries.end()) << "no '" << name << "' in the Files window";
  const auto [x, y] = it->second;
  studio.Render(5, testing::DoubleClickAt(x, y));
  studio.Render(30);  // half a second: ImGui takes a click soon after a double click for a third click
}

// "Browse..." opens the Files window in the video's old folder, its file name
// ready; a double click enters a folder and, on a file, chooses it. The
// second click of a double click that entered a folder lands on whatever is
// in that row now, and only selects it.
TEST(VideoDialog, AVideoIsFoundInTheFilesWindowByDoubleClicks) {
  egonav::testing::TempDir dir;
  AppState state;
  OpenSessionWhoseVideoIsGone(state, dir.path());
  const std::string old_path = state.doc->session.source.path;
  fs::create_directories(dir / "moved");
  testing::WriteTestVideo(dir / "moved" / "walk.avi", 60);  // the same frames: the same recording
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(3);
  ClickDialogButton(studio, state, "Browse...");
  ASSERT_EQ(state.geometry.browser_entries.count("moved/"), 1u) << "opened in the video's old folder";
  DoubleClickEntry(studio, state, "moved/");
  ASSERT_EQ(state.geometry.browser_entries.count("walk.avi"), 1u) << "the folder was entered";
  EXPECT_EQ(state.geometry.browser_entries.size(), 1u);
  EXPECT_EQ(state.doc->session.source.path, old_path) << "the second click only selected the file in its row";
  DoubleClickEntry(studio, state, "walk.avi");
  studio.Render(3);
  EXPECT_TRUE(state.geometry.browser_entries.empty()) << "the Files window closed";
  EXPECT_EQ(state.doc->session.source.path, fs::absolute(dir / "moved" / "walk.avi").string());
  EXPECT_FALSE(state.video_missing);
  EXPECT_TRUE(state.geometry.modal.empty()) << state.geometry.modal;
}

// Another question while the video is asked about is shown, and the video
// question comes back after it: the two had closed each other every frame,
// showing neither and taking no input (closing with unsaved changes, an error).
TEST(VideoDialog, GivesWayToAnotherQuestionAndComesBack) {
  egonav::testing::TempDir dir;
  AppState state;
  OpenSessionWhoseVideoIsGone(state, dir.path());
  state.PaintFrames({0, 10}, testing::kStop.Index());  // an unsaved change
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Video not found###video");
  studio.app().RequestClose();
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Unsaved changes");
  state.confirm_close = false;  // its Cancel
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Video not found###video");
  state.ShowError("export: something went wrong");
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Error");
  state.error_message.clear();  // its OK
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Video not found###video");
}

// The Export menu's answer to an earlier export in the folder: "Replace the
// earlier export?", where Cancel writes nothing and Replace exports.
TEST(ExportDialog, AnEarlierExportIsReplacedOnlyWhenTheUserSaysSo) {
  egonav::testing::TempDir dir;
  testing::SaveExportableVideoSession(dir.path());
  AppState state;
  state.OpenSession(dir / "s.json");
  const fs::path out = dir / "episodes", actions = out / "folder" / "ep000" / "actions.csv";
  state.RequestExport("folder", out);
  state.job.Join();
  state.PollJobs();
  ASSERT_TRUE(fs::exists(actions));
  EXPECT_TRUE(state.geometry.modal.empty());
  fs::remove(actions);  // to see whether the next export writes

  OffscreenStudio studio(state, 1000, 700);
  state.RequestExport("folder", out);
  EXPECT_FALSE(state.job.running()) << "nothing starts before the answer";
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Replace the earlier export?");
  ClickDialogButton(studio, state, "Cancel");
  EXPECT_TRUE(state.geometry.modal.empty());
  state.job.Join();
  EXPECT_FALSE(fs::exists(actions)) << "cancelled: nothing written";

  state.RequestExport("folder", out);
  studio.Render(3);
  ClickDialogButton(studio, state, "Replace");
  state.job.Join();
  studio.Render(2);
  EXPECT_TRUE(fs::exists(actions));
  EXPECT_TRUE(state.error_message.empty()) << state.error_message;

  // Another session's folder is refused at once: "Replace?" had been asked,
  // and the export refused only after the user said yes.
  {
    nlohmann::json manifest = nlohmann::json::parse(ReadFileBytes(out / pipeline::kExportManifestName, "manifest"));
    manifest["session_id"] = dataset::NewSessionId();
    manifest["session_video"] = (dir / "another_walk.mp4").string();
    WriteFileAtomic(out / pipeline::kExportManifestName, manifest.dump());
  }
  state.RequestExport("folder", out);
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Error");
  EXPECT_NE(state.error_message.find("holds the episodes of another session"), std::string::npos)
      << state.error_message;
  EXPECT_TRUE(state.export_to_confirm.format.empty()) << "no question asked";

  // A video that moved is pointed to the studio's own way to find it, not
  // to egonav export's --video.
  state.error_message.clear();
  state.doc->session.source.path = (dir / "moved.avi").string();
  state.RequestExport("folder", dir / "elsewhere");
  EXPECT_EQ(state.error_message, "the session's video is not at " + (dir / "moved.avi").string() +
                                     " (moved?); point to its new location with File > Locate video..., then export");
}

// A logout or `kill` (SIGTERM): no one answers a question; the edits, the
// text being typed too, go to the autosave that the next start offers back.
TEST(UnsavedDialog, TerminatedTheEditsAreKeptInTheAutosave) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  AppState state;
  state.OpenSession(dir / "s.json");
  state.PaintFrames({10, 20}, testing::kStop.Index());
  state.commit_pending_edit = [&] { state.Do(SetInstruction(state.doc->session, 0, "Typed, not committed.")); };
  state.KeepEditsAndQuit();
  EXPECT_TRUE(state.quit);
  EXPECT_FALSE(state.confirm_close) << "nobody to ask";
  ASSERT_TRUE(FindRecovery(dir / "s.json"));
  const Document recovered = RecoverDocument(dir / "s.json");
  EXPECT_EQ(recovered.session.FinalAction(15), testing::kStop);
  EXPECT_EQ(recovered.session.episodes[0].instruction, "Typed, not committed.");
  EXPECT_TRUE(dataset::LoadSession(dir / "s.json").corrections.empty()) << "the session file is left as saved";
}

// An autosave outlives the edits it holds once they are undone: the next
// start had offered it as a crash's ("did not close cleanly") and restored
// the undone edits. Back at the saved state it is removed, also when the
// studio quits (without asking: nothing is unsaved).
TEST(UnsavedDialog, UndoneEditsLeaveNoAutosave) {
  egonav::testing::TempDir dir;
  AppState state;
  OpenSessionOfVideo(state, dir.path(), "a.json");
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(2);
  state.PaintFrames({10, 20}, testing::kStop.Index());
  AutosaveNow(state);
  ASSERT_TRUE(fs::exists(AutosavePath(dir / "a.json")));
  ASSERT_TRUE(state.doc->Undo());
  EXPECT_FALSE(state.doc->dirty());
  state.Tick(0.016);
  EXPECT_FALSE(fs::exists(AutosavePath(dir / "a.json"))) << "the undone edits would come back on the next start";
  EXPECT_FALSE(FindRecovery(dir / "a.json").has_value());

  state.PaintFrames({10, 20}, testing::kStop.Index());
  AutosaveNow(state);
  ASSERT_TRUE(fs::exists(AutosavePath(dir / "a.json")));
  ASSERT_TRUE(state.doc->Undo());
  studio.app().RequestClose();
  EXPECT_TRUE(state.quit) << "nothing unsaved: no question";
  EXPECT_FALSE(fs::exists(AutosavePath(dir / "a.json")));
  // An autosave this studio did not write (another instance's, or a crash's
  // that the user kept) is left alone.
  WriteAutosave(*state.doc);
  state.Tick(0.016);
  EXPECT_TRUE(fs::exists(AutosavePath(dir / "a.json")));
}

// A failed autosave is said and tried again after the next interval, also
// without another edit (the edits had stayed unprotected until one).
TEST(UnsavedDialog, AFailedAutosaveIsTriedAgain) {
  egonav::testing::TempDir dir;
  AppState state;
  OpenSessionOfVideo(state, dir.path(), "a.json");
  fs::create_directories(AutosavePath(dir / "a.json"));  // a folder where the file goes: the rename fails
  state.PaintFrames({10, 20}, testing::kStop.Index());
  AutosaveNow(state);
  state.Tick(0.016);
  ASSERT_FALSE(state.log.empty());
  EXPECT_EQ(state.log.back().rfind("autosave failed: ", 0), 0u) << state.log.back();
  fs::remove_all(AutosavePath(dir / "a.json"));
  AutosaveNow(state);
  ASSERT_TRUE(fs::is_regular_file(AutosavePath(dir / "a.json")));
  EXPECT_EQ(RecoverDocument(dir / "a.json").session.FinalAction(15), testing::kStop);
}

// Opening another session over unsaved edits asks first (the menu, the
// Files window and a drop had replaced it at once, the edits lost): Cancel
// keeps it, Save and open saves it, Discard opens without and drops the
// autosave, which the next start had offered back as a crash's.
TEST(UnsavedDialog, OpeningAnotherSessionAsksFirst) {
  egonav::testing::TempDir dir;
  testing::WriteTestVideo(dir / "walk.avi", 60);
  dataset::SaveSession(testing::MakeSessionOfVideo(dir / "walk.avi", 60), dir / "a.json");
  dataset::SaveSession(testing::MakeSessionOfVideo(dir / "walk.avi", 60), dir / "b.json");
  AppState state;
  state.OpenSession(dir / "a.json");
  OffscreenStudio studio(state, 1000, 700);
  studio.Render(2);
  state.PaintFrames({10, 20}, testing::kStop.Index());
  state.HandleDroppedPath(dir / "b.json");
  studio.Render(3);
  EXPECT_EQ(state.geometry.modal, "Replace the session?");
  EXPECT_EQ(state.doc->path, dir / "a.json") << "nothing replaced before the answer";
  ClickDialogButton(studio, state, "Cancel");
  EXPECT_EQ(state.doc->path, dir / "a.json");
  EXPECT_TRUE(state.doc->dirty()) << "the edits are still there";
  // Escape answers Cancel too.
  state.HandleDroppedPath(dir / "b.json");
  studio.Render(3);
  ASSERT_EQ(state.geometry.modal, "Replace the session?");
  studio.Render(3, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_ESCAPE};
  });
  EXPECT_TRUE(state.geometry.modal.empty()) << state.geometry.modal;
  EXPECT_FALSE(state.pending_replace);
  EXPECT_EQ(state.doc->path, dir / "a.json");
  EXPECT_TRUE(state.doc->dirty());

  state.OpenSessionAsking(dir / "b.json");
  studio.Render(3);
  ClickDialogButton(studio, state, "Save and open");
  EXPECT_EQ(state.doc->path, dir / "b.json");
  EXPECT_EQ(dataset::LoadSession(dir / "a.json").corrections.size(), 1u) << "saved before b opened";

  state.PaintFrames({30, 40}, testing::kStop.Index());
  WriteAutosave(*state.doc);
  ASSERT_TRUE(fs::exists(AutosavePath(dir / "b.json")));
  state.OpenSessionAsking(dir / "a.json");
  studio.Render(3);
  ClickDialogButton(studio, state, "Discard");
  EXPECT_EQ(state.doc->path, dir / "a.json");
  EXPECT_TRUE(dataset::LoadSession(dir / "b.json").corrections.empty());
  EXPECT_FALSE(fs::exists(AutosavePath(dir / "b.json"))) << "discarded edits are not offered back";
}

}  // namespace
}  // namespace egonav::ui
