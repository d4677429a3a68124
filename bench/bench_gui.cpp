// egonav_bench_gui: what a person feels in egonav studio, measured headless
// (EGL surfaceless + FBO, Mesa llvmpipe on this machine: the GPU is the CPU),
// or with --window in a real GLFW window (xvfb-run: the "under Xvfb").
//
//   egonav_bench_gui --video walk1080p60.mp4 [--long-video walk_10min.mp4] [--session s.json]
//                    [--no-vo-overlays] [--breakdown] [--window] [--play-only] [--overlays-ready]
//   EGONAV_FULL_REDRAW=1 egonav_bench_gui ...   # every frame drawn whole (A/B)
//
// Figures (targets from the studio issue):
//   play      UI frame time while playing the video at 1x with every overlay on (60 fps = 16.7 ms)
//   seek      time from asking for a random frame to having it shown (scrub proxy or exact) and to
//             having it decoded exactly (< 150 ms); the proxy is made first, into $TMPDIR/egonav-bench-proxy
//   strip     parameter change -> derived labels rebuilt -> strip drawn, 36000-frame session (< 100 ms)
//   save      writing that session (Ctrl+S; autosaves do it on their own thread)
//   first     --first-open: seeks on a video's first opening, before its proxy exists (keyframe previews)
//   memory    VmRSS / VmHWM with the long video open, after playing and seeking (< 1.5 GB)
// Sessions are built in memory: frames of --session (or a synthetic walk)
// replicated to the video's length.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "core/geometry/camera.h"
#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/keyframe_previews.h"
#include "core/video/scrub_proxy.h"
#include "ui/app/app_state.h"
#include "ui/app/inspection_cache.h"
#include "ui/app/offscreen_app.h"
#include "ui/app/studio_app.h"
#include "ui/app/workers.h"
#include "ui/gfx/imgui_host.h"
#include "ui/gfx/incremental_renderer.h"
#include "ui/gfx/window_presenter.h"
#include "ui/commands/session_commands.h"

namespace {

using namespace egonav;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

struct Summary {
  double mean = 0, p50 = 0, p95 = 0, max = 0;
};
Summary Summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.p50 = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.95 * v.size())) - 1)];
  s.max = v.back();
  return s;
}

// One episode over all `frames` frames.
dataset::Episode WholeVideoEpisode(int64_t frames) {
  dataset::Episode ep;
  ep.id = "ep000";
  ep.range = {0, frames};
  return ep;
}

// A synthetic walk: straight, then alternating turns and stops, VO "ok".
dataset::Session SyntheticWalk(int64_t frames, double fps) {
  dataset::Session s;
  s.egonav_version = "bench";
  s.camera = geometry::CameraFromHorizontalFov(640, 360, geometry::kPhoneMainCameraHfovDeg);
  s.motion.estimate_mounting = false;
  Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
  for (int64_t k = 0; k < frames; ++k) {
    dataset::FrameRecord f;
    f.index = k;
    f.t_s = k / fps;
    auto& m = f.motion;
    m.t_s = f.t_s;
    m.dt_s = k == 0 ? 0 : 1 / fps;
    const int64_t phase = (k / static_cast<int64_t>(4 * fps)) % 4;  // 4 s phases
    if (phase == 1) m.prev_R_curr = Eigen::AngleAxisd(0.8 / fps, -Eigen::Vector3d::UnitY()).toRotationMatrix();
    if (phase == 3) m.prev_R_curr = Eigen::AngleAxisd(-0.8 / fps, -Eigen::Vector3d::UnitY()).toRotationMatrix();
    m.rotation_valid = k > 0;
    m.translation_valid = k > 0 && phase != 2;
    m.stationary = phase == 2;
    if (m.translation_valid) m.direction_in_prev = Eigen::Vector3d::UnitZ();
    f.vo.status = phase == 2 ? vo::FrameStatus::kStationary : vo::FrameStatus::kOk;
    f.vo.keyframe = std::max<int64_t>(0, k - 5);
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    step.linear() = m.prev_R_curr;
    if (m.translation_valid) step.translation() = m.direction_in_prev / fps;
    world_from_cam = world_from_cam * step;
    f.world_from_cam = world_from_cam;
    s.frames.push_back(f);
  }
  s.episodes.push_back(WholeVideoEpisode(frames));
  return s;
}

