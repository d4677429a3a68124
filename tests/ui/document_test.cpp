// Document: save/load round trip, autosave + recovery, newer schema, moved video.
#include <ctime>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "core/util/atomic_file.h"
#include "core/util/json_io.h"
#include "tests/test_support.h"
#include "tests/ui/session_fixture.h"
#include "ui/commands/session_commands.h"
#include "ui/model/document.h"

namespace egonav::ui {
namespace {

using testing::kBackRight;
using testing::kStop;

TEST(Document, SaveLoadRoundTripKeepsEditsAndClearsDirty) {
  egonav::testing::TempDir dir;
  Document doc;
  doc.session = testing::MakeSession();
  EXPECT_STREQ(doc.SaveState(), "not saved yet") << "a session without a file is not 'saved'";
  doc.path = dir / "session.json";
  doc.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{100, 150}, kBackRight));
  doc.Do(SetInstruction(doc.session, 0, "Find the red apple."));
  doc.Do(TrimEpisode(doc.session, 0, {10, 500}));
  EXPECT_TRUE(doc.dirty());
  EXPECT_STREQ(doc.SaveState(), "unsaved changes");
  EXPECT_TRUE(doc.session.id.empty()) << "the fixture is a session from before ids";
  doc.Save();
  EXPECT_FALSE(doc.dirty());
  EXPECT_STREQ(doc.SaveState(), "saved");
  EXPECT_EQ(doc.session.id.size(), 16u) << "saving gives it one";
  EXPECT_EQ(OpenDocument(doc.path).session.id, doc.session.id);
  // Saved over another session's file, it replaces that session and takes its id.
  Document other;
  other.session = testing::MakeSession();
  other.session.id = "00000000feedbeef";
  other.path = dir / "other.json";
  other.Save();
  Document copy = OpenDocument(doc.path);
  copy.Save(dir / "other.json");
  EXPECT_EQ(copy.session.id, "00000000feedbeef");
  Document back = OpenDocument(doc.path);
  EXPECT_EQ(back.session.corrections, doc.session.corrections);
  EXPECT_EQ(back.session.episodes, doc.session.episodes);
  EXPECT_EQ(back.session.FinalActions(), doc.session.FinalActions());
  EXPECT_EQ(back.session.FinalAction(120), kBackRight);
  EXPECT_FALSE(back.dirty());
}

// The studio opens sessions through ReadSessionFile: a feature log beside the
// session resolves against the session's folder, not the working directory,
// also from the autosave; saved elsewhere, it is written as an absolute path.
TEST(Document, FeatureLogBesideTheSessionResolvesAgainstItsFolder) {
  egonav::testing::TempDir dir;
  Document doc;
  doc.session = testing::MakeSession();
  doc.session.vo_feature_log = (dir / "session.vo_features.bin").string();
  doc.path = dir / "session.json";
  doc.Save();
  EXPECT_NE(ReadFileBytes(doc.path, "session").find("\"vo_feature_log\": \"session.vo_features.bin\""), std::string::npos);
  EXPECT_EQ(OpenDocument(doc.path).session.vo_feature_log, doc.session.vo_feature_log);
  WriteAutosave(doc);
  EXPECT_EQ(RecoverDocument(doc.path).session.vo_feature_log, doc.session.vo_feature_log);
  std::filesystem::create_directories(dir / "elsewhere");
  doc.path = dir / "elsewhere" / "copy.json";  // Save As
  doc.Save();
  EXPECT_EQ(OpenDocument(doc.path).session.vo_feature_log, doc.session.vo_feature_log);
}

