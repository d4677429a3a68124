// Everything the panels share: the document (session + undo), view settings
// kept apart from it (current frame, zoom, layers, tool), data derived from
// the document (final labels, plot series, review queue; rebuilt when the undo
// revision changes), the frame and inspection caches, and background jobs.
// Panels read and edit it on the UI thread only.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset/session.h"
#include "core/pipeline/export.h"
#include "core/pipeline/process.h"
#include "core/video/keyframe_previews.h"
#include "core/video/scrub_proxy.h"
#include "ui/app/frame_cache.h"
#include "ui/app/inspection_cache.h"
#include "ui/app/thumbnail_cache.h"
#include "ui/app/workers.h"
#include "ui/model/document.h"
#include "ui/model/review.h"
#include "ui/plot/time_axis.h"

namespace egonav::ui {

// The UI size last chosen in the studio (View > UI size), kept beside the
// recent files; nullopt when none was chosen or the file does not hold one.
std::optional<float> SavedUiScale();

enum class Tool { kScrub, kPaint, kSelect };

// Playback speeds the Timeline offers and [ / ] step through.
inline constexpr double kPlaybackSpeeds[] = {0.25, 0.5, 1, 2, 4};
// The speed after `speed` in `direction` (+1 faster, -1 slower); `speed` at either end.
double NextPlaybackSpeed(double speed, int direction);

// AppState::ReviewIndex() when no item of the queue is the chosen one.
inline constexpr size_t kNoReviewItem = static_cast<size_t>(-1);

// View settings: never saved in the session.
struct ViewState {
  int64_t frame = 0;  // current source frame index
  bool playing = false;
  double speed = 1.0;        // playback speed factor
  // Play from the scrub proxy at any speed (View menu): a softer picture while
  // playing, for a third of the CPU; the exact frame comes back when paused.
  bool play_from_proxy = false;
  double play_clock_s = 0;   // accumulated play time not yet turned into frames
  // The last step of playback: from which frame to which. A key held while
  // playing labels what playback passed, not what a jump skipped.
  int64_t played_from = -1, played_to = -1;
  TimeAxis axis;             // shared by the plots and the timeline; in positions (frames - first_frame)
  Tool tool = Tool::kScrub;
  int paint_action = 1;      // motion::Action::Index of the brush (forward_straight)
  std::optional<dataset::FrameRange> selection;
  // Video overlays.
  bool show_keypoints = true, show_matches = true, show_outliers = true, show_vo_status = true,
       show_horizon = true;
  std::array<bool, 5> overlays_before_off{};  // the layers on when O turned them all off (ToggleAllOverlays)
  // Signal plots.
  bool show_raw = true, show_clipped = false, show_median = false, show_filtered = true;
  bool show_help = false;
  bool show_messages = false;  // the Messages window: the log in full, wrapped
  bool show_thumbnails = true;
  size_t episode = 0;        // selected episode in the episodes panel
  // The review item last chosen (N, P or a click); it leaves the queue once fixed.
  std::optional<ReviewItem> review_item;
  int review_stats_scope = 0;  // the Review tab's figures: 0 every episode's, 1 the selected episode's
  int review_kind_shown = -1;  // the queue's filter: -1 every kind, else a ReviewKind
  bool review_episode_only = false;  // the queue shows the selected episode's items only
  std::string side_tab;      // side tab to bring to front on the next frame ("" = leave)
  bool review_brought_episodes = false;  // the review queue brought the Episodes tab forward (its next item goes back)
  // The video row's share of the height between the menu and status bars, set
  // by dragging the Timeline's title bar; 0 = automatic (StudioApp::Frame).
  float top_share = 0;
};

// Maps robot-frame ground positions (metres or VO units; x forward, y left) to
// screen pixels: forward is up, left is left.
struct PlanMap {
  float center_x = 0, center_y = 0;  // screen pixels of `mid`
  double mid_x = 0, mid_y = 0, scale_px = 1;
  void ToScreen(double x, double y, float& sx, float& sy) const {
    sx = center_x - static_cast<float>((y - mid_y) * scale_px);
    sy = center_y - static_cast<float>((x - mid_x) * scale_px);
  }
};

// Where the last UI frame drew things, in screen pixels (rows: vertical
// centres). Written by the panels; read by tests, scripts and the benchmark.
struct UiGeometry {
  float video_x0 = 0, video_y0 = 0, video_x1 = 0, video_y1 = 0;  // the picture
  bool video_on_gpu = false;               // drawn by VideoCanvas (shaders/); else ImDrawList
  bool video_from_proxy = false;           // the picture is not the exact frame: the scrub proxy's or a keyframe preview
  int64_t video_keyframe_preview = -1;     // the picture is this keyframe's preview (the frame is being decoded); -1 not
  int64_t video_picture_frame = -1;        // the frame the picture shows (another while a seek decodes); -1 none
  std::string video_note;                  // the note on the picture ("frame 30 (decoding frame 50)"); empty: none
  size_t overlay_points = 0, overlay_lines = 0;
  PlanMap trajectory_vo, trajectory_unicycle;
  std::vector<float> history_rows;         // "(opened)" first, then each entry
  std::vector<float> review_rows;          // review queue items, in order
  std::array<float, 9> histogram_bar_x1{};  // right end of each action's bar
  std::array<float, 9> histogram_bar_y{};
  float vo_status_rows_y1 = 0;  // Review tab: bottom of its VO status rows, screen pixels
  float histogram_bar_x0 = 0;
  float thumbs_x0 = 0, thumbs_y0 = 0, thumbs_y1 = 0;  // thumbnail strip: left end of the axis, rows (0 when hidden)
  float split_button_x = 0, split_button_y = 0;      // centre of the Episodes tab's "split at cursor" (0 when hidden)
  std::vector<float> episode_rows;                   // the Episodes tab's list, one row per episode
  float instruction_box_x = 0, instruction_box_y = 0;  // centre of the Episodes tab's instruction box (0 when hidden)
  bool episode_not_at_playhead = false;    // the Episodes tab shows an episode the current frame is not in
  std::vector<std::string> threshold_legend;  // the signal plots' threshold entries, as drawn
  float overlays_button_x = 0, overlays_button_y = 0;  // centre of the video's "overlays" button (0: toggles in a row)
  float timeline_y0 = 0;                               // top of the Timeline window, its title bar
  // The Timeline's content without thumbnails and with the smallest plots,
  // pixels (0 before it was drawn).
  float timeline_min_content_h = 0;
  bool signal_plots_shown = true;  // false: too short, the action strip kept instead
  float strip_y0 = 0;              // top of the action strip (its ruler), screen pixels
  // Buttons and rows of the Episodes tab, by label ("whole video", "prompt 0",
  // "remove prompt 0"): centres, x then y.
  std::map<std::string, std::array<float, 2>> panel_buttons;
  // The Files window's entries shown, by name ("dir/" for folders): centres, x then y.
  std::map<std::string, std::array<float, 2>> browser_entries;
  std::string modal;  // the title of the modal dialog drawn ("" none)
  // Its buttons, by label: centres, x then y.
  std::map<std::string, std::array<float, 2>> modal_buttons;
};

struct DerivedData {
  uint64_t revision = ~0ull;
  const void* session = nullptr;  // which session the data belongs to
  std::vector<motion::Action> labels;          // final, aligned with session.frames
  std::vector<dataset::LabelSource> sources;
  std::vector<float> v_raw, v_clipped, v_median, v_filtered, w_raw, w_clipped, w_median, w_filtered;
  // How far v and w go from 0 (their plots' scale): the filtered signal's
  // extreme or the clipped one's 99th percentile, whichever is larger.
  double v_reach = 0, w_reach = 0;
  ReviewStats stats;
  std::vector<ReviewItem> review;
  // Bird's-eye paths in the robot frame of the first camera (x forward, y left):
  // the VO camera centres (VO units) and the unicycle integrated from the final
  // actions at the preset's speeds (metres).
  std::vector<std::array<double, 2>> path_vo, path_unicycle;
  // path_vo scaled to the unicycle's length about its first pose and placed
  // on the unicycle's start (VO has no metric scale): the two shapes compare
  // in one frame. path_vo_scale: metres per VO unit of that placement.
  std::vector<std::array<double, 2>> path_vo_placed;
  double path_vo_scale = 1.0;
  double refresh_ms = 0;  // time the last rebuild took
};

// The options the GUI's export uses: `format` is "hdf5" (alias "aloha"),
// "folder", "tum" or a comma list; overwrite on. Same as `egonav export
// --formats <format> --overwrite`, so GUI and CLI exports are identical.
pipeline::ExportOptions GuiExportOptions(const std::string& format);

// How AppState::proxy_frames reads a scrub proxy: at its own size, a small
// LRU, decoding ahead only the rest of a proxy GOP.
FrameCacheOptions ScrubProxyFrameOptions();

// The trajectory panel's paths (see DerivedData::path_vo / path_unicycle).
void ComputePaths(const dataset::Session& session, const std::vector<motion::Action>& labels,
                  std::vector<std::array<double, 2>>& vo, std::vector<std::array<double, 2>>& unicycle);
// DerivedData::path_vo_placed and path_vo_scale from the two paths (same size, not empty).
void PlaceVoOnUnicycle(const std::vector<std::array<double, 2>>& vo, const std::vector<std::array<double, 2>>& unicycle,
                       std::vector<std::array<double, 2>>& placed, double& scale);

class AppState {
 public:
  AppState();
  ~AppState();

