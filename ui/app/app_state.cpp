#include "ui/app/app_state.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <malloc.h>
#include <optional>
#include <utility>

#include "core/dataset/episodes.h"
#include "core/dataset/export_common.h"
#include "core/geometry/rotation.h"
#include "core/pipeline/assets.h"
#include "core/pipeline/export.h"
#include "core/pipeline/export_manifest.h"
#include "core/pipeline/outputs.h"
#include "core/pipeline/process.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text.h"
#include "core/video/frame_source.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/theme.h"

namespace egonav::ui {

namespace fs = std::filesystem;

namespace {
// The studio's settings folder: $XDG_CONFIG_HOME/egonav, else ~/.config/egonav.
fs::path ConfigFolder() {
  // XDG: an unset, empty or relative XDG_CONFIG_HOME is ignored.
  auto absolute_env = [](const char* name) -> std::optional<fs::path> {
    const char* value = std::getenv(name);
    if (!value || !*value || !fs::path(value).is_absolute()) return std::nullopt;
    return fs::path(value);
  };
  fs::path dir = absolute_env("XDG_CONFIG_HOME").value_or(
      absolute_env("HOME") ? *absolute_env("HOME") / ".config" : fs::temp_directory_path());
  return dir / "egonav";
}

fs::path RecentFilesPath() { return ConfigFolder() / "recent.txt"; }
fs::path UiScalePath() { return ConfigFolder() / "ui_scale.txt"; }

std::vector<float> Column(const dataset::Session& s, double motion::FrameSignals::*field) {
  std::vector<float> out(s.frames.size());
  for (size_t k = 0; k < s.frames.size(); ++k) out[k] = static_cast<float>(s.frames[k].signals.*field);
  return out;
}

// The same, NaN where VO measured nothing (failed): the plots leave a gap
// there rather than draw the value held through it as if measured.
std::vector<float> MeasuredColumn(const dataset::Session& s, double motion::FrameSignals::*field) {
  std::vector<float> out = Column(s, field);
  for (size_t k = 0; k < s.frames.size(); ++k)
    if (!s.frames[k].motion.rotation_valid && s.frames[k].vo.status == vo::FrameStatus::kFailed)
      out[k] = std::numeric_limits<float>::quiet_NaN();
  return out;
}

// How far a signal goes from 0: the filtered one's extreme, and where the
// clipped one has spikes (held at the clip limit), its 99th percentile.
double SignalReach(const std::vector<float>& clipped, const std::vector<float>& filtered) {
  double reach = 0;
  for (float x : filtered)
    if (std::isfinite(x)) reach = std::max(reach, static_cast<double>(std::abs(x)));
  std::vector<float> size;
  size.reserve(clipped.size());
  for (float x : clipped)
    if (std::isfinite(x)) size.push_back(std::abs(x));
  if (!size.empty()) {
    const auto at = size.begin() + static_cast<std::ptrdiff_t>((size.size() - 1) * 99 / 100);
    std::nth_element(size.begin(), at, size.end());
    reach = std::max(reach, static_cast<double>(*at));
  }
  return reach;
}

}  // namespace

void ComputePaths(const dataset::Session& s, const std::vector<motion::Action>& labels,
                  std::vector<std::array<double, 2>>& vo, std::vector<std::array<double, 2>>& unicycle) {
  const Eigen::Matrix3d robot_from_cam = geometry::RobotFromCamera(s.mounting.pitch_down_rad, s.mounting.roll_rad);
  vo.resize(s.frames.size());
  unicycle.resize(s.frames.size());
  double x = 0, y = 0, th = 0;
  for (size_t k = 0; k < s.frames.size(); ++k) {
    const Eigen::Vector3d p = robot_from_cam * s.frames[k].world_from_cam.translation();
    vo[k] = {p.x(), p.y()};
    if (k > 0 && k - 1 < labels.size()) {
      const double dt = s.frames[k].t_s - s.frames[k - 1].t_s;
      const auto cmd = motion::ToBaseCommand(labels[k - 1], s.motion.forward_speed_m_s, s.motion.turn_rate_rad_s);
      x += cmd.linear_m_s * std::cos(th) * dt;
      y += cmd.linear_m_s * std::sin(th) * dt;
      th += cmd.angular_rad_s * dt;
    }
    unicycle[k] = {x, y};
  }
}

namespace {
double PathLength(const std::vector<std::array<double, 2>>& pts) {
  double length = 0;
  for (size_t k = 1; k < pts.size(); ++k) {  // sqrt, not std::hypot: it runs over every frame
    const double dx = pts[k][0] - pts[k - 1][0], dy = pts[k][1] - pts[k - 1][1];
    length += std::sqrt(dx * dx + dy * dy);
  }
  return length;
}
}  // namespace

void PlaceVoOnUnicycle(const std::vector<std::array<double, 2>>& vo, const std::vector<std::array<double, 2>>& unicycle,
                       std::vector<std::array<double, 2>>& placed, double& scale) {
  const double vo_length = PathLength(vo), uni_length = PathLength(unicycle);
  scale = vo_length > 1e-9 && uni_length > 1e-9 ? uni_length / vo_length : 1.0;
  placed.resize(vo.size());
  for (size_t k = 0; k < vo.size(); ++k)
    placed[k] = {unicycle[0][0] + (vo[k][0] - vo[0][0]) * scale, unicycle[0][1] + (vo[k][1] - vo[0][1]) * scale};
}

AppState::AppState() {
  std::ifstream in(RecentFilesPath());
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) recent_files.push_back(line);
}