TEST(Document, AutosaveIsOfferedAfterACrashAndRemovedBySave) {
  egonav::testing::TempDir dir;
  Document doc = testing::SavedDocument(dir / "session.json");
  EXPECT_FALSE(FindRecovery(doc.path));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  doc.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 50}, kStop));
  WriteAutosave(doc);
  // "Crash": the document is gone; the session file on disk lacks the paint.
  auto recovery = FindRecovery(doc.path);
  ASSERT_TRUE(recovery);
  // The dialog says when each was written: here the file at 10:05 and the autosave at 10:47 local time.
  auto local = [](int hour, int minute) {
    std::tm t{};
    t.tm_year = 2026 - 1900, t.tm_mon = 11, t.tm_mday = 18, t.tm_hour = hour, t.tm_min = minute, t.tm_isdst = -1;
    return std::chrono::file_clock::from_sys(std::chrono::system_clock::from_time_t(std::mktime(&t)));
  };
  std::filesystem::last_write_time(doc.path, local(10, 5));
  std::filesystem::last_write_time(*recovery, local(10, 47));
  EXPECT_EQ(DescribeRecovery(doc.path),
            "An autosave of session.json from 2026-12-18 10:47 exists\n(egonav-gui did not close cleanly).\n"
            "The file was last saved 2026-12-18 10:05, 42 min earlier.");
  std::filesystem::last_write_time(doc.path, local(7, 50));
  EXPECT_NE(DescribeRecovery(doc.path).find("07:50, 2 h 57 min earlier."), std::string::npos)
      << DescribeRecovery(doc.path);
  Document restored = RecoverDocument(doc.path);
  EXPECT_TRUE(restored.dirty());
  EXPECT_EQ(restored.path, doc.path);
  EXPECT_EQ(restored.session.FinalAction(10), kStop);
  EXPECT_TRUE(OpenDocument(doc.path).session.corrections.empty());
  restored.Save();
  EXPECT_FALSE(FindRecovery(doc.path));
  EXPECT_EQ(OpenDocument(doc.path).session.FinalAction(10), kStop);
}

// The studio autosaves on a thread (a long session takes a visible fraction
// of a second to write): what it writes is the session as it was when asked,
// and a save made while that write is in flight leaves no autosave behind
// (a late write would be offered as a crash's edits on the next start).
TEST(Document, BackgroundAutosaveHoldsTheEditsAndASaveLeavesNone) {
  egonav::testing::TempDir dir;
  Document doc = testing::SavedDocument(dir / "session.json");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  doc.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 50}, kStop));
  doc.AutosaveInBackground();
  doc.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{100, 150}, kBackRight));  // after the copy
  doc.FinishAutosave();
  EXPECT_EQ(doc.autosaved_revision, doc.undo.revision() - 1);
  Document recovered = RecoverDocument(doc.path);
  EXPECT_EQ(recovered.session.FinalAction(20), kStop);
  EXPECT_NE(recovered.session.FinalAction(120), kBackRight) << "the autosave holds the session as it was asked for";

  // A save made while the write is in flight (held there 0.2 s): the
  // write must not land after the save removed the autosave.
  doc.FinishAutosave();
  doc.autosave_writer().before_write = [] { std::this_thread::sleep_for(std::chrono::milliseconds(200)); };
  doc.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{200, 210}, kStop));
  doc.AutosaveInBackground();
  doc.Save();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // past where a late write would land
  EXPECT_FALSE(std::filesystem::exists(AutosavePath(doc.path)));
  EXPECT_EQ(doc.TakeAutosaveError(), "");
}

TEST(AutosaveWriter, TheNewestRequestWinsAndAFailedWriteNamesItsFile) {
  egonav::testing::TempDir dir;
  AutosaveWriter writer;
  dataset::Session a = testing::MakeSession(), b = testing::MakeSession();
  a.episodes[0].instruction = "first";
  b.episodes[0].instruction = "second";
  writer.Submit(a, dir / "s.json.autosave");
  writer.Submit(b, dir / "s.json.autosave");
  writer.Wait();
  EXPECT_EQ(dataset::LoadSession(dir / "s.json.autosave").episodes[0].instruction, "second");
  EXPECT_EQ(writer.TakeError(), "");
  writer.Submit(a, dir / "no such folder" / "s.json.autosave");
  writer.Wait();
  const std::string error = writer.TakeError();
  EXPECT_NE(error.find("no such folder"), std::string::npos) << error;
  EXPECT_EQ(writer.TakeError(), "") << "reported once";
}

