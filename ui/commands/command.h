// An undoable edit of the document (a dataset::Session). Commands hold what
// they need to go both ways; the UndoStack applies them and keeps history.
#pragma once

#include <string>

#include "core/dataset/session.h"

namespace egonav::ui {

class Command {
 public:
  virtual ~Command() = default;
  virtual void Apply(dataset::Session& session) = 0;
  virtual void Revert(dataset::Session& session) = 0;
  // One line for the history list ("paint forward_left 120-180").
  virtual std::string Describe() const = 0;
  // Inside a group: absorbs `next` (pushed directly after this command) into
  // this one, applying its effect to `session`; false leaves both untouched.
  // Keeps one paint stroke a single correction instead of hundreds.
  virtual bool MergeWith(Command& next, dataset::Session& session) {
    (void)next;
    (void)session;
    return false;
  }
};

}  // namespace egonav::ui
