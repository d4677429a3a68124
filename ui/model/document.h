// The open document: a session, where it lives on disk, and its undo history.
// View settings (current frame, zoom, visible layers) live apart, in ViewState.
//
//   Document doc = OpenDocument("out/session.json");   // throws Error with a clear line
//   doc.Do(std::make_unique<PaintActionCommand>(range, action));
//   doc.Save();                                           // atomic; clears the dirty mark
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/dataset/session.h"
#include "core/util/atomic_file.h"
#include "ui/commands/undo_stack.h"
#include "ui/model/autosave_writer.h"

namespace egonav::ui {

// One version of a file's contents: the stamp says "unchanged" at once; a
// stamp that moved (a file system without stable inode numbers, exFAT or
// sshfs; a sync tool rewriting the same bytes) is confirmed by the contents.
struct DiskVersion {
  FileStamp stamp;
  size_t content_hash = 0;
};
std::optional<DiskVersion> DiskVersionOf(const std::filesystem::path& path);  // nullopt: no such file

// Whether two paths name one file, also when one of them does not exist yet.
bool SameFile(const std::filesystem::path& a, const std::filesystem::path& b);

struct Document {
  dataset::Session session;
  std::filesystem::path path;  // empty: never saved
  UndoStack undo;
  // Set when the document was read from an autosave (crash recovery): it
  // differs from the file at `path` until saved.
  bool recovered = false;
  // An autosave of this document's unsaved edits is on disk or being written
  // (set by whoever wrote it). Once the edits are undone back to the saved
  // state it is stale: kept, the next start would offer to restore the
  // undone edits.
  bool autosaved = false;
  // undo.revision() when the last autosave was written or queued: nothing
  // new to autosave while it has not moved.
  std::optional<uint64_t> autosaved_revision;
  // The file at `path` as this document last read or wrote it: a save over a
  // file someone else wrote since (another studio window, a script, egonav
  // process) is refused rather than dropping their work. Unset: not checked.
  std::optional<DiskVersion> on_disk;

  // Whether the file at `path` holds other bytes than this document last read
  // or wrote there (not when it is gone: a save makes it again).
  bool ChangedOnDisk() const;

  void Do(std::unique_ptr<Command> command) { undo.Push(std::move(command), session); }
  bool Undo() { return undo.Undo(session); }
  bool Redo() { return undo.Redo(session); }
  bool dirty() const { return recovered || !undo.IsClean(); }
  // For the status bar: "not saved yet" (no file), "unsaved changes" or "saved".
  const char* SaveState() const;
  // Saves to `to` (default: path) atomically, removes the autosave, and marks
  // clean. Throws Error when `path` changed on disk since it was read (see
  // on_disk).
  void Save(const std::filesystem::path& to = {});
  // Writes the autosave of the unsaved edits (WriteAutosave) and notes that
  // this document wrote it; waits for a background autosave first.
  void Autosave();
  // Autosave without waiting: the session is copied and written on the
  // autosave writer's thread. Its errors come from TakeAutosaveError().
  void AutosaveInBackground();
  // Waits until no background autosave is being written or waiting: before
  // the autosave file is removed or the document's path changes, so that no
  // late write brings the autosave back.
  void FinishAutosave();
  std::string TakeAutosaveError();
  // The background autosave's writer (made on first use).
  AutosaveWriter& autosave_writer();
  // Removes the autosave this document wrote once it holds nothing unsaved.
  void DropStaleAutosave();

 private:
  std::unique_ptr<AutosaveWriter> autosave_writer_;  // made on the first background autosave
};

// Reads a session file. A schema newer than this build gives a clear Error
// ("written by a newer egonav (schema 3); this build reads schema 1 ...").
dataset::Session ReadSessionFile(const std::filesystem::path& path);
Document OpenDocument(const std::filesystem::path& path);

// Autosave lives next to the session: "<path>.autosave". Written atomically.
std::filesystem::path AutosavePath(const std::filesystem::path& session_path);
void WriteAutosave(const Document& doc);
// The autosave of `session_path` if one exists and is newer than the session
// file (what a crash left behind), else nullopt.
std::optional<std::filesystem::path> FindRecovery(const std::filesystem::path& session_path);
// What the recovery dialog says: which file, when the autosave and the file
// were written (local time) and how far apart, so that a curator can tell an
// hour of edits from a stale leftover.
std::string DescribeRecovery(const std::filesystem::path& session_path);
// Opens the autosave in place of the session; `path` stays the session's path.
Document RecoverDocument(const std::filesystem::path& session_path);

// True when the session's source video is not where the session says.
bool VideoMissing(const dataset::Session& session);

}  // namespace egonav::ui
