// Undo/redo over a session: a stack of commands with a history list, groups
// that fold many small steps (one paint stroke, one slider drag) into one
// entry, and a "clean" mark for unsaved-changes prompts.
//
//   UndoStack undo;
//   undo.Push(std::make_unique<PaintActionCommand>(range, action), session);
//   undo.BeginGroup("paint stroke");  ... many Push ...  undo.EndGroup();
//   undo.Undo(session); undo.Redo(session);
//   undo.MarkClean();  // after saving; IsClean() says whether the file is current
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ui/commands/command.h"

namespace egonav::ui {

class UndoStack {
 public:
  // Applies `command` and records it (inside an open group, as part of it).
  // Clears the redo tail. Exceptions from Apply propagate and record nothing.
  void Push(std::unique_ptr<Command> command, dataset::Session& session);

  // Everything pushed until the matching EndGroup becomes one undo entry
  // described by `description`. Groups nest; only the outermost one counts.
  void BeginGroup(std::string description);
  void EndGroup();
  bool InGroup() const { return group_depth_ > 0; }

  bool CanUndo() const { return cursor_ > 0; }
  bool CanRedo() const { return cursor_ < entries_.size(); }
  bool Undo(dataset::Session& session);
  bool Redo(dataset::Session& session);
  // Undoes or redoes until `applied` entries are applied (history list clicks).
  void JumpTo(size_t applied, dataset::Session& session);

  // Descriptions of all entries, oldest first; the first `applied()` are in effect.
  std::vector<std::string> History() const;
  size_t applied() const { return cursor_; }
  size_t size() const { return entries_.size(); }

  void MarkClean() { clean_cursor_ = static_cast<int64_t>(cursor_); }
  bool IsClean() const { return clean_cursor_ == static_cast<int64_t>(cursor_); }
  // Increments on every change of the document through this stack; views
  // compare it to know when to rebuild derived data.
  uint64_t revision() const { return revision_; }
  void Clear();

 private:
  class Group;
  std::vector<std::unique_ptr<Command>> entries_;
  size_t cursor_ = 0;  // entries_[0, cursor_) are applied
  int64_t clean_cursor_ = 0;
  int group_depth_ = 0;
  bool group_has_entry_ = false;
  std::string group_description_;
  uint64_t revision_ = 0;
};

}  // namespace egonav::ui