AppState::Redraw AppState::RedrawPolicy() const {
  if (view.playing) return Redraw::kContinuous;
  // A running proxy job: its progress is in the status bar, and its end opens the proxy.
  if (job.running() || proxy_job.running() || awaiting_background) return Redraw::kSoon;
  return Redraw::kOnInput;
}

AppState::~AppState() {
  job.Cancel();  // a job may still read the document
  job.Join();
  CloseDocument();
}

void AppState::OpenSession(const fs::path& path) {
  SetDocument(OpenDocument(path));
  AddRecent(path);
  if (FindRecovery(path)) recovery_offer = path;
}

void AppState::OpenSessionAsking(const fs::path& path) {
  auto open = [this, path] {
    try {
      OpenSession(path);
    } catch (const std::exception& e) {
      ShowError(e.what());
    }
  };
  CommitPendingEdit();  // text being typed is an unsaved change too
  if (doc && doc->dirty()) {
    pending_replace = open;
    // Rewritten since it was opened (processing onto it): saving there would destroy the new one.
    pending_replace_is_own_file = SameFile(doc->path, path) && doc->ChangedOnDisk();
    pending_replace_what = pending_replace_is_own_file
                               ? path.string() + " now holds a new session; opening it"
                               : "Opening " + path.string();
    return;
  }
  open();
}

void AppState::KeepEditsAndQuit() {
  CommitPendingEdit();
  if (doc && doc->dirty() && !doc->path.empty()) {
    try {
      doc->Autosave();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "egonav-gui: the unsaved edits could not be kept: %s\n", e.what());
    }
  }
  quit = true;
}

void AppState::DiscardChanges() {
  if (!doc || doc->path.empty()) return;
  doc->FinishAutosave();
  std::error_code ec;
  fs::remove(AutosavePath(doc->path), ec);
}

namespace {
// A closed video leaves hundreds of MB of decoded frames and a session's
// per-frame arrays on glibc's free lists, which it keeps; hand them back so
// that opening another video does not add to the resident size.
void ReturnFreedMemory() { malloc_trim(0); }
}  // namespace

void AppState::SetDocument(Document d) {
  CloseDocument();
  doc.emplace(std::move(d));
  view = ViewState{};
  view.axis.SetLimit(static_cast<double>(frame_count()));
  view.frame = first_frame();
  Refresh();
  OpenVideo();
}

void AppState::CloseDocument() {
  // An edit being typed belongs to the document it was typed in: never
  // applied to the next one (a processed session had received it).
  commit_pending_edit = nullptr;
  StopScrubProxy();
  frames.reset();
  ++video_serial;
  ++document_serial;
  inspections.reset();
  thumbnails.reset();
  doc.reset();
  derived = DerivedData{};
  ReturnFreedMemory();
}

namespace {
// What OpenVideo opened, to notice an undo, redo or history jump that points
// the session at another video (a relocation undone).
std::string SourceKey(const Document* doc) {
  return doc ? doc->session.source.path + '\n' + doc->session.source.fingerprint : std::string();
}
}  // namespace

