// egonav-gui ("egonav studio"): argument parsing and the window loop only; the
// UI lives in ui/.
//
//   egonav-gui [SESSION.json | VIDEO]               interactive (GLFW window); a video is processed
//   egonav-gui SESSION.json --frame N --screenshot out.png   one frame, no display (EGL)
//   egonav-gui --script edits.txt                    scripted edits, no display
//   add --window to render scripts/screenshots through GLFW (e.g. under Xvfb)
#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
// Our GL declarations first; GLFW must not pull in the legacy GL header.
#include "ui/gfx/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>
#include <opencv2/imgcodecs.hpp>

#include "app/unknown_flag.h"
#include "core/util/error.h"
#include "core/video/library_log.h"
#include "ui/app/app_state.h"
#include "ui/app/offscreen_app.h"
#include "ui/app/script.h"
#include "ui/app/studio_app.h"
#include "ui/gfx/imgui_host.h"
#include "ui/gfx/offscreen_gl.h"
#include "ui/gfx/theme.h"
#include "ui/gfx/window_presenter.h"

namespace {

// "1.5" -> 1.5 within the UI's range; nullopt for anything else ("auto").
std::optional<float> ParseUiScale(const std::string& text) {
  char* end = nullptr;
  const float value = std::strtof(text.c_str(), &end);
  if (end == text.c_str() || *end != 0 || !(value >= egonav::ui::kMinUiScale && value <= egonav::ui::kMaxUiScale))
    return std::nullopt;
  return value;
}

// The primary monitor's content scale (its dpi over 96), rounded to a
// quarter: 1 where GLFW cannot tell.
float ScreenUiScale() {
  float x = 1, y = 1;
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) glfwGetMonitorContentScale(monitor, &x, &y);
  const float scale = std::round(std::max(x, y) * 4) / 4;
  return std::isfinite(scale) && scale >= egonav::ui::kMinUiScale ? std::min(scale, egonav::ui::kMaxUiScale) : 1.0f;
}

// "walk.json * - egonav studio": the session's file, '*' with unsaved changes.
std::string WindowTitle(const egonav::ui::AppState& state) {
  if (!state.doc) return "egonav studio";
  const std::string name = state.doc->path.empty() ? "unsaved session" : state.doc->path.filename().string();
  return name + (state.doc->dirty() ? " *" : "") + " - egonav studio";
}

egonav::ui::AppState* g_state = nullptr;
egonav::ui::WindowPresenter* g_presenter = nullptr;

// Set by SIGTERM or SIGHUP (a logout, `kill`): the loop keeps the edits and quits.
std::atomic<bool> g_terminate{false};
extern "C" void OnTerminate(int) { g_terminate = true; }

void PrintScriptWarning(const std::string& warning) {
  std::fprintf(stderr, "egonav-gui: warning: %s\n", warning.c_str());
}

// A script ends the studio without the unsaved-changes question: its edits
// not saved are said, in a window as offscreen.
void WarnOfUnsavedScriptEdits(const egonav::ui::AppState& state, const std::string& script) {
  if (state.doc && state.doc->dirty())
    std::fprintf(stderr, "egonav-gui: warning: %s: the script ended with unsaved changes to %s (add 'save')\n",
                 script.c_str(), state.doc->path.empty() ? "the session" : state.doc->path.c_str());
}

void OnDrop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count && g_state; ++i) g_state->HandleDroppedPath(paths[i]);
}

// The window was uncovered (an X Expose): the screen needs all of it again.
void OnRefresh(GLFWwindow*) {
  if (g_presenter) g_presenter->Expose();
  if (g_state && g_state->wake_ui) g_state->wake_ui();
}