// `base`'s frames repeated to `frames` frames at `fps`, positions continued.
dataset::Session Replicate(const dataset::Session& base, int64_t frames, double fps) {
  dataset::Session s = base;
  s.frames.clear();
  s.corrections.clear();
  s.episodes.clear();
  const size_t n = base.frames.size();
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  for (int64_t k = 0; k < frames; ++k) {
    const size_t j = static_cast<size_t>(k) % n;
    if (k > 0 && j == 0) offset = offset * base.frames.back().world_from_cam;
    dataset::FrameRecord f = base.frames[j];
    f.index = k;
    f.t_s = k / fps;
    f.motion.t_s = f.t_s;
    f.vo.keyframe = std::max<int64_t>(0, k - (base.frames[j].index - base.frames[j].vo.keyframe));
    f.world_from_cam = offset * base.frames[j].world_from_cam;
    s.frames.push_back(f);
  }
  s.episodes.push_back(WholeVideoEpisode(frames));
  return s;
}

dataset::Session SessionFor(const std::string& video, const std::string& base_path, int64_t frames, double fps) {
  dataset::Session s = base_path.empty() ? SyntheticWalk(frames, fps) : Replicate(dataset::LoadSession(base_path), frames, fps);
  if (!video.empty()) {
    auto src = video::OpenFrameSource(video);
    s.source.path = video;
    s.source.width = src->Info().width;
    s.source.height = src->Info().height;
  } else {
    s.source.path = "/nonexistent/video.mp4";
    s.source.width = 1920;
    s.source.height = 1080;
  }
  s.source.fps = fps;
  s.source.frame_count = frames;
  dataset::RecomputeAutomaticLabels(s);
  return s;
}

std::pair<double, double> RssHwmMb() {
  std::ifstream in("/proc/self/status");
  double rss = 0, hwm = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) rss = std::stod(line.substr(6)) / 1024;
    if (line.rfind("VmHWM:", 0) == 0) hwm = std::stod(line.substr(6)) / 1024;
  }
  return {rss, hwm};
}

int64_t CountFrames(const std::string& video, double& fps) {
  auto src = video::OpenFrameSource(video);
  fps = src->Info().nominal_fps > 0 ? src->Info().nominal_fps : 30;
  return src->Info().frame_count_hint;
}

struct PlayOptions {
  bool vo_overlays = true;  // keypoints and matches (the inspection worker runs while playing)
  bool breakdown = false;   // paused-frame cost with parts of the UI switched off
  bool window = false;      // a GLFW window on $DISPLAY (Xvfb) instead of EGL offscreen
  // Inspections of every frame played computed before playing, so overlays are
  // drawn on every frame: the renderer's cost with them, not the worker's pace.
  bool overlays_ready = false;
  // Play while the studio makes the video's scrub proxy (a fresh folder), as
  // on the first opening of a video.
  bool proxy_building = false;
  // Playback speed; above AppState::proxy_playback_above_speed the studio
  // shows the scrub proxy (made first into BenchProxyFolder if missing).
  double speed = 1.0;
  bool scrub_proxy = true;
  bool play_from_proxy = false;  // ViewState::play_from_proxy (View menu)
};

// Where the benchmark keeps scrub proxies (found there on later runs).
std::filesystem::path BenchProxyFolder() { return std::filesystem::temp_directory_path() / "egonav-bench-proxy"; }