void AppState::OpenVideo() {
  opened_source_ = SourceKey(doc ? &*doc : nullptr);
  StopScrubProxy();
  frames.reset();
  ++video_serial;
  inspections.reset();
  thumbnails.reset();
  video_missing = false;
  video_other_file.clear();
  video_other_file_kept = false;
  if (!doc) return;
  if (VideoMissing(doc->session)) {
    video_missing = true;
    return;
  }
  std::string other_video;  // read once: the note here, and the overlays not drawn from the feature log
  try {
    other_video = pipeline::OtherVideoThanProcessed(doc->session, doc->session.source.path);
    if (!other_video.empty()) {
      Notify("video: " + doc->session.source.path + " " + other_video +
             "; the picture may not be the frames labelled, and export refuses it");
      video_other_file = other_video;
      relocation = relocation.Next(doc->session.source.path, /*other=*/true);
    }
  } catch (const std::exception& e) {
    Notify(std::string("video: ") + e.what());
  }
  try {
    auto wake = WakeUiCallback();
    FrameCacheOptions frame_options = frame_cache_options;
    frame_options.on_ready = wake;
    frames = std::make_unique<FrameCache>(doc->session.source.path, frame_options);
    inspections = std::make_unique<InspectionCache>(doc->session, 32, wake, other_video);
    if (!inspections->FeatureLogNote().empty()) Notify("overlays: " + inspections->FeatureLogNote());
    OpenThumbnails(doc->session.source.path);
  } catch (const std::exception& e) {
    Notify(std::string("video: ") + e.what());
  }
  if (frames && scrub_proxy_enabled && !frames->Info().is_image_folder &&
      frames->Info().width > scrub_proxy_options.width_px)
    StartScrubProxy(doc->session.source.path);
}

std::function<void()> AppState::WakeUiCallback() {
  return [this] {
    if (void (*wake_fn)() = wake_ui.load()) wake_fn();
  };
}

void AppState::StartScrubProxy(const fs::path& video) {
  // The proxy is an optional speed-up: no failure of it may stop a session from opening.
  try {
    proxy_path_ = video::ScrubProxyPath(video, scrub_proxy_folder, scrub_proxy_options);
    std::error_code ec;
    if (fs::exists(proxy_path_, ec)) {
      video::TouchScrubProxy(proxy_path_);
      OpenScrubProxy();
      return;
    }
    video::PruneScrubProxyFolder(scrub_proxy_folder, scrub_proxy_cache_limit_bytes, proxy_path_);
    keyframe_previews = std::make_shared<video::KeyframePreviews>();
    proxy_job.Start("scrub proxy", [video, proxy = proxy_path_, options = scrub_proxy_options,
                                    previews = keyframe_previews](const Progress& p) {
      LowerThisThreadPriority(10);  // ffmpeg, started from this thread, inherits it
      try {
        video::DecodeKeyframePreviews(video, options.width_px, *previews, p);
      } catch (const Cancelled&) {
        throw;
      } catch (const Error&) {
        // Previews are a stopgap: without them seeks wait for exact frames until the proxy is made.
      }
      video::BuildScrubProxy(video, proxy, options, p);
    });
  } catch (const std::exception& e) {
    Notify(std::string("scrub proxy: ") + e.what());
  }
}

void AppState::StopScrubProxy() {
  proxy_job.Cancel();
  proxy_job.Join();
  proxy_job.TakeOutcome();
  proxy_frames.reset();
  keyframe_previews.reset();
  proxy_path_.clear();
}

void AppState::OpenScrubProxy() {
  try {
    FrameCacheOptions o = ScrubProxyFrameOptions();
    o.on_ready = WakeUiCallback();
    proxy_frames = std::make_unique<FrameCache>(proxy_path_, o);
    keyframe_previews.reset();  // the proxy has every frame; the job that filled them is done
    // Thumbnails from the proxy: the same frames, decoded at a fifth of the cost.
    OpenThumbnails(proxy_path_);
  } catch (const std::exception& e) {
    // A damaged proxy (a crash of the machine while it was written, say) is
    // removed, so the next opening makes it again.
    Notify(std::string("scrub proxy: ") + e.what() + " (removed; it is made again next time)");
    proxy_frames.reset();
    std::error_code ec;
    fs::remove(proxy_path_, ec);
  }
}

void AppState::CommitPendingEdit() {
  if (!commit_pending_edit) return;
  auto commit = std::move(commit_pending_edit);
  commit_pending_edit = nullptr;
  commit();
}

void AppState::Save() {
  if (!doc) return;
  CommitPendingEdit();
  doc->Save();
  Notify("saved " + doc->path.string());
}

void AppState::SaveAs(const fs::path& path) {
  if (!doc) return;
  CommitPendingEdit();
  doc->Save(path);
  AddRecent(path);
  Notify("saved " + path.string());
}

