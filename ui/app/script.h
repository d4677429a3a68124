// `egonav-gui --script FILE`: the GUI's edits without a person. One command
// per line; '#' at a line's start or after a space starts a comment (not in
// the text of instruction / prompt); errors name the file and line and say
// how the command is written. Frame numbers are whole numbers. An edit of an
// episode applies to the one that holds its frames: `instruction` to the
// episode of the current frame (`frame N` first), `trim` and `split` to the
// one holding the frames they name.
//
//   open out/session.json        process walk.mp4 out/session.json (waits)
//   frame 1200                   paint 100 200 stop_straight
//   clear 150 160                instruction Find the red apple.
//   prompt 300 420 Turn left at the shelf. (a prompt for those frames of their episode)
//   tag fruit red apple (a tag of the current frame's episode; `tag fruit` alone removes it)
//   set turn_threshold 0.4 (any preset field: number, true|false, enum name)   preset head-worn (name or file)
//   trim 30 900                  split 450
//   undo | redo                  save [PATH]      export aloha|folder DIR [overwrite] (waits)
//   screenshot shot.png          tool paint|scrub|select    overlays on|off
//   select 100 200 (selection)   brush stop_straight         tab Review (side tab to show)
//   help on|off (shortcut overlay)   review next|prev (the review queue, as N / P)
//   messages on|off (the Messages window: every message in full)
//   video NEW/PATH.mp4 (the session's video moved: the studio's "Video not found" prompt)
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace egonav::ui {

class AppState;

struct ScriptHooks {
  std::function<void(const std::filesystem::path&)> screenshot;  // renders the full UI to a PNG
  // Told what a line did that its author may not mean: the session's motion
  // warnings after `set` or `preset` (as the Review tab lists them), where
  // `process` kept the session it replaced, what `export` repeats or
  // exports twice. RunScript prefixes "FILE:LINE: ".
  std::function<void(const std::string&)> warning;
};

void RunScriptLine(AppState& app, const std::string& line, const ScriptHooks& hooks);
void RunScript(AppState& app, const std::filesystem::path& script, const ScriptHooks& hooks);

}  // namespace egonav::ui