// The studio in a real GLFW window, fed the same hand-made input as the
// offscreen one: what a person sees under Xvfb, swap (the copy to the X
// server) included. No pacing, so the figure is the cost of a frame.
class WindowStudio {
 public:
  WindowStudio(ui::AppState& state, int width_px, int height_px) : width_(width_px), height_(height_px) {
    if (!glfwInit()) throw Error("bench", "glfwInit", "no display (run under xvfb-run)");
    window_ = ui::CreateGl33Window(width_px, height_px, "egonav bench");
    if (!window_) throw Error("bench", "glfwCreateWindow", "failed");
    glfwSwapInterval(0);
    host_ = std::make_unique<ui::ImGuiHost>(true);
    app_ = std::make_unique<ui::StudioApp>(state);
    presenter_ = std::make_unique<ui::WindowPresenter>(window_);
    std::printf("        window frames shown by %s\n", presenter_->partial() ? "copying the redrawn rectangles (GLX_MESA_copy_sub_buffer)"
                                                                        : "swapping buffers");
  }
  ~WindowStudio() {
    presenter_.reset();
    app_.reset();
    host_.reset();
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  void Step(double dt_s) {
    ui::InputFrame in;
    in.display_w = static_cast<float>(width_);
    in.display_h = static_cast<float>(height_);
    in.dt_s = static_cast<float>(dt_s);
    const auto t0 = Clock::now();
    glfwPollEvents();
    host_->BeginFrame(in);
    app_->Frame(dt_s);
    const auto t1 = Clock::now();
    presenter_->Present(*host_);
    glFinish();
    build_ms_ = Ms(t0, t1);
    render_ms_ = Ms(t1, Clock::now());
  }
  double last_build_ms() const { return build_ms_; }
  double last_render_ms() const { return render_ms_; }
  const ui::RenderStats& last_render_stats() const { return host_->renderer().last(); }

 private:
  int width_, height_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<ui::ImGuiHost> host_;
  std::unique_ptr<ui::StudioApp> app_;
  std::unique_ptr<ui::WindowPresenter> presenter_;
  double build_ms_ = 0, render_ms_ = 0;
};

// Paused-frame cost as parts of the UI are switched off one after another:
// where the software renderer's time goes.
template <typename Studio>
void PrintBreakdown(Studio& studio, ui::ViewState& v) {
  auto measure = [&](const char* what) {
    std::vector<double> t;
    for (int i = 0; i < 40; ++i) {
      const auto t0 = Clock::now();
      studio.Step(0);
      t.push_back(Ms(t0, Clock::now()));
    }
    std::printf("        paused, %-36s mean %.2f ms  (%d vertices, %d indices)\n", what, Summarise(t).mean,
                ImGui::GetIO().MetricsRenderVertices, ImGui::GetIO().MetricsRenderIndices);
  };
  measure("everything on:");
  ImGui::GetStyle().AntiAliasedLines = false;
  measure("without anti-aliased lines:");
  ImGui::GetStyle().AntiAliasedLines = true;
  v.show_keypoints = v.show_matches = v.show_outliers = v.show_horizon = v.show_vo_status = false;
  measure("without VO overlays:");
  v.show_raw = v.show_clipped = v.show_median = v.show_filtered = false;
  measure("also without plot series:");
  v.show_thumbnails = false;
  measure("also without thumbnails:");
}

template <typename Studio>
void BenchPlayIn(const std::string& video, const std::string& base, int width, int height, int frames,
                 const PlayOptions& options) {
  double fps = 60;
  const int64_t n = CountFrames(video, fps);
  ui::AppState state;
  const std::filesystem::path fresh_proxies =
      std::filesystem::temp_directory_path() / ("egonav-bench-fresh-proxy-" + std::to_string(::getpid()));
  if (options.proxy_building) {
    state.scrub_proxy_enabled = true;
    state.scrub_proxy_folder = fresh_proxies;
  } else if ((options.speed > 1 || options.play_from_proxy) && options.scrub_proxy) {
    state.scrub_proxy_enabled = true;
    state.scrub_proxy_folder = BenchProxyFolder();
  }
  ui::Document doc;
  doc.session = SessionFor(video, base, n, fps);
  state.SetDocument(std::move(doc));
  if (!options.proxy_building && state.scrub_proxy_enabled) {
    state.proxy_job.Join();  // made now if it is not in the folder yet
    state.PollJobs();
  }
  state.view.speed = options.speed;
  state.view.play_from_proxy = options.play_from_proxy;
  const bool skim =
      state.proxy_frames && (options.speed > state.proxy_playback_above_speed || options.play_from_proxy);
  Studio studio(state, width, height);
  auto& v = state.view;
  v.show_keypoints = v.show_matches = v.show_outliers = v.show_horizon = v.show_vo_status = true;
  v.show_raw = v.show_clipped = v.show_median = v.show_filtered = true;
  if (!options.vo_overlays) v.show_keypoints = v.show_matches = v.show_outliers = false;
  for (int i = 0; i < 10; ++i) studio.Step(0);  // warm up: textures, first decode
  state.frames->Wait(state.view.frame, 10);
  if (options.overlays_ready) {
    state.inspections = std::make_unique<ui::InspectionCache>(state.doc->session, static_cast<size_t>(frames) + 60);
    for (int64_t f = 0; f < frames + 10; ++f) state.inspections->Wait(state.view.frame + f, 60);
  }
  v.playing = true;
  std::vector<double> times, build, render, redrawn;
  int64_t shown_behind = 0, overlays_missing = 0;
  const double dt = 1.0 / 60;
  for (int i = 0; i < frames && v.playing; ++i) {
    const auto t0 = Clock::now();
    studio.Step(dt);
    const double ms = Ms(t0, Clock::now());
    times.push_back(ms);
    build.push_back(studio.last_build_ms());
    render.push_back(studio.last_render_ms());
    redrawn.push_back(100.0 * studio.last_render_stats().pixels_redrawn / studio.last_render_stats().pixels_total);
    if (!(skim ? state.proxy_frames->Get(v.frame) : state.frames->Get(v.frame))) ++shown_behind;
    if (state.geometry.overlay_points == 0) ++overlays_missing;
    // Pace like a 60 Hz display: the decoder gets the rest of each 16.7 ms.
    const double left_ms = 1000 * dt - ms;
    if (left_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(left_ms));
  }
  const Summary s = Summarise(times), sb = Summarise(build), sr = Summarise(render);
  const auto st = state.frames->Stats();
  std::printf("play    %s (%dx%d @ %.0f fps), UI %dx%d %s, %s, %zu frames at %gx%s:\n", video.c_str(),
              state.doc->session.source.width, state.doc->session.source.height, fps, width, height,
              options.window ? "in a GLFW window (swap included)" : "offscreen (EGL)",
              options.vo_overlays ? "all overlays on" : "VO overlays off", times.size(), options.speed,
              skim ? " from the scrub proxy" : "");
  std::printf("        UI frame time mean %.2f ms  p50 %.2f  p95 %.2f  max %.2f  (%.0f fps possible; target 16.7 ms)\n",
              s.mean, s.p50, s.p95, s.max, 1000 / s.mean);
  std::printf("        of which building the UI (CPU, texture upload, shader canvas) mean %.2f ms, ImGui draw + glFinish mean %.2f ms\n",
              sb.mean, sr.mean);
  std::printf("        pixels redrawn per frame mean %.1f %%  p95 %.1f %% (the rest kept from the frame before)\n",
              Summarise(redrawn).mean, Summarise(redrawn).p95);
  std::printf("        video frame not yet decoded on %lld of %zu UI frames (decoded %lld, seeks %lld); "
              "overlays not ready on %lld\n",
              static_cast<long long>(shown_behind), times.size(), static_cast<long long>(st.decoded),
              static_cast<long long>(st.seeks), static_cast<long long>(overlays_missing));
  if (options.proxy_building) {
    const ui::JobSnapshot proxy = state.proxy_job.Snapshot();
    std::printf("        meanwhile the scrub proxy (nice 10) got to frame %lld of %lld%s\n",
                static_cast<long long>(proxy.done), static_cast<long long>(proxy.total),
                proxy.running ? "" : " (done)");
  }
  // Static frame with all overlays (no decoding, only drawing).
  v.playing = false;
  state.frames->Wait(v.frame, 10);
  state.inspections->Wait(v.frame, 30);
  std::vector<double> still;
  for (int i = 0; i < 60; ++i) {
    const auto t0 = Clock::now();
    studio.Step(0);
    still.push_back(Ms(t0, Clock::now()));
  }
  const Summary ss = Summarise(still);
  std::printf("        paused on a frame with %zu keypoints + %zu match lines drawn by the shaders: mean %.2f ms  p95 %.2f\n",
              state.geometry.overlay_points, state.geometry.overlay_lines, ss.mean, ss.p95);
  if (options.breakdown) PrintBreakdown(studio, v);
  state.CloseDocument();  // stops a proxy still being made
  std::error_code ec;
  std::filesystem::remove_all(fresh_proxies, ec);
}

void BenchPlay(const std::string& video, const std::string& base, int width, int height, int frames,
               const PlayOptions& options) {
  if (options.window) BenchPlayIn<WindowStudio>(video, base, width, height, frames, options);
  else BenchPlayIn<ui::OffscreenStudio>(video, base, width, height, frames, options);
}

// Random seeks through the studio's caches. With a scrub proxy (built first,
// timed, into a temporary folder), "shown" is when the proxy's or the exact
// frame is there to draw; "exact" is when the decoded frame is.
void BenchSeek(const std::string& video, int seeks, const char* label, bool with_proxy) {
  double fps = 60;
  const int64_t n = CountFrames(video, fps);
  std::unique_ptr<ui::FrameCache> proxy;
  const std::filesystem::path proxy_dir = BenchProxyFolder();
  if (with_proxy) {
    const video::ScrubProxyOptions options;
    const auto path = video::ScrubProxyPath(video, proxy_dir, options);
    if (std::filesystem::exists(path)) {
      std::printf("proxy   %s: %s (%.1f MB), found in the folder\n", label, path.c_str(),
                  std::filesystem::file_size(path) / 1e6);
    } else {
      const auto t0 = Clock::now();
      video::BuildScrubProxy(video, path, options, {});
      const double s = Ms(t0, Clock::now()) / 1000;
      std::printf("proxy   %s: %s (%.1f MB), made in %.1f s (%.0f frames/s)\n", label, path.c_str(),
                  std::filesystem::file_size(path) / 1e6, s, n / std::max(1e-3, s));
    }
    proxy = std::make_unique<ui::FrameCache>(path, ui::ScrubProxyFrameOptions());
    proxy->Wait(0, 30);
  }
  ui::FrameCache cache(video, {});
  cache.Wait(0, 30);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> pick(0, n - 1);
  std::vector<double> times, shown, backward, forward;
  int64_t last = 0;
  for (int i = 0; i < seeks; ++i) {
    const int64_t f = pick(rng);
    const auto t0 = Clock::now();
    if (proxy) {  // as the video panel does each UI frame: the exact frame, else the proxy's
      while (!cache.Get(f) && !proxy->Get(f) && Ms(t0, Clock::now()) < 60e3)
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      shown.push_back(Ms(t0, Clock::now()));
    }
    auto img = cache.Wait(f, 60);
    const double ms = Ms(t0, Clock::now());
    if (!img) std::printf("        seek to %lld timed out\n", static_cast<long long>(f));
    times.push_back(ms);
    (f < last ? backward : forward).push_back(ms);
    last = f;
  }
  const Summary s = Summarise(times), b = Summarise(backward), fw = Summarise(forward);
  std::printf("seek    %s: %s, %lld frames, %d random seeks through FrameCache (target < 150 ms):\n", label, video.c_str(),
              static_cast<long long>(n), seeks);
  if (proxy) {
    const Summary sh = Summarise(shown);
    std::printf("        shown (scrub proxy or exact) mean %.1f ms  p95 %.1f  max %.1f\n", sh.mean, sh.p95, sh.max);
  }
  std::printf("        exact: all mean %.0f ms  p95 %.0f  max %.0f | forward (%zu) mean %.0f p95 %.0f | backward (%zu) mean %.0f p95 %.0f\n",
              s.mean, s.p95, s.max, forward.size(), fw.mean, fw.p95, backward.size(), b.mean, b.p95);
}

// The first opening of a video, before its scrub proxy exists: as the
// studio's proxy job, a low-priority thread decodes the keyframe previews and
// then starts on the proxy (into a folder removed afterwards); seeks made
// once the previews are there are "shown" when the exact frame or the preview
// of the keyframe at or before the target is, "exact" when the decoded frame is.
void BenchFirstOpenSeek(const std::string& video, int seeks, const char* label) {
  double fps = 60;
  const int64_t n = CountFrames(video, fps);
  const video::ScrubProxyOptions proxy_options;
  auto previews = std::make_shared<video::KeyframePreviews>();
  std::atomic<bool> stop{false}, previews_done{false};
  std::atomic<double> previews_s{-1};
  const std::filesystem::path folder = BenchProxyFolder() / "first-open";
  std::thread job([&] {
    ui::LowerThisThreadPriority(10);
    const auto t0 = Clock::now();
    try {
      video::DecodeKeyframePreviews(video, proxy_options.width_px, *previews, {{}, &stop});
      previews_s = Ms(t0, Clock::now()) / 1000;
      previews_done = true;
      video::BuildScrubProxy(video, folder / "proxy.mp4", proxy_options, {{}, &stop});
    } catch (const std::exception& e) {
      if (!stop) std::printf("        first opening: %s\n", e.what());
    }
    previews_done = true;
  });
  ui::FrameCache cache(video, {});
  cache.Wait(0, 30);
  while (!previews_done) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::mt19937 rng(11);
  std::uniform_int_distribution<int64_t> pick(0, n - 1);
  std::vector<double> shown, exact, behind;
  for (int i = 0; i < seeks; ++i) {
    const int64_t f = pick(rng);
    const auto t0 = Clock::now();
    std::optional<video::KeyframePreview> key;
    while (!cache.Get(f) && !(key = previews->AtOrBefore(f)) && Ms(t0, Clock::now()) < 60e3)
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    shown.push_back(Ms(t0, Clock::now()));
    if (key) behind.push_back(static_cast<double>(f - key->frame_index));
    cache.Wait(f, 60);
    exact.push_back(Ms(t0, Clock::now()));
  }
  stop = true;
  job.join();
  std::error_code ec;
  std::filesystem::remove_all(folder, ec);
  const Summary sh = Summarise(shown), ex = Summarise(exact), bh = Summarise(behind);
  std::printf("first   %s: %s, first opening (no scrub proxy yet; it is being made beside at nice +10)\n", label,
              video.c_str());
  std::printf("        keyframe previews: %zu in %.1f s, %.1f MB\n", previews->DecodedCount(), previews_s.load(),
              previews->Bytes() / 1e6);
  std::printf("        %d random seeks: shown (keyframe preview or exact) mean %.1f ms  p95 %.1f  max %.1f\n", seeks,
              sh.mean, sh.p95, sh.max);
  std::printf("        the preview's keyframe is mean %.1f, p95 %.0f, max %.0f frames before the target\n", bh.mean,
              bh.p95, bh.max);
  std::printf("        exact: mean %.0f ms  p95 %.0f  max %.0f (target < 150 ms)\n", ex.mean, ex.p95, ex.max);
}

// Writing the 10-minute session: what a Ctrl+S waits for, and what the
// autosave thread takes off the UI thread.
void BenchSave(const dataset::Session& session) {
  const auto path = std::filesystem::temp_directory_path() / ("egonav-bench-save-" + std::to_string(::getpid()) + ".json");
  std::vector<double> save;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = Clock::now();
    dataset::SaveSession(session, path);
    save.push_back(Ms(t0, Clock::now()));
  }
  const Summary s = Summarise(save);
  std::printf("save    the same session written (%.1f MB): mean %.0f ms  max %.0f (autosaves are written on their own thread)\n",
              std::filesystem::file_size(path) / 1e6, s.mean, s.max);
  std::filesystem::remove(path);
}