void AppState::Do(std::unique_ptr<Command> command) {
  if (!doc) return;
  try {
    doc->Do(std::move(command));
  } catch (const std::exception& e) {
    ShowError(e.what());
  }
  Refresh();
}

void AppState::Do(const std::function<std::unique_ptr<Command>()>& make) {
  std::unique_ptr<Command> command;
  try {
    command = make();
  } catch (const std::exception& e) {
    ShowError(e.what());
    return;
  }
  Do(std::move(command));
}

void AppState::Undo() {
  if (doc && doc->Undo()) Refresh();
}

void AppState::Redo() {
  if (doc && doc->Redo()) Refresh();
}

void AppState::PaintFrames(dataset::FrameRange range, int action_index) {
  if (!doc || range.size() <= 0) return;
  try {
    doc->Do(std::make_unique<PaintActionCommand>(range, motion::Action::FromIndex(action_index)));
  } catch (const std::exception& e) {
    ShowError(e.what());
  }
  Refresh();
}

void AppState::ClearFrames(dataset::FrameRange range) {
  if (range.size() > 0) Do(ClearCorrections(range));
}

void AppState::StartProcessing(const fs::path& video, const fs::path& session_out) {
  // The new session would replace the file these edits are to be saved in.
  CommitPendingEdit();
  if (doc && doc->dirty() && SameFile(doc->path, session_out))
    throw Error("process", session_out.string(),
                "is the open session's file, and the session has unsaved changes: save or undo them first, or "
                "process into another file");
  pipeline::ProcessOptions options = process_options;
  options.feature_log_path = pipeline::FeatureLogPathFor(session_out);  // the overlays while playing
  job.Start("process " + video.filename().string(), [options, preset = process_preset, video,
                                                     session_out](const Progress& progress) mutable {
    // The same labels as `egonav process` gives the video: the bundled preset,
    // not MotionOptions' built-in values.
    if (!preset.empty()) options.motion = pipeline::LoadPreset(preset);
    dataset::Session session = pipeline::ProcessVideo(video, options, progress);
    // Processing onto a saved session (a video dropped again) keeps that one
    // beside it, with its corrections and episodes, as `process --overwrite` does.
    pipeline::PrepareToReplaceSessionFile(session, session_out);
    dataset::SaveSession(session, session_out);
  });
  job_kind = "process";  // once started, as in StartExport
  pending_session_ = session_out;
}

FrameCacheOptions ScrubProxyFrameOptions() {
  FrameCacheOptions o;
  o.display_width_px = 0;  // as written
  o.capacity_frames = 32;
  o.ahead_frames = 8;      // the rest of a proxy GOP, while playing
  o.decode_ahead_while_paused = false;  // the exact frame's decode needs the cores
  return o;
}

namespace {
// "episode_1.hdf5 holds ep002, ...": HDF5 files are numbered by position, so
// after a split or a merge a file's number and its episode's id part ways.
std::string RenumberedHdf5Files(const dataset::Session& session, const std::vector<fs::path>& written) {
  std::string text;
  for (const fs::path& file : written) {
    const std::string held = pipeline::EpisodeOfHdf5File(session, file);
    if (held.empty()) continue;
    char same_number[32];
    std::snprintf(same_number, sizeof same_number, "ep%03zu", dataset::FindEpisode(session, held));
    if (held != same_number) text += (text.empty() ? "" : ", ") + file.filename().string() + " holds " + held;
  }
  return text;
}
}  // namespace

pipeline::ExportOptions GuiExportOptions(const std::string& format) {
  pipeline::ExportOptions o;
  o.formats = pipeline::ParseFormats(format == "aloha" ? "hdf5" : format);
  o.overwrite = true;
  return o;
}

