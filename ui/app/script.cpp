#include "ui/app/script.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <system_error>

#include "core/pipeline/assets.h"
#include "core/pipeline/export.h"
#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/util/text.h"
#include "ui/app/app_state.h"
#include "ui/commands/session_commands.h"
#include "ui/panels/panel.h"

namespace egonav::ui {

namespace {

void RequireDoc(const AppState& app, const std::string& cmd) {
  if (!app.doc) throw Error("script", cmd, "no session open (use 'open' or 'process' first)");
}

// The rest of the line, without the spaces (and a Windows line's '\r') around it.
std::string Rest(std::istringstream& in) {
  std::string rest;
  std::getline(in, rest);
  const auto b = rest.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return rest.substr(b, rest.find_last_not_of(" \t\r") - b + 1);
}

// A whole number written as one: "12", not "12.5" or "0x10" (which >> reads as 12 and 0).
bool ReadWhole(std::istringstream& in, int64_t& value) {
  std::string token;
  if (!(in >> token)) return false;
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// The line without a trailing comment: '#' after a space starts one, except
// in the free text of an instruction or prompt ("Find room #3").
std::string WithoutComment(const std::string& line) {
  std::istringstream in(line);
  std::string cmd;
  in >> cmd;
  if (cmd == "instruction" || cmd == "prompt") return line;  // their text may hold '#'
  for (size_t i = 1; i < line.size(); ++i)
    if (line[i] == '#' && (line[i - 1] == ' ' || line[i - 1] == '\t')) return line.substr(0, i);
  return line;
}

// Any field of the motion preset but its name and notes, validated like a
// preset file: a number, true|false, or one of an enum's names ("smoother
// kalman"). Errors name the line ("set kalman_q -1: must be > 0"), not the
// preset's field.
void SetMotionParameter(motion::MotionOptions& o, const std::string& key, const std::string& value,
                        const std::string& line) {
  nlohmann::json j = motion::ToJson(o);
  if (key == "name" || key == "notes" || key == "v_unit")
    throw Error("script", line, "'" + key + "' is not set by a script (it describes the preset; v_unit follows forward_signal)");
  if (!j.contains(key))
    throw Error("script", line, "unknown motion parameter '" + key + "' (expected a field of the preset)");
  nlohmann::json& field = j[key];
  if (field.is_boolean()) {
    if (value != "true" && value != "false") throw Error("script", line, "takes true or false");
    field = value == "true";
  } else if (field.is_number()) {
    double number = 0;
    std::istringstream in(value);
    if (!(in >> number) || !(in >> std::ws).eof()) throw Error("script", line, "takes a number");
    if (field.is_number_integer()) {
      if (number != std::round(number) || std::abs(number) > std::numeric_limits<int>::max())
        throw Error("script", line, "takes a whole number");
      field = static_cast<int>(number);
    } else {
      field = number;
    }
  } else {
    field = value;  // an enum: MotionOptionsFromJson names the values it knows
  }
  j.erase("v_unit");  // follows forward_signal, which the line may change
  try {
    o = motion::MotionOptionsFromJson(j, "");
  } catch (const Error& e) {
    const std::string field_prefix = "field '" + key + "' ";
    const std::string& problem = e.problem();
    throw Error("script", line, problem.rfind(field_prefix, 0) == 0 ? problem.substr(field_prefix.size()) : problem);
  }
}

// The open session's motion warnings, after a line changed the preset: the
// relabelling's own (the preset at the video's rate, the mounting), which the
// Review tab lists.
void WarnAboutPreset(const AppState& app, const std::string& line, const ScriptHooks& hooks) {
  if (!hooks.warning) return;
  const std::string prefix = dataset::kMotionWarningPrefix;
  for (const std::string& w : app.doc->session.warnings)
    if (w.rfind(prefix, 0) == 0) hooks.warning(line + ": " + w.substr(prefix.size()));
}

// A side tab by its title, as the panels give it; an unknown one is an error
// (it had selected nothing, in silence).
std::string SideTabNamed(const std::string& name, const std::string& line) {
  std::string known;
  for (const auto& panel : MakeDefaultPanels()) {
    if (panel->Slot() != PanelSlot::kSide) continue;
    const std::string title = panel->Title();
    if (name.size() == title.size() &&
        std::equal(name.begin(), name.end(), title.begin(), [](char a, char b) { return std::tolower(a) == std::tolower(b); }))
      return title;  // "tab review" is the Review tab
    known += (known.empty() ? "" : ", ") + std::string(panel->Title());
  }
  throw Error("script", line, "no side tab '" + name + "' (" + known + ")");
}

// A frame range cut to the session's frames: a paint past the end had stored
// a correction of frames that do not exist. Nothing left is an error.
// "(0 to 599)": the session's frames, for errors.
std::string SessionFrames(const AppState& app) {
  return "(" + std::to_string(app.first_frame()) + " to " + std::to_string(app.first_frame() + app.frame_count() - 1) +
         ")";
}

dataset::FrameRange WithinSession(const AppState& app, dataset::FrameRange range, const std::string& line) {
  const int64_t first = app.first_frame(), end = first + app.frame_count();
  const dataset::FrameRange cut{std::max(range.begin, first), std::min(range.end, end)};
  if (cut.end <= cut.begin) throw Error("script", line, "no frame of the session " + SessionFrames(app) + " in it");
  return cut;
}

// The episode a line edits: the selected one if `wanted` holds for it, else
// the first that it holds for (a script selects no episode: 'frame 120' then
// 'instruction ...' had set the first episode's), else the selected one
// (trim and split then say what is wrong). The choice stays selected.
size_t EpisodeWhere(AppState& app, const std::string& line,
                    const std::function<bool(const dataset::Episode&)>& wanted) {
  const auto& episodes = app.doc->session.episodes;
  if (episodes.empty()) throw Error("script", line, "the session has no episode");
  size_t& selected = app.view.episode;
  if (selected < episodes.size() && wanted(episodes[selected])) return selected;
  for (size_t i = 0; i < episodes.size(); ++i)
    if (wanted(episodes[i])) return selected = i;
  return selected;
}

// The episode holding the current frame, for lines that edit "this frame's
// episode"; a frame between episodes is an error (it had edited the selected
// episode, which the line's author may not be looking at).
size_t EpisodeOfCurrentFrame(AppState& app, const std::string& line) {
  const int64_t f = app.view.frame;
  const size_t episode = EpisodeWhere(app, line, [&](const dataset::Episode& e) { return e.range.Contains(f); });
  if (episode >= app.doc->session.episodes.size() || !app.doc->session.episodes[episode].range.Contains(f)) {
    std::string ranges;
    for (const dataset::Episode& e : app.doc->session.episodes)
      ranges += (ranges.empty() ? "" : ", ") + e.id + " " + std::to_string(e.range.begin) + "-" +
                std::to_string(e.range.end - 1);
    throw Error("script", line, "frame " + std::to_string(f) + " is in no episode (" + ranges +
                                    "): go to one of their frames with 'frame N' first");
  }
  return episode;
}

void WaitForJob(AppState& app) {
  app.job.Join();
  app.PollJobs();
  if (!app.error_message.empty()) {
    std::string e = app.error_message;
    app.error_message.clear();
    throw Error(e);
  }
}

// No one answers the studio's questions about the video in a script: it
// carries on without frames (labels and plots still render), or with the
// other file that is there, and says so in the log. A 'video PATH
// [same-recording]' line points the session elsewhere.
void SettleVideoQuestion(AppState& app) {
  if (!app.doc) return;
  if (app.video_missing) {
    app.Notify("video not found: " + app.doc->session.source.path);
    app.video_missing = false;
  }
  app.video_other_file_kept = true;  // OpenVideo noted it in the log
}

}  // namespace

void RunScriptLine(AppState& app, const std::string& written, const ScriptHooks& hooks) {
  const std::string line = WithoutComment(written);
  const uint64_t notified_before = app.notifications;
  std::istringstream in(line);
  std::string cmd;
  if (!(in >> cmd) || cmd[0] == '#') return;
  // `usage` is the command as it must be written; arguments it does not name are an error too.
  auto check = [&](bool ok, const char* usage) {
    std::string extra;
    if (ok && in >> extra) throw Error("script", line, "unexpected '" + extra + "' (expected '" + usage + "')");
    if (!ok) throw Error("script", line, std::string("expected '") + usage + "'");
  };
  if (cmd == "open") {
    std::filesystem::path path = Rest(in);
    check(!path.empty(), "open SESSION.json");
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      // A process output folder, as egonav-gui takes it.
      if (!std::filesystem::exists(path / "session.json", ec))
        throw Error("script", line, "the folder holds no session.json (a process output folder does)");
      path /= "session.json";
    } else if (video::HasVideoExtension(path)) {
      // Said as what to type, rather than "not valid JSON".
      throw Error("script", line, "opens a session JSON; a video is processed first: 'process VIDEO SESSION.json'");
    }
    // No one to ask: unsaved edits are not dropped in silence.
    if (app.doc && app.doc->dirty())
      throw Error("script", line,
                  "the open session has unsaved changes (add 'save' before opening another, or 'undo' them)");
    app.OpenSession(path);
    if (!app.recovery_offer.empty() && hooks.warning)  // the studio's Recover question; 'save' refuses to drop it
      hooks.warning(line + ": " + AutosavePath(app.recovery_offer).string() +
                    " holds edits that were never saved (a studio that crashed?); left as it is: open the session "
                    "in the studio to recover or discard them");
    app.recovery_offer.clear();
  } else if (cmd == "process") {
    std::string video, out;
    check(static_cast<bool>(in >> video >> out), "process VIDEO SESSION.json");
    // The studio asks before the new session replaces an edited one; no one answers here.
    if (app.doc && app.doc->dirty())
      throw Error("script", line,
                  "the open session has unsaved changes (add 'save' before processing another, or 'undo' them)");
    app.StartProcessing(video, out);
    WaitForJob(app);
    // What `egonav process` warns about: a video that ended early, VO
    // failures, where the session it replaced was kept.
    if (hooks.warning && app.doc)
      for (const std::string& w : app.doc->session.warnings) hooks.warning(line + ": " + w);
  } else if (cmd == "frame") {
    int64_t f;
    check(ReadWhole(in, f), "frame N");
    RequireDoc(app, cmd);
    if (f < app.first_frame() || f >= app.first_frame() + app.frame_count())
      throw Error("script", line, "not a frame of the session " + SessionFrames(app));
    app.SetFrame(f);
  } else if (cmd == "paint") {
    int64_t b, e;
    std::string action;
    check(ReadWhole(in, b) && ReadWhole(in, e) && static_cast<bool>(in >> action) && e > b,
          "paint FIRST END ACTION, END past FIRST, ACTION e.g. forward_left");
    RequireDoc(app, cmd);
    app.doc->Do(std::make_unique<PaintActionCommand>(WithinSession(app, {b, e}, line), motion::ActionFromString(action)));
  } else if (cmd == "clear") {
    int64_t b, e;
    check(ReadWhole(in, b) && ReadWhole(in, e) && e > b, "clear FIRST END, END past FIRST");
    RequireDoc(app, cmd);
    app.doc->Do(ClearCorrections(WithinSession(app, {b, e}, line)));
  } else if (cmd == "instruction") {
    const std::string text = Rest(in);
    check(!Trimmed(text).empty(), "instruction TEXT");  // an empty line had cleared the instruction
    RequireDoc(app, cmd);
    app.doc->Do(SetInstruction(app.doc->session, EpisodeOfCurrentFrame(app, line), text));
  } else if (cmd == "tag") {
    // A tag of the current frame's episode, as the Episodes tab sets it;
    // without a value, the tag is removed.
    std::string key;
    in >> key;
    const std::string value = Trimmed(Rest(in));  // the rest of the line: "red apple"
    check(!key.empty(), "tag KEY [VALUE] (fruit, goal, start, condition, source or any key)");
    RequireDoc(app, cmd);
    const size_t episode = EpisodeOfCurrentFrame(app, line);
    auto tags = app.doc->session.episodes[episode].tags;
    if (value.empty()) {
      if (!tags.erase(key)) throw Error("script", line, "the episode has no tag '" + key + "' to remove");
    } else {
      tags[key] = value;
    }
    app.doc->Do(SetTags(app.doc->session, episode, tags));
  } else if (cmd == "prompt") {
    // A prompt for some frames of an episode, beside its instruction (it had
    // been another name for `instruction`, and replaced it).
    int64_t b, e;
    const bool frames = ReadWhole(in, b) && ReadWhole(in, e) && e > b;
    const std::string text = frames ? Rest(in) : "";  // the rest of the line
    check(frames && !Trimmed(text).empty(), "prompt FIRST END TEXT, END past FIRST");
    RequireDoc(app, cmd);
    const dataset::FrameRange range = WithinSession(app, {b, e}, line);
    const size_t episode = EpisodeWhere(app, line, [&](const dataset::Episode& ep) {
      return ep.range.begin <= range.begin && range.end <= ep.range.end;
    });
    auto prompts = app.doc->session.episodes[episode].prompts;
    prompts.push_back({range, text});
    app.doc->Do(SetPrompts(app.doc->session, episode, prompts));
  } else if (cmd == "set") {
    std::string key, value;
    check(static_cast<bool>(in >> key >> value), "set FIELD VALUE");
    RequireDoc(app, cmd);
    motion::MotionOptions o = app.doc->session.motion;
    SetMotionParameter(o, key, value, line);
    app.doc->Do(std::make_unique<SetMotionOptionsCommand>(o, key));
    WarnAboutPreset(app, line, hooks);
  } else if (cmd == "preset") {
    const std::string name = Rest(in);
    check(!name.empty(), "preset NAME|FILE");
    RequireDoc(app, cmd);
    app.doc->Do(std::make_unique<SetMotionOptionsCommand>(pipeline::LoadPreset(name), "preset " + name));
    WarnAboutPreset(app, line, hooks);
  } else if (cmd == "trim") {
    int64_t b, e;
    check(ReadWhole(in, b) && ReadWhole(in, e), "trim FIRST END");
    RequireDoc(app, cmd);
    const size_t episode = EpisodeWhere(
        app, line, [&](const dataset::Episode& ep) { return ep.range.begin <= b && e <= ep.range.end; });
    app.doc->Do(TrimEpisode(app.doc->session, episode, {b, e}));
  } else if (cmd == "split") {
    int64_t f;
    check(ReadWhole(in, f), "split FRAME");
    RequireDoc(app, cmd);
    // After a first split, a second one further on is in the new part.
    const size_t episode =
        EpisodeWhere(app, line, [&](const dataset::Episode& e) { return f > e.range.begin && f < e.range.end; });
    app.doc->Do(SplitEpisode(app.doc->session, episode, f));
  } else if (cmd == "undo") {
    check(true, "undo");
    RequireDoc(app, cmd);
    // A script that undoes more than it did has lost count: said, not ignored.
    if (!app.doc->undo.CanUndo()) throw Error("script", line, "nothing to undo");
    app.doc->Undo();
  } else if (cmd == "redo") {
    check(true, "redo");
    RequireDoc(app, cmd);
    if (!app.doc->undo.CanRedo()) throw Error("script", line, "nothing to redo");
    app.doc->Redo();
  } else if (cmd == "save") {
    RequireDoc(app, cmd);
    const std::string path = Rest(in);
    // A save drops the session's autosave; one left by a studio that crashed
    // holds edits nobody saved, which the studio offers to recover.
    const std::filesystem::path target = path.empty() ? app.doc->path : std::filesystem::path(path);
    if (!app.doc->recovered && !app.doc->autosaved && !target.empty())
      if (const auto autosave = FindRecovery(target))
        throw Error("script", line,
                    autosave->string() + " holds edits that were never saved (a studio that crashed?); saving "
                    "would drop them: open the session in the studio to recover or discard them first");
    path.empty() ? app.Save() : app.SaveAs(path);
  } else if (cmd == "export") {
    std::string format, dir, replace;
    const bool ok = static_cast<bool>(in >> format >> dir) && (!(in >> replace) || replace == "overwrite");
    check(ok, "export aloha|hdf5|folder|tum|all DIR [overwrite]");
    RequireDoc(app, cmd);
    // Said in the script's terms (the exporter's own error names egonav export's --video).
    if (format != "tum" && VideoMissing(app.doc->session))
      throw Error("script", line,
                  "the session's video is not at " + app.doc->session.source.path +
                      " (moved?); give its new location with a 'video PATH' line first");
    if (format != "tum")
      if (const std::string other = pipeline::OtherVideoThanProcessed(app.doc->session, app.doc->session.source.path);
          !other.empty())
        throw Error("script", line,
                    "the session's video " + app.doc->session.source.path + " " + other +
                        "; if it is a remuxed or re-encoded copy of the same recording, say so with a 'video " +
                        app.doc->session.source.path + " same-recording' line first");
    // As `egonav export`: an earlier export there is replaced only when the line says so.
    app.StartExport(format, dir, /*replace_earlier=*/replace == "overwrite");
    WaitForJob(app);
    if (hooks.warning)
      for (const std::string& w : pipeline::ExportWarnings(app.doc->session, GuiExportOptions(format), dir))
        hooks.warning(line + ": " + w);
  } else if (cmd == "video") {
    // The studio's "Video not found" prompt: the session's video moved.
    // 'video PATH same-recording': a remuxed or re-encoded copy, as egonav export --same-recording.
    std::string path = Rest(in);
    const std::string kSameRecording = " same-recording";
    const bool same_recording = path.size() > kSameRecording.size() &&
                                path.compare(path.size() - kSameRecording.size(), kSameRecording.size(), kSameRecording) == 0;
    if (same_recording) path.resize(path.size() - kSameRecording.size());
    check(!path.empty(), "video PATH [same-recording]");
    RequireDoc(app, cmd);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw Error("script", line, "no video file there");
    if (const std::string other = pipeline::OtherVideoThanProcessed(app.doc->session, path); !other.empty()) {
      if (!same_recording)
        throw Error("script", line, other + " (a remuxed or re-encoded copy of the same recording: end the line with same-recording)");
      if (const std::string differences = pipeline::RecordingDifferences(app.doc->session, path); !differences.empty())
        throw Error("script", line, "is not the recording processed as " + app.doc->session.source.path + ": " + differences);
    }
    app.Do(RelocateVideo(app.doc->session, path, same_recording));
    if (app.video_missing || !app.frames) app.OpenVideo();  // else Do's Refresh reopened it
    // The status bar shows the newest message: it had gone on saying "video not found".
    if (app.frames) app.Notify("video: " + app.doc->session.source.path);
  } else if (cmd == "select") {
    int64_t b, e;
    check(ReadWhole(in, b) && ReadWhole(in, e) && e > b, "select FIRST END, END past FIRST");
    RequireDoc(app, cmd);
    app.view.selection = WithinSession(app, {b, e}, line);
  } else if (cmd == "brush") {
    std::string action;
    check(static_cast<bool>(in >> action), "brush ACTION");
    app.view.paint_action = motion::ActionFromString(action).Index();
  } else if (cmd == "tab") {
    app.view.side_tab = SideTabNamed(Rest(in), line);
  } else if (cmd == "tool") {
    std::string t;
    check(static_cast<bool>(in >> t) && (t == "paint" || t == "select" || t == "scrub"), "tool paint|select|scrub");
    app.view.tool = t == "paint" ? Tool::kPaint : t == "select" ? Tool::kSelect : Tool::kScrub;
  } else if (cmd == "overlays") {
    std::string on;
    check(static_cast<bool>(in >> on) && (on == "on" || on == "off"), "overlays on|off");
    SetAllOverlays(app.view, on == "on");
  } else if (cmd == "help") {
    std::string on;
    check(static_cast<bool>(in >> on) && (on == "on" || on == "off"), "help on|off");
    app.view.show_help = on == "on";
  } else if (cmd == "messages") {
    std::string on;
    check(static_cast<bool>(in >> on) && (on == "on" || on == "off"), "messages on|off");
    app.view.show_messages = on == "on";
  } else if (cmd == "review") {
    std::string where;
    check(static_cast<bool>(in >> where) && (where == "next" || where == "prev"), "review next|prev");
    RequireDoc(app, cmd);
    ReviewJump(app, where == "next" ? +1 : -1);
  } else if (cmd == "screenshot") {
    const std::string path = Rest(in);
    check(!path.empty(), "screenshot PNG");
    if (!hooks.screenshot) throw Error("script", line, "screenshots need the studio's renderer (egonav-gui --script)");
    hooks.screenshot(path);
  } else {
    std::string lower = cmd;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    throw Error("script", cmd,
                "unknown command" + (lower != cmd ? " (commands are lower case: '" + lower + "')" : std::string()) +
                    "; the commands are listed at the top of ui/app/script.h and in the README");
  }
  app.Refresh();
  SettleVideoQuestion(app);  // also after an undo or redo of a relocation, which reopens the video
  // What the studio says about the video and its overlays (not found, another
  // file, unreadable, no feature log), which its status bar would show.
  if (hooks.warning) {
    const uint64_t added = std::min<uint64_t>(app.notifications - notified_before, app.log.size());
    for (size_t i = app.log.size() - added; i < app.log.size(); ++i) {
      const std::string& message = app.log[i];
      if (message.rfind("video", 0) == 0 || message.rfind("overlays: ", 0) == 0) hooks.warning(line + ": " + message);
    }
  }
}

void RunScript(AppState& app, const std::filesystem::path& script, const ScriptHooks& hooks) {
  std::error_code ec;
  if (std::filesystem::is_directory(script, ec)) throw Error("script", script.string(), "is a folder, not a script file");
  std::ifstream in(script);
  if (!in)
    throw Error("script", script.string(), std::filesystem::exists(script, ec) ? "cannot be read" : "does not exist");
  std::string line;
  int n = 1;
  ScriptHooks located = hooks;
  if (hooks.warning)
    located.warning = [&](const std::string& w) { hooks.warning(script.string() + ":" + std::to_string(n) + ": " + w); };
  for (; std::getline(in, line); ++n) {
    try {
      RunScriptLine(app, line, located);
    } catch (const Error& e) {
      // The line's own errors already say "script: "; said once.
      std::string message = e.what();
      if (message.rfind("script: ", 0) == 0) message.erase(0, 8);
      throw Error("script", script.string() + ":" + std::to_string(n), message);
    }
  }
}

}  // namespace egonav::ui