  std::optional<Document> doc;
  ViewState view;
  DerivedData derived;
  UiGeometry geometry;
  std::unique_ptr<FrameCache> frames;
  uint64_t video_serial = 0;  // changes whenever `frames` is opened anew or closed
  // Counts documents closed or replaced: what began on one (an edge drag) can tell it is gone.
  uint64_t document_serial = 0;
  std::unique_ptr<InspectionCache> inspections;
  std::unique_ptr<ThumbnailCache> thumbnails;
  FrameCacheOptions frame_cache_options;
  ThumbnailOptions thumbnail_options;
  pipeline::ProcessOptions process_options;  // what StartProcessing runs with
  // The motion preset StartProcessing labels with (a name in assets/presets or
  // a file), as `egonav process --preset` does; empty = process_options.motion.
  std::string process_preset = "default";
  // Scrub proxy (core/video/scrub_proxy.h): when a video opens, its proxy is
  // found in the cache folder or built on `proxy_job` at low priority; once it
  // exists, `proxy_frames` serves a frame the exact cache has not decoded yet
  // (a seek shows the proxy's frame in milliseconds, the exact one after its
  // GOP is decoded), and the thumbnails are remade from it. Off by default
  // (tests, screenshots); the studio turns it on.
  bool scrub_proxy_enabled = false;
  video::ScrubProxyOptions scrub_proxy_options;
  std::filesystem::path scrub_proxy_folder = video::DefaultScrubProxyFolder();
  // Before a new proxy is made, those used longest ago are removed until the
  // folder holds at most this many bytes (20 GiB: some 120 ten-minute videos).
  uintmax_t scrub_proxy_cache_limit_bytes = uintmax_t{20} << 30;
  Job proxy_job;
  std::unique_ptr<FrameCache> proxy_frames;
  // While a proxy is being made (minutes for a long video), `proxy_job` first
  // decodes the video's keyframes alone into these (core/video/
  // keyframe_previews.h: seconds): a seek shows the picture of the keyframe
  // at or before its target until its proxy or exact frame is there. Dropped
  // once the proxy is open.
  std::shared_ptr<video::KeyframePreviews> keyframe_previews;
  // Faster playback shows the proxy's frames alone (so does playback whose
  // exact frames came late for half a second, until it is paused).
  double proxy_playback_above_speed = 1.5;
  bool wait_for_frames = false;  // scripts/screenshots: block until frames and overlays are ready