void AppState::StartExport(const std::string& format, const fs::path& out_dir, bool replace_earlier) {
  if (!doc) return;
  pipeline::ExportOptions options = GuiExportOptions(format);  // throws on an unknown format
  options.overwrite = replace_earlier;
  // The export reads a snapshot: edits made meanwhile do not race with it. It
  // runs the same pipeline::ExportSession as `egonav export`. The job's kind
  // is set once it has started (Start throws while another job runs, whose
  // end must still read as its own).
  auto snapshot = std::make_shared<dataset::Session>(doc->session);
  auto summary = std::make_shared<std::string>();
  auto warnings = std::make_shared<std::vector<std::string>>();
  job.Start("export " + format, [snapshot, options, out_dir, summary, warnings](const Progress& progress) {
    const auto written = pipeline::ExportSession(*snapshot, out_dir, options, progress);
    const size_t episodes = dataset::SelectEpisodes(*snapshot, options.episode_ids, "export").size();
    *summary = "exported " + std::to_string(episodes) + (episodes == 1 ? " episode (" : " episodes (") +
               std::to_string(written.size()) + (written.size() == 1 ? " file or folder" : " files and folders") +
               ") to " + fs::absolute(out_dir).lexically_normal().string();
    const std::string renumbered = RenumberedHdf5Files(*snapshot, written);
    if (!renumbered.empty()) *summary += "; " + renumbered;
    *warnings = pipeline::ExportWarnings(*snapshot, options, out_dir);
  });
  job_kind = "export";
  export_summary_ = summary;
  export_warnings_ = warnings;
}

fs::path AppState::DefaultExportDir() const {
  if (!doc || doc->path.empty()) return "export";
  return doc->path.parent_path() / (doc->path.stem().string() + "_export");
}

void AppState::PollJobs() {
  if (auto built = proxy_job.TakeOutcome()) {
    if (built->empty()) OpenScrubProxy();
    else if (*built != "cancelled") Notify("scrub proxy: " + *built);
  }
  auto outcome = job.TakeOutcome();
  if (!outcome) return;
  if (job_kind == "check") {  // the picture of a file chosen for the session's video: the dialog says
    FinishRelocationCheck(*outcome);
    return;
  }
  if (!outcome->empty()) {
    if (outcome->rfind("cancelled", 0) == 0) Notify(job_kind + " " + *outcome);  // with what it left, if anything
    else ShowError(*outcome);
    return;
  }
  if (job_kind == "process" && !pending_session_.empty()) {
    Notify("processed into " + pending_session_.string());
    OpenSessionAsking(pending_session_);  // edits made meanwhile are asked about
    pending_session_.clear();
  } else if (job_kind == "export" && export_summary_ && !export_summary_->empty()) {
    // One entry per warning, then the summary (the status bar's line), and
    // the Messages window opened to read them: appended to one line, they
    // had been cut off in the status bar.
    const size_t warned = export_warnings_ ? export_warnings_->size() : 0;
    for (size_t i = 0; i < warned; ++i) Notify("warning: " + (*export_warnings_)[i]);
    Notify(*export_summary_ + (warned == 0 ? "" : "; " + CountOf(static_cast<int64_t>(warned), "warning") + " (Messages)"));
    if (warned > 0) view.show_messages = true;
  } else {
    Notify(job_kind + " finished");
  }
}

int64_t AppState::frame_count() const { return doc ? static_cast<int64_t>(doc->session.frames.size()) : 0; }

int64_t AppState::first_frame() const {
  return doc && !doc->session.frames.empty() ? doc->session.frames.front().index : 0;
}

int64_t AppState::Position(int64_t frame) const {
  const int64_t n = frame_count();
  if (n == 0) return 0;
  return std::clamp<int64_t>(frame - first_frame(), 0, n - 1);
}

void AppState::SetFrame(int64_t frame) {
  const int64_t n = frame_count();
  view.frame = n ? first_frame() + Position(frame) : 0;
}

double AppState::fps() const { return doc && doc->session.source.fps > 0 ? doc->session.source.fps : 30.0; }

void AppState::Tick(double dt_s) {
  if (doc) {
    doc->DropStaleAutosave();
    if (const std::string error = doc->TakeAutosaveError(); !error.empty()) {
      Notify("autosave failed: " + error);
      doc->autosaved_revision.reset();  // tried again after the next interval, edits or not
    }
  }
  // Edits not yet in the autosave: written once they are autosave_interval_s
  // old, on the writer's thread (the frame does not wait for the writing).
  if (doc && doc->dirty() && !doc->path.empty() && doc->autosaved_revision != doc->undo.revision()) {
    since_autosave_s += dt_s;
    if (since_autosave_s >= autosave_interval_s) {
      since_autosave_s = 0;
      try {
        doc->AutosaveInBackground();
      } catch (const std::exception& e) {  // no thread, no memory for the copy
        Notify(std::string("autosave failed: ") + e.what());
      }
    }
  }
  if (!view.playing || !doc) return;
  view.play_clock_s += dt_s * view.speed;
  const int64_t step = static_cast<int64_t>(view.play_clock_s * fps());
  if (step > 0) {
    view.play_clock_s -= step / fps();
    const int64_t last = first_frame() + frame_count() - 1;
    view.played_from = view.frame;
    SetFrame(view.frame + step);
    view.played_to = view.frame;
    if (view.frame >= last) view.playing = false;
    view.axis.Follow(static_cast<double>(Position(view.frame)));
  }
}