void BenchStrip(const std::string& base, int width, int height) {
  const int64_t n = 36000;
  ui::AppState state;
  ui::Document doc;
  doc.session = SessionFor("", base, n, 60);
  state.SetDocument(std::move(doc));
  state.video_missing = false;
  ui::OffscreenStudio studio(state, width, height);
  for (int i = 0; i < 5; ++i) studio.Step(0);
  std::vector<double> total, refresh, draw;
  for (int i = 0; i < 12; ++i) {
    motion::MotionOptions o = state.doc->session.motion;
    o.turn_threshold = 0.3 + 0.02 * i;
    o.forward_threshold = 0.2 + 0.01 * (i % 3);
    const auto t0 = Clock::now();
    state.Do(std::make_unique<ui::SetMotionOptionsCommand>(o, "turn threshold"));  // recomputes labels + Refresh
    const auto t1 = Clock::now();
    studio.Step(0);  // the strip, plots, trajectory and review drawn with the new labels
    const auto t2 = Clock::now();
    total.push_back(Ms(t0, t2));
    refresh.push_back(Ms(t0, t1));
    draw.push_back(Ms(t1, t2));
  }
  const Summary t = Summarise(total), r = Summarise(refresh), d = Summarise(draw);
  std::printf("strip   parameter change -> updated strip, %lld-frame (10 min at 60 fps) session, UI %dx%d (target < 100 ms):\n",
              static_cast<long long>(n), width, height);
  std::printf("        total mean %.1f ms  p95 %.1f  max %.1f | relabel + derived data mean %.1f (refresh %.1f) | draw mean %.1f\n",
              t.mean, t.p95, t.max, r.mean, state.derived.refresh_ms, d.mean);
  BenchSave(state.doc->session);
}