  // Redraw policy of the window loop (app/gui_main.cpp): an idle studio sleeps
  // until input or a background result instead of redrawing continuously.
  // `wake_ui` is called from worker threads when the displayed frame, its
  // overlay or a thumbnail becomes ready (glfwPostEmptyEvent in the GUI, set
  // while the window exists). Panels set `awaiting_background` while they
  // draw a placeholder for something a cache is still computing.
  std::atomic<void (*)()> wake_ui{nullptr};
  bool awaiting_background = false;
  enum class Redraw { kContinuous, kSoon, kOnInput };
  // kContinuous while playing; kSoon (a few times a second, or when woken)
  // while a job runs or a panel waits for a cache; else kOnInput.
  Redraw RedrawPolicy() const;

  Job job;
  std::string job_kind;  // "process" | "export"
  std::vector<std::string> recent_files;
  std::vector<std::string> log;    // messages, newest last
  uint64_t notifications = 0;      // Notify calls so far: a script tells which messages a line added
  std::string error_message;       // shown in a modal until dismissed
  bool confirm_close = false;      // unsaved-changes prompt is open
  bool quit = false;               // the app should exit now
  // Another session to replace one with unsaved changes (opened, dropped, a
  // video's processing finished): waits for the studio's question (Save,
  // Discard, Cancel); `pending_replace_what` says what it is.
  std::function<void()> pending_replace;
  std::string pending_replace_what;
  // The session to open is the open one's own file, rewritten meanwhile (a
  // video processed onto it): saving the edits there would destroy it, so the
  // question offers Discard or Cancel (then Save As), not Save.
  bool pending_replace_is_own_file = false;
  std::filesystem::path recovery_offer;  // autosave found for the session being opened
  // Questions about the session's video, asked by the studio's video dialog:
  // the file is not there (ask for its new location), or the file there is
  // another one than was processed (say how: pipeline::OtherVideoThanProcessed),
  // which may be a remux of the same recording. Cleared when answered.
  bool video_missing = false;
  std::string video_other_file;
  bool video_other_file_kept = false;  // answered "keep this file": not asked again until File > Locate video
  // The last attempt to point the session at a file for its video.
  struct RelocationAttempt {
    std::string path;
    std::string error;         // why the file was not taken; "" when it was
    bool other_bytes = false;  // another file than processed: TryRelocateVideo(path, true) may take it
    bool checking = false;     // its picture is being compared on the job thread
    int serial = 0;            // counts attempts, so that the dialog shows a new one's path
    // A new attempt at `at` (the next serial).
    RelocationAttempt Next(std::string at, bool other = false) const {
      RelocationAttempt next;
      next.path = std::move(at);
      next.other_bytes = other;
      next.serial = serial + 1;
      return next;
    }
  };
  RelocationAttempt relocation;
  // Unsaved edits reach the autosave this long after the first one not yet in
  // it (a crash loses at most that much work), seconds.
  double autosave_interval_s = 10;
  double since_autosave_s = 0;