void AppState::FollowPlayheadWithEpisode() {
  if (!doc) return;
  const auto& episodes = doc->session.episodes;
  // Looked at again when the frame moved, and when an edit changed the
  // episodes (an undo removed the selected one; a split or a dragged edge
  // left the playhead in another, and the tab had gone on editing the old
  // one), not after an edit of the selected one's text or tags.
  const bool same_episodes = view.episode < episodes.size() && episodes.size() == followed_count_ &&
                             episodes[view.episode].range == followed_range_;
  if (view.frame == followed_frame_ && same_episodes) return;
  followed_frame_ = view.frame;
  followed_count_ = episodes.size();
  auto holds = [&](size_t i) { return i < episodes.size() && episodes[i].range.Contains(view.frame); };
  if (!holds(view.episode)) {  // where episodes overlap, the one chosen stays
    // After an edit, the part of the episode chosen that holds the frame
    // (a split of one of two overlapping episodes), else the first that does.
    const dataset::FrameRange before = followed_range_;
    const auto part_of_chosen = [&](size_t i) {
      return holds(i) && episodes[i].range.begin >= before.begin && episodes[i].range.end <= before.end;
    };
    const auto first_where = [&](const auto& pred) {
      size_t i = 0;
      while (i < episodes.size() && !pred(i)) ++i;
      return i;
    };
    size_t chosen = first_where(part_of_chosen);
    if (chosen == episodes.size()) chosen = first_where(holds);
    if (chosen < episodes.size()) SelectEpisode(chosen);
  }
  if (view.episode < episodes.size()) followed_range_ = episodes[view.episode].range;
}

void AppState::SelectEpisode(size_t index) {
  if (!doc || index >= doc->session.episodes.size() || index == view.episode) return;
  CommitPendingEdit();  // into the episode it was typed for, before the tab shows another
  view.episode = index;
  // Chosen, not changed by an edit: FollowPlayheadWithEpisode keeps it until the frame moves.
  followed_count_ = doc->session.episodes.size();
  followed_range_ = doc->session.episodes[index].range;
}

void AppState::StepEpisode(int direction) {
  if (!doc || doc->session.episodes.empty()) return;
  const auto count = static_cast<int64_t>(doc->session.episodes.size());
  const int64_t at = std::clamp<int64_t>(static_cast<int64_t>(view.episode) + direction, 0, count - 1);
  SelectEpisode(static_cast<size_t>(at));
  SetFrame(doc->session.episodes[static_cast<size_t>(at)].range.begin);
  view.axis.Follow(static_cast<double>(Position(view.frame)));
}

size_t AppState::ReviewIndex() const {
  const auto& q = derived.review;
  const auto chosen = view.review_item ? std::find(q.begin(), q.end(), *view.review_item) : q.end();
  return chosen == q.end() ? kNoReviewItem : static_cast<size_t>(chosen - q.begin());
}

double NextPlaybackSpeed(double speed, int direction) {
  if (direction > 0) {
    for (const double step : kPlaybackSpeeds)
      if (step > speed + 1e-9) return step;
  } else {
    for (auto it = std::rbegin(kPlaybackSpeeds); it != std::rend(kPlaybackSpeeds); ++it)
      if (*it < speed - 1e-9) return *it;
  }
  return speed;
}

void AppState::SelectEpisode(const std::string& id) {
  if (!doc) return;
  const auto& episodes = doc->session.episodes;
  const auto at = std::find_if(episodes.begin(), episodes.end(), [&](const auto& e) { return e.id == id; });
  if (at != episodes.end()) SelectEpisode(static_cast<size_t>(at - episodes.begin()));
}