void BenchMemory(const std::string& long_video, const std::string& base, int width, int height,
                 bool scrub_proxy) {
  double fps = 60;
  const int64_t n = CountFrames(long_video, fps);
  const auto before = RssHwmMb();
  ui::AppState state;
  state.scrub_proxy_enabled = scrub_proxy;  // made by the seek figure, found in the folder
  state.scrub_proxy_folder = BenchProxyFolder();
  ui::Document doc;
  doc.session = SessionFor(long_video, base, n, fps);
  state.SetDocument(std::move(doc));
  ui::OffscreenStudio studio(state, width, height);
  auto& v = state.view;
  v.show_keypoints = v.show_matches = v.show_horizon = true;
  for (int i = 0; i < 5; ++i) studio.Step(0);
  // Play 10 s, then jump around (forward only: backward seeks reopen and
  // decode from the start in this build of core/video), thumbnails filling in.
  v.playing = true;
  for (int i = 0; i < 600; ++i) studio.Step(1.0 / 60);
  v.playing = false;
  for (int64_t f : {n / 4, n / 2, 3 * n / 4}) {
    state.SetFrame(f);
    state.frames->Wait(f, 120);
    for (int i = 0; i < 60; ++i) studio.Step(1.0 / 60);
  }
  state.thumbnails->WaitForRequested(120);
  studio.Step(0);
  const auto after = RssHwmMb();
  std::printf("memory  %s (%lld frames, %dx%d) open with a %lld-frame session, after playing 10 s, 3 seeks, thumbnails:\n",
              long_video.c_str(), static_cast<long long>(n), state.doc->session.source.width,
              state.doc->session.source.height, static_cast<long long>(n));
  std::printf("        VmRSS %.0f MB  VmHWM %.0f MB  (process before opening: %.0f MB; target < 1536 MB)\n", after.first,
              after.second, before.first);
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // figures appear as they are measured
  CLI::App cli{"egonav studio benchmark (headless EGL)"};
  std::string video, long_video, base;
  int width = 1600, height = 1000, frames = 600, seeks = 30;
  bool skip_play = false, play_only = false, scrub_proxy = true, first_open = false;
  cli.add_option("--video", video, "1080p60 video to play and seek in (egonav sim walk --size 1920x1080 --fps 60)")->required();
  cli.add_option("--long-video", long_video, "10-minute 1080p video for the seek and memory figures");
  cli.add_option("--session", base, "processed session whose frames are replicated (default: a synthetic walk)");
  cli.add_option("--width", width, "UI width, pixels");
  cli.add_option("--height", height, "UI height, pixels");
  cli.add_option("--frames", frames, "UI frames to play");
  cli.add_option("--seeks", seeks, "random seeks per video");
  cli.add_flag("--skip-play", skip_play, "skip the playback figure");
  cli.add_flag("--play-only", play_only, "only the playback figure (for profiling)");
  cli.add_flag("!--no-scrub-proxy", scrub_proxy, "seek without scrub proxies (exact frames only)");
  cli.add_flag("--first-open", first_open,
               "also seek as on a video's first opening: keyframe previews, the scrub proxy being made");
  PlayOptions play;
  cli.add_flag("--proxy-building", play.proxy_building, "play while the video's scrub proxy is being made");
  cli.add_option("--speed", play.speed, "playback speed (above 1.5 the studio plays the scrub proxy)");
  cli.add_flag("--play-from-proxy", play.play_from_proxy, "play the scrub proxy at any speed (View menu)");
  cli.add_flag("!--no-vo-overlays", play.vo_overlays, "play without keypoint/match overlays");
  cli.add_flag("--breakdown", play.breakdown, "paused-frame cost with parts of the UI switched off");
  cli.add_flag("--window", play.window, "play in a GLFW window on $DISPLAY (xvfb-run) instead of EGL offscreen");
  cli.add_flag("--overlays-ready", play.overlays_ready,
               "compute the played frames' inspections first, so every frame has its overlays");
  CLI11_PARSE(cli, argc, argv);
  play.scrub_proxy = scrub_proxy;
  try {
    if (!skip_play) BenchPlay(video, base, width, height, frames, play);
    if (play_only) return 0;
    BenchSeek(video, seeks, "20 s", scrub_proxy);
    if (!long_video.empty()) BenchSeek(long_video, seeks, "10 min", scrub_proxy);
    if (first_open) {
      BenchFirstOpenSeek(video, seeks, "20 s");
      if (!long_video.empty()) BenchFirstOpenSeek(long_video, seeks, "10 min");
    }
    BenchStrip(base, width, height);
    if (!long_video.empty()) BenchMemory(long_video, base, width, height, scrub_proxy);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "egonav_bench_gui: %s\n", e.what());
    return 1;
  }
  return 0;
}
