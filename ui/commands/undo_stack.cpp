#include "ui/commands/undo_stack.h"

namespace egonav::ui {

// Several commands recorded as one entry: applied in order, reverted backwards.
class UndoStack::Group : public Command {
 public:
  explicit Group(std::string description) : description_(std::move(description)) {}
  void Add(std::unique_ptr<Command> c, dataset::Session& session) {
    if (!children_.empty() && children_.back()->MergeWith(*c, session)) return;
    c->Apply(session);
    children_.push_back(std::move(c));
  }
  void Apply(dataset::Session& session) override {
    for (auto& c : children_) c->Apply(session);
  }
  void Revert(dataset::Session& session) override {
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->Revert(session);
  }
  // One step folded together (a stroke's paints merge into one): that step's
  // own words, which name its frames and values.
  std::string Describe() const override {
    if (children_.size() == 1) return children_.front()->Describe();
    return description_ + " (" + std::to_string(children_.size()) + " steps)";
  }

 private:
  std::string description_;
  std::vector<std::unique_ptr<Command>> children_;
};

void UndoStack::Push(std::unique_ptr<Command> command, dataset::Session& session) {
  if (!command) return;
  // A redo tail is discarded: the history branches here.
  if (cursor_ < entries_.size()) {
    entries_.resize(cursor_);
    if (clean_cursor_ > static_cast<int64_t>(cursor_)) clean_cursor_ = -1;
  }
  if (group_depth_ > 0) {
    if (!group_has_entry_) {
      auto group = std::make_unique<Group>(group_description_);
      group->Add(std::move(command), session);
      entries_.push_back(std::move(group));
      cursor_ = entries_.size();
      group_has_entry_ = true;
    } else {
      static_cast<Group&>(*entries_.back()).Add(std::move(command), session);
    }
    ++revision_;
    return;
  }
  command->Apply(session);
  entries_.push_back(std::move(command));
  cursor_ = entries_.size();
  ++revision_;
}

void UndoStack::BeginGroup(std::string description) {
  if (group_depth_++ == 0) {
    group_description_ = std::move(description);
    group_has_entry_ = false;
  }
}

void UndoStack::EndGroup() {
  if (group_depth_ > 0) --group_depth_;
}

bool UndoStack::Undo(dataset::Session& session) {
  if (!CanUndo() || InGroup()) return false;
  entries_[--cursor_]->Revert(session);
  ++revision_;
  return true;
}

bool UndoStack::Redo(dataset::Session& session) {
  if (!CanRedo() || InGroup()) return false;
  entries_[cursor_++]->Apply(session);
  ++revision_;
  return true;
}

void UndoStack::JumpTo(size_t applied, dataset::Session& session) {
  applied = std::min(applied, entries_.size());
  // Undo and Redo refuse inside an open group: then this does nothing (it
  // had spun for ever).
  while (cursor_ > applied && Undo(session)) {
  }
  while (cursor_ < applied && Redo(session)) {
  }
}

std::vector<std::string> UndoStack::History() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e->Describe());
  return out;
}

void UndoStack::Clear() {
  entries_.clear();
  cursor_ = 0;
  clean_cursor_ = 0;
  group_depth_ = 0;
  ++revision_;
}

}  // namespace egonav::ui