void AppState::Refresh() {
  if (!doc) return;
  if (SourceKey(doc ? &*doc : nullptr) != opened_source_) OpenVideo();  // a relocation undone or redone
  FollowPlayheadWithEpisode();
  if (derived.revision == doc->undo.revision() && derived.session == &doc->session) return;
  const auto t0 = std::chrono::steady_clock::now();
  const dataset::Session& s = doc->session;
  derived.labels = s.FinalActions();
  derived.sources = s.FinalSources();
  using FS = motion::FrameSignals;
  derived.v_raw = MeasuredColumn(s, &FS::v_raw);
  derived.v_clipped = MeasuredColumn(s, &FS::v_clipped);
  derived.v_median = MeasuredColumn(s, &FS::v_median);
  derived.v_filtered = Column(s, &FS::v_filtered);  // the smoother's estimate, across gaps too
  derived.w_raw = MeasuredColumn(s, &FS::w_raw);
  derived.w_clipped = MeasuredColumn(s, &FS::w_clipped);
  derived.w_median = MeasuredColumn(s, &FS::w_median);
  derived.w_filtered = Column(s, &FS::w_filtered);
  derived.v_reach = SignalReach(derived.v_clipped, derived.v_filtered);
  derived.w_reach = SignalReach(derived.w_clipped, derived.w_filtered);
  derived.stats = ComputeReviewStats(s, derived.labels);
  derived.review = FindReviewItems(s, derived.labels, {});
  ComputePaths(s, derived.labels, derived.path_vo, derived.path_unicycle);
  if (!derived.path_vo.empty() && derived.path_vo.size() == derived.path_unicycle.size())
    PlaceVoOnUnicycle(derived.path_vo, derived.path_unicycle, derived.path_vo_placed, derived.path_vo_scale);
  derived.revision = doc->undo.revision();
  derived.session = &doc->session;
  derived.refresh_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void AppState::Notify(std::string message) {
  log.push_back(std::move(message));
  ++notifications;
  if (log.size() > 200) log.erase(log.begin());
}

void AppState::ShowError(std::string message) {
  Notify("error: " + message);
  error_message = std::move(message);
}

void AppState::AddRecent(const fs::path& path) {
  std::error_code ec;
  const std::string p = fs::absolute(path, ec).string();
  std::erase(recent_files, p);
  recent_files.insert(recent_files.begin(), p);
  if (recent_files.size() > 12) recent_files.resize(12);
  const fs::path file = RecentFilesPath();
  fs::create_directories(file.parent_path(), ec);
  std::ofstream out(file);
  for (const auto& r : recent_files) out << r << "\n";
}

void AppState::RequestExport(const std::string& format, const fs::path& out_dir) {
  // Said in the studio's terms (the exporter's own error names egonav export's --video).
  if (doc && format != "tum" && VideoMissing(doc->session)) {
    ShowError("the session's video is not at " + doc->session.source.path +
              " (moved?); point to its new location with File > Locate video..., then export");
    return;
  }
  try {
    // Another session's folder is refused before "Replace it?" is asked: the
    // export had been refused only after the user agreed to replace it.
    if (const auto manifest = pipeline::ReadExportManifest(out_dir)) {
      if (doc) pipeline::RefuseAnotherSessionsFolder(doc->session, out_dir, manifest);
      // As `egonav export` without --overwrite: an earlier export is replaced only when asked.
      export_to_confirm = {format, out_dir};
      return;
    }
    StartExport(format, out_dir);
  } catch (const std::exception& e) {
    ShowError(e.what());
  }
}

void AppState::ConfirmExport(bool replace) {
  const PendingExport pending = std::exchange(export_to_confirm, {});
  if (!replace || pending.format.empty()) return;
  try {
    StartExport(pending.format, pending.out_dir, /*replace_earlier=*/true);
  } catch (const std::exception& e) {
    ShowError(e.what());
  }
}

std::optional<float> SavedUiScale() {
  std::ifstream in(UiScalePath());
  float scale = 0;
  if (!(in >> scale) || !(scale >= kMinUiScale && scale <= kMaxUiScale)) return std::nullopt;
  return scale;
}

// At the UI's size, so that they stay sharp above 1x.
int AppState::ThumbnailWidthPx() const {
  return static_cast<int>(std::lround(thumbnail_options.width_px * std::max(1.0f, ui_scale)));
}

void AppState::OpenThumbnails(const fs::path& video) {
  ThumbnailOptions o = thumbnail_options;
  o.width_px = ThumbnailWidthPx();
  o.on_ready = WakeUiCallback();
  thumbnails = std::make_unique<ThumbnailCache>(video, o);
  thumbnails_video_ = video;
  thumbnails_width_px_ = o.width_px;
}

void AppState::SetUiScale(float scale, bool keep) {
  ui_scale = std::clamp(std::isfinite(scale) ? scale : 1.0f, kMinUiScale, kMaxUiScale);
  if (thumbnails && ThumbnailWidthPx() != thumbnails_width_px_) {
    try {
      OpenThumbnails(thumbnails_video_);
    } catch (const std::exception& e) {
      Notify(std::string("thumbnails: ") + e.what());
    }
  }
  if (!keep || !remember_ui_scale) return;
  try {  // a preference: failing to keep it is not worth an error
    std::error_code ec;
    fs::create_directories(ConfigFolder(), ec);
    WriteFileAtomic(UiScalePath(), std::to_string(ui_scale) + "\n");
  } catch (const std::exception&) {
  }
}

void AppState::HandleDroppedPath(const fs::path& path) {
  try {
    const std::string ext = path.extension().string();
    if (ext == ".json") {
      OpenSessionAsking(path);
    } else if ((video_missing || (!video_other_file.empty() && !video_other_file_kept)) && doc) {
      TryRelocateVideo(path.string(), false);  // checked as a file chosen in the dialog; it shows why not
    } else {
      fs::path out = path;
      out.replace_extension(".session.json");
      StartProcessing(path, out);
    }
  } catch (const std::exception& e) {
    ShowError(e.what());
  }
}

bool AppState::TryRelocateVideo(const std::string& path, bool same_recording) {
  relocation = relocation.Next(path);
  if (!doc) return false;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) && !fs::is_directory(path, ec)) {  // a folder: an image sequence's
    relocation.error = "no such file or folder: " + path;
    return false;
  }
  const std::string name = fs::path(path).filename().string();
  try {
    const dataset::Session& session = doc->session;
    const dataset::SourceVideo& source = session.source;
    std::string other;
    if (!source.fingerprint.empty()) {  // cheap: a file's bytes, or a folder where a file was processed
      if (const std::string cannot = pipeline::CannotStandFor(session, path); !cannot.empty()) {
        relocation.error = name + " " + cannot + ".";
        return false;
      }
      other = pipeline::OtherVideoThanProcessed(session, path);
      if (!other.empty() && !same_recording) {
        relocation.error =
            name + " " + other + ". If it is a remuxed or re-encoded copy of the same recording, say so below.";
        relocation.other_bytes = true;
        return false;
      }
    }
    // The picture is compared on a worker (seconds for a long video), or the
    // metadata inline where the session kept no thumbnails.
    const bool check_picture = !source.content.empty() && (source.fingerprint.empty() || !other.empty());
    if (check_picture) {
      StartRelocationCheck(path, same_recording);
      return false;
    }
    if (!other.empty()) {
      if (const std::string differences = pipeline::RecordingDifferences(session, path); !differences.empty()) {
        relocation.error = "It is not the recording processed: " + differences + ".";
        return false;
      }
    }
    Do(RelocateVideo(session, path, same_recording));
  } catch (const std::exception& e) {
    relocation.error = e.what();
    return false;
  }
  // Do's Refresh reopened the video, unless its path and fingerprint are the
  // ones last opened (the file is back where it was): open it then.
  if (video_missing || !frames) OpenVideo();
  return true;
}