int RunWindow(egonav::ui::AppState& state, int width, int height, bool size_given, const std::string& screenshot,
              const std::string& script) {
  if (!glfwInit()) {
    std::fprintf(stderr, "egonav-gui: error: cannot open a window (no display?); use --screenshot/--script without --window\n");
    return 1;
  }
  GLFWwindow* window = egonav::ui::CreateGl33Window(width, height, "egonav studio");
  if (!window) {
    std::fprintf(stderr, "egonav-gui: error: glfwCreateWindow failed\n");
    glfwTerminate();
    return 1;
  }
  if (!(state.ui_scale > 0)) {  // nothing chosen: the screen's
    // Where the platform scales windows itself (Wayland, macOS: more
    // framebuffer pixels than window units), the screen's scale is in that.
    int fw = 0, fh = 0, ww = 0, wh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    glfwGetWindowSize(window, &ww, &wh);
    const float platform = ww > 0 && fw > ww ? static_cast<float>(fw) / ww : 1.0f;
    state.SetUiScale(ScreenUiScale() / platform, /*keep=*/false);
  }
  if (!size_given && state.ui_scale != 1.0f) {  // the default window at that size, within the screen
    int x = 0, y = 0, w = 0, h = 0;
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
    width = static_cast<int>(width * state.ui_scale);
    height = static_cast<int>(height * state.ui_scale);
    if (w > 0 && h > 0) width = std::min(width, w * 9 / 10), height = std::min(height, h * 9 / 10);
    glfwSetWindowSize(window, width, height);
  }
  glfwSwapInterval(1);
  int rc = 0;
  {
    egonav::ui::ImGuiHost host(false, state.ui_scale);
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    egonav::ui::StudioApp app(state);
    egonav::ui::WindowPresenter presenter(window);
    g_state = &state;
    g_presenter = &presenter;
    glfwSetDropCallback(window, OnDrop);
    glfwSetWindowRefreshCallback(window, OnRefresh);
    // `show`: present the frame on screen; otherwise it is only rendered into the back buffer (screenshots).
    auto render_once = [&](double dt, bool show) {
      host.SetUiScale(state.ui_scale);
      ImGui_ImplGlfw_NewFrame();
      host.BeginFrameExternal();
      app.Frame(dt);
      if (show) presenter.Present(host);
      else host.EndFrame();
    };
    auto grab = [&](const std::filesystem::path& png) {
      for (int i = 0; i < 3; ++i) render_once(0, false);
      int w, h;
      glfwGetFramebufferSize(window, &w, &h);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
      glReadBuffer(GL_BACK);
      cv::imwrite(png.string(), egonav::ui::ReadPixelsBgr(w, h));
    };
    try {
      if (!script.empty()) {
        egonav::ui::RunScript(state, script, {grab, PrintScriptWarning});
        WarnOfUnsavedScriptEdits(state, script);
      } else if (!screenshot.empty()) {
        grab(screenshot);
      } else {
        // An idle studio sleeps until input or a background result (the
        // caches call wake_ui) instead of redrawing as fast as it can: with
        // software rendering that kept a core busy and slowed the workers.
        // A woken frame is followed by one more, for ImGui's state to settle.
        // While playing, frames are paced to 60 Hz: software GL has no vsync to
        // wait on, and a frame drawn sooner would only take CPU from the decoder.
        constexpr double kSoonInterval_s = 0.1, kIdleInterval_s = 1.0, kFrameInterval_s = 1.0 / 60;
        state.wake_ui = glfwPostEmptyEvent;
        double last = glfwGetTime();
        bool settle = false;
        std::string title = "egonav studio";
        std::signal(SIGTERM, OnTerminate);
        std::signal(SIGHUP, OnTerminate);
        while (!state.quit) {
          if (g_terminate) {  // noticed within a wait's timeout (1 s at most)
            state.KeepEditsAndQuit();
            break;
          }
          const auto policy = state.RedrawPolicy();
          if (policy == egonav::ui::AppState::Redraw::kContinuous || settle) {
            glfwPollEvents();
            settle = false;
          } else {
            const double interval = policy == egonav::ui::AppState::Redraw::kSoon ? kSoonInterval_s : kIdleInterval_s;
            const double before = glfwGetTime();
            glfwWaitEventsTimeout(interval);
            settle = glfwGetTime() - before < interval;  // woken by an event, not by the timeout
          }
          if (glfwWindowShouldClose(window)) {
            glfwSetWindowShouldClose(window, GLFW_FALSE);
            app.RequestClose();
          }
          const double now = glfwGetTime();
          render_once(now - last, true);
          last = now;
          // The session and its unsaved state, to tell studio windows apart in a task bar.
          const std::string wanted = WindowTitle(state);
          if (wanted != title) glfwSetWindowTitle(window, (title = wanted).c_str());
          if (policy == egonav::ui::AppState::Redraw::kContinuous) {
            // Events (mouse moves, a decoded frame waking the loop) end a wait early: wait again.
            for (double spare_s; (spare_s = now + kFrameInterval_s - glfwGetTime()) > 1e-3;) glfwWaitEventsTimeout(spare_s);
          }
        }
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "egonav-gui: error: %s\n", e.what());
      rc = 1;
    }
    g_state = nullptr;
    g_presenter = nullptr;
    state.wake_ui = nullptr;
    ImGui_ImplGlfw_Shutdown();
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  egonav::video::QuietLibraryLogs();
  CLI::App cli{"egonav studio: curate walking videos into robot episodes", "egonav-gui"};
  std::string session, screenshot, script;
  int64_t frame = 0;
  int width = 1600, height = 1000;
  bool window = false, no_scrub_proxy = false;
  std::string ui_scale = "auto";
  cli.add_option("SESSION", session, "Session JSON (or a video) to open");
  cli.add_option("--frame", frame, "Frame to show (with --screenshot)");
  cli.add_option("--screenshot", screenshot, "Render one frame of the UI to this PNG and exit");
  cli.add_option("--script", script, "Run the commands in this file and exit");
  cli.add_option("--width", width, "Window / image width, pixels")->capture_default_str()->check(CLI::Range(64, 16384));
  cli.add_option("--height", height, "Window / image height, pixels")->capture_default_str()->check(CLI::Range(64, 16384));
  cli.add_option("--ui-scale", ui_scale,
                 "UI size factor, e.g. 1.5 (default: $EGONAV_UI_SCALE, else the size last chosen in View > UI size, "
                 "else the screen's content scale; 1 for --screenshot and --script)")
      ->capture_default_str()
      ->check([](const std::string& text) -> std::string {
        return ParseUiScale(text) || text == "auto" ? "" : "must be a number in [0.5, 4] or auto";
      });
  cli.add_flag("--window", window, "Render --screenshot/--script through a GLFW window (Xvfb) instead of EGL");
  cli.add_flag("--no-scrub-proxy", no_scrub_proxy,
               "do not make or use scrub proxies (small copies of videos for instant seeks, kept in "
               "$EGONAV_PROXY_DIR or ~/.cache/egonav/proxies)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return cli.exit(e);  // --help
  } catch (const CLI::ParseError& e) {
    // One line and status 2, as egonav's usage mistakes (CLI11's own exit had
    // printed its text and exited 109 for an unknown flag).
    const std::string flag = egonav::cli::UnknownFlag(cli, argc, argv);
    if (!flag.empty()) std::fprintf(stderr, "egonav-gui: error: %s\n", flag.c_str());
    else std::fprintf(stderr, "egonav-gui: error: %s (see --help)\n", e.what());
    return 2;
  }

  egonav::ui::AppState state;
  const bool headless = !screenshot.empty() || !script.empty();
  // Screenshots and scripts render the same everywhere: a preference kept on
  // this machine does not change them, an explicit flag or variable does.
  const char* env_scale = std::getenv("EGONAV_UI_SCALE");
  std::optional<float> scale = ParseUiScale(ui_scale);
  if (!scale && ui_scale == "auto" && env_scale && *env_scale) {
    scale = ParseUiScale(env_scale);
    if (!scale) {
      std::fprintf(stderr, "egonav-gui: error: EGONAV_UI_SCALE=%s: must be a number in [0.5, 4]\n", env_scale);
      return 2;
    }
  }
  if (!scale && !headless) scale = egonav::ui::SavedUiScale();
  state.ui_scale = scale.value_or(headless ? 1.0f : 0.0f);  // 0: the screen's, once GLFW is up
  state.remember_ui_scale = !headless;
  state.wait_for_frames = headless;
  state.scrub_proxy_enabled = !headless && !no_scrub_proxy;
  try {
    // A process output folder opens its session; a video is processed as if
    // dropped on the window (worker thread, progress bar, Cancel); scripts
    // process with `process`.
    if (!session.empty() && std::filesystem::is_directory(session) &&
        std::filesystem::exists(std::filesystem::path(session) / "session.json"))
      session = (std::filesystem::path(session) / "session.json").string();
    std::string extension = std::filesystem::path(session).extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const bool is_session = extension == ".json";
    if (!session.empty() && !is_session && headless)
      throw egonav::Error("session", session,
                          "--screenshot and --script open a session JSON; process a video first (egonav process, or "
                          "the script's process command)");
    if (!session.empty() && is_session) {
      try {
        state.OpenSession(session);
      } catch (const std::exception& e) {
        // Started from a file manager or a launcher, a session that cannot be
        // opened (from a newer egonav, damaged) is said in the window, which
        // stays open; the process had exited with the error on a terminal
        // nobody saw.
        if (headless) throw;
        std::fprintf(stderr, "egonav-gui: error: %s\n", e.what());
        state.ShowError(e.what());
      }
    }
    if (!session.empty() && !is_session && !headless) state.HandleDroppedPath(session);
    if (headless) {
      state.recovery_offer.clear();
      if (state.video_missing && state.doc)  // nobody to ask: render without frames, and say so
        std::fprintf(stderr, "egonav-gui: warning: the session's video is not at %s: the picture is left out\n",
                     state.doc->session.source.path.c_str());
      if (!state.video_other_file.empty())
        std::fprintf(stderr, "egonav-gui: warning: the session's video %s %s: the picture may not be the frames labelled\n",
                     state.doc->session.source.path.c_str(), state.video_other_file.c_str());
      state.video_missing = false;
      state.video_other_file_kept = true;  // said just above
    }
    if (cli.count("--frame") > 0) {
      // A frame the session does not have is an error: a screenshot of the
      // nearest one would pass for the frame asked for.
      if (!state.doc) throw egonav::Error("--frame", "", "shows a frame of a session; give the session's JSON");
      const int64_t first = state.first_frame(), end = first + state.frame_count();
      if (frame < first || frame >= end)
        throw egonav::Error("--frame " + std::to_string(frame), "",
                            "not a frame of " + session + " (its frames are " + std::to_string(first) + " to " +
                                std::to_string(end - 1) + ")");
      state.SetFrame(frame);
    }
    if (headless && !window) {
      egonav::ui::OffscreenStudio studio(state, width, height);
      if (!script.empty()) {
        egonav::ui::RunScript(state, script,
                              {[&](const std::filesystem::path& png) { studio.Screenshot(png); }, PrintScriptWarning});
        WarnOfUnsavedScriptEdits(state, script);
      }
      if (!screenshot.empty()) studio.Screenshot(screenshot);
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "egonav-gui: error: %s\n", e.what());
    return 1;
  }
  return RunWindow(state, width, height, cli.count("--width") + cli.count("--height") > 0, screenshot, script);
}