  // Document lifecycle. Errors are thrown (callers show them).
  void OpenSession(const std::filesystem::path& path);
  // OpenSession for a person's request (menu, Files window, drop, a finished
  // processing): with unsaved changes it waits for the question instead
  // (pending_replace); errors are shown. Opening had dropped the edits.
  void OpenSessionAsking(const std::filesystem::path& path);
  // A logout or `kill` (SIGTERM, SIGHUP): the unsaved edits, text being typed
  // included, go to the session's autosave (the next start offers them back)
  // and the studio quits without asking.
  void KeepEditsAndQuit();
  // The unsaved edits are given up: the document's autosave goes with them
  // (the next start had offered them back as a crash's).
  void DiscardChanges();
  void SetDocument(Document doc);
  void CloseDocument();
  void Save();  // commits a pending text edit first
  void SaveAs(const std::filesystem::path& path);
  // A panel's text field holding an edit not yet made a command (the
  // instruction box commits when it loses focus) sets this while it is being
  // typed; saving, Ctrl+S and closing run it first, so the text is not lost.
  std::function<void()> commit_pending_edit;
  void CommitPendingEdit();
  // The Episodes tab edits the episode under the playhead: when the frame
  // moves out of the selected episode, the one holding it is selected.
  void FollowPlayheadWithEpisode();
  // Makes episode `index` (or the one with `id`) the selected one, committing
  // an instruction being typed for the one selected before.
  void SelectEpisode(size_t index);
  void SelectEpisode(const std::string& id);
  // Selects the episode `direction` (+1 / -1) from the selected one and goes to its first frame.
  void StepEpisode(int direction);
  // The position of view.review_item in derived.review; kNoReviewItem when
  // none was chosen or it has left the queue (fixed).
  size_t ReviewIndex() const;
  // Opens the video of the current session into the caches (silent if missing).
  void OpenVideo();
  // Points the session at `path` (a video, or an image sequence's folder)
  // when it holds the video processed, or, with `same_recording`, a copy
  // that passes pipeline::RecordingDifferences (its fingerprint is then
  // taken), and reopens the video; an undoable command. Else says why in
  // `relocation`. True when relocated now; where the picture must be
  // compared (seconds), false with relocation.checking: a job does it, and
  // PollJobs relocates or says why when it ends.
  bool TryRelocateVideo(const std::string& path, bool same_recording);

  // Edits through the undo stack; failures become the error modal.
  void Do(std::unique_ptr<Command> command);
  // The same for a command made by `make`, which may throw too (the commands
  // of core/dataset/episodes.h check their arguments when made: a split at
  // an episode's first frame): shown as the error modal, not let out of the
  // UI frame.
  void Do(const std::function<std::unique_ptr<Command>()>& make);
  void Undo();
  void Redo();
  void PaintFrames(dataset::FrameRange range, int action_index);  // part of an open group if any
  void ClearFrames(dataset::FrameRange range);