// Two writers of one session file (a second studio window, a script, egonav
// process onto it): a save over what the other wrote since is refused, and
// Save As keeps both.
TEST(Document, SaveRefusesAFileChangedOnDiskSinceItWasRead) {
  egonav::testing::TempDir dir;
  Document first = testing::SavedDocument(dir / "session.json");
  Document second = OpenDocument(first.path);
  first.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 10}, kStop));
  first.Save();
  first.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{20, 30}, kStop));
  EXPECT_NO_THROW(first.Save()) << "its own saves do not count as someone else's";
  second.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{100, 110}, kBackRight));
  try {
    second.Save();
    FAIL() << "saved over the first writer's work";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("session.json: changed on disk since it was opened"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(second.dirty());
  EXPECT_EQ(OpenDocument(first.path).session.FinalAction(25), kStop);
  // Save As onto the same file under another spelling is refused too.
  EXPECT_THROW(second.Save(dir / "." / "session.json"), Error);
  // A save killed mid-write (an hour ago) left its temporary file; the next
  // save of that file removes it, and no other file's.
  const std::filesystem::path leftover = dir / ".b.json.tmp.999999999.0", other = dir / ".c.json.tmp.999999999.0";
  for (const auto& p : {leftover, other}) {
    std::ofstream(p) << "{";
    std::filesystem::last_write_time(p, std::filesystem::file_time_type::clock::now() - std::chrono::hours(1));
  }
  second.Save(dir / "b.json");
  EXPECT_FALSE(std::filesystem::exists(leftover));
  EXPECT_TRUE(std::filesystem::exists(other));
  EXPECT_EQ(OpenDocument(dir / "b.json").session.FinalAction(105), kBackRight);
  EXPECT_EQ(OpenDocument(first.path).session.FinalAction(25), kStop);
  // The same bytes with another time stamp (a sync tool, touch; a file system
  // without stable inode numbers) are not someone else's work.
  std::filesystem::last_write_time(first.path, std::filesystem::file_time_type::clock::now() - std::chrono::hours(2));
  first.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{40, 50}, kStop));
  EXPECT_NO_THROW(first.Save());
}

TEST(Document, NewerSchemaGivesAClearMessage) {
  egonav::testing::TempDir dir;
  Document doc;
  doc.session = testing::MakeSession();
  doc.path = dir / "session.json";
  doc.Save();
  nlohmann::json j = ReadJsonFile(doc.path, "session");
  j["schema_version"] = dataset::kSessionSchemaVersion + 1;
  WriteJsonFile(doc.path, j);
  try {
    OpenDocument(doc.path);
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("newer egonav"), std::string::npos) << what;
    EXPECT_NE(what.find(doc.path.string()), std::string::npos) << what;
  }
}

TEST(Document, MovedVideoIsDetectedAndRelocatingKeepsLabels) {
  egonav::testing::TempDir dir;
  Document doc;
  doc.session = testing::MakeSession();
  doc.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 50}, kStop));
  EXPECT_TRUE(VideoMissing(doc.session));
  const auto moved = dir / "walk.mp4";
  std::ofstream(moved) << "x";
  doc.Do(RelocateVideo(doc.session, moved.string()));
  EXPECT_FALSE(VideoMissing(doc.session));
  EXPECT_EQ(doc.session.FinalAction(10), kStop);
  doc.Undo();
  EXPECT_TRUE(VideoMissing(doc.session));
  // Kept absolute, as processing writes it: a path typed relative to the
  // studio's folder had lost the video when the session was opened elsewhere.
  doc.Do(RelocateVideo(doc.session, "walk.mp4"));
  EXPECT_EQ(doc.session.source.path, (std::filesystem::current_path() / "walk.mp4").string());
}

}  // namespace
}  // namespace egonav::ui