void AppState::StartRelocationCheck(const std::string& path, bool same_recording) {
  dataset::Session session;  // what the check reads: the source and the camera, not the frames
  session.source = doc->session.source;
  session.camera = doc->session.camera;
  auto differences = std::make_shared<std::string>();
  job.Start("check " + fs::path(path).filename().string(), [session, path, differences](const Progress& progress) {
    const auto on_sample = [&](int done, int total) { progress.Update("picture", done, total); };
    *differences = session.source.fingerprint.empty() ? pipeline::CannotStandFor(session, path, on_sample)
                                                     : pipeline::RecordingDifferences(session, path, on_sample);
  });
  job_kind = "check";
  relocation_check_ = {path, same_recording, differences, document_serial};
  relocation.checking = true;
}

void AppState::FinishRelocationCheck(const std::string& outcome) {
  const RelocationCheck check = std::exchange(relocation_check_, {});
  relocation = relocation.Next(check.path);
  if (!doc || document_serial != check.document_serial || !check.differences) return;  // another session by now
  if (outcome == "cancelled") return;
  if (!outcome.empty()) {
    relocation.error = outcome;
  } else if (!check.differences->empty()) {
    relocation.error = doc->session.source.fingerprint.empty()
                           ? fs::path(check.path).filename().string() + " " + *check.differences + "."
                           : "It is not the recording processed: " + *check.differences + ".";
  } else {
    Do(RelocateVideo(doc->session, check.path, check.same_recording));
    if (video_missing || !frames) OpenVideo();
  }
}

}  // namespace egonav::ui