  // Background jobs.
  void StartProcessing(const std::filesystem::path& video, const std::filesystem::path& session_out);
  // pipeline::ExportSession into out_dir with GuiExportOptions(format), on the
  // job thread; when it ends, the log says where and how many episodes.
  // `replace_earlier` false: an earlier export of the format there is refused
  // (scripts, as `egonav export` without --overwrite); the Export menu
  // replaces this session's own earlier export.
  void StartExport(const std::string& format, const std::filesystem::path& out_dir, bool replace_earlier = true);
  // The Export menu: StartExport, unless `out_dir` holds an earlier export,
  // which is replaced only when the user says so (export_to_confirm, the
  // studio's "Replace the earlier export?"; ConfirmExport answers it).
  void RequestExport(const std::string& format, const std::filesystem::path& out_dir);
  void ConfirmExport(bool replace);
  struct PendingExport {
    std::string format;  // "" none
    std::filesystem::path out_dir;
  };
  PendingExport export_to_confirm;
  // Where an export goes unless the user says otherwise: beside the session
  // file, a folder of its own ("walk_export" for walk.json), so that exports
  // of different sessions never share a folder; "export" in the working
  // folder for a session not saved yet.
  std::filesystem::path DefaultExportDir() const;
  void PollJobs();  // also opens proxy_frames once the proxy job is done

  // Frame helpers (positions index session.frames; frames are source indices).
  bool has_session() const { return doc.has_value(); }
  int64_t frame_count() const;
  int64_t first_frame() const;
  int64_t Position(int64_t frame) const;  // clamped into [0, frame_count)
  void SetFrame(int64_t frame);
  void Step(int64_t delta) { SetFrame(view.frame + delta); }
  double fps() const;
  // Advances playback by dt_s seconds of wall time.
  void Tick(double dt_s);

  void Refresh();  // rebuilds `derived` if the document changed
  void Notify(std::string message);
  void ShowError(std::string message);
  void AddRecent(const std::filesystem::path& path);
  // The UI's size factor (theme.h): View > UI size, Ctrl+= / Ctrl+-,
  // --ui-scale. Not a view setting: it stays when another session opens.
  float ui_scale = 1.0f;
  // Sets ui_scale (clamped to theme.h's range) and remakes the thumbnails at
  // that size; kept for the next start when `keep` and remember_ui_scale (the
  // interactive studio; not tests or scripts, nor the screen's own scale).
  void SetUiScale(float scale, bool keep = true);
  bool remember_ui_scale = false;
  void HandleDroppedPath(const std::filesystem::path& path);

 private:
  std::string opened_source_;  // the session's video path and fingerprint when OpenVideo last ran
  std::function<void()> WakeUiCallback();  // calls wake_ui when it is set
  void StartScrubProxy(const std::filesystem::path& video);
  // The thumbnail strip's cache over `video` (the session's, or its proxy),
  // at the UI's size.
  void OpenThumbnails(const std::filesystem::path& video);
  int ThumbnailWidthPx() const;
  std::filesystem::path thumbnails_video_;
  int thumbnails_width_px_ = 0;
  // The picture check TryRelocateVideo started on `job`.
  struct RelocationCheck {
    std::string path;
    bool same_recording = false;
    std::shared_ptr<std::string> differences;  // written by the job
    uint64_t document_serial = 0;
  };
  RelocationCheck relocation_check_;
  void StartRelocationCheck(const std::string& path, bool same_recording);
  void FinishRelocationCheck(const std::string& outcome);
  void StopScrubProxy();
  void OpenScrubProxy();

  std::filesystem::path pending_session_;  // where the running process job writes its session
  std::shared_ptr<std::string> export_summary_;  // the export job's "exported N episodes to DIR"
  std::shared_ptr<std::vector<std::string>> export_warnings_;  // ... and what it warned of
  std::filesystem::path proxy_path_;       // the proxy proxy_job builds, or the one found
  int64_t followed_frame_ = -1;            // the frame FollowPlayheadWithEpisode last looked at,
  size_t followed_count_ = 0;              // how many episodes there were then,
  dataset::FrameRange followed_range_;     // and the selected one's frames
};

}  // namespace egonav::ui
