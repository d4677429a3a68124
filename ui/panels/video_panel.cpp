// Video view: the current frame as a GL texture with toggleable overlays
// (keypoints, matches to the keyframe with inliers/outliers, VO numbers and
// status, the robot frame's forward direction and horizon). Frame, keypoints
// and matches are drawn by VideoCanvas (shaders/), from a draw callback; the
// few text and horizon items by ImDrawList.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include <imgui.h>

#include "core/geometry/rotation.h"
#include "ui/app/app_state.h"
#include "ui/gfx/incremental_renderer.h"
#include "ui/gfx/palette.h"
#include "ui/gfx/texture.h"
#include "ui/gfx/texture_registry.h"
#include "ui/gfx/theme.h"
#include "ui/gfx/video_canvas.h"
#include "ui/model/vo_info.h"
#include "ui/panels/layout.h"
#include "ui/panels/panel.h"

namespace egonav::ui {
namespace {

struct Layer {
  const char* label;
  bool ViewState::*on;
  uint32_t colour;  // 0: no swatch
};
constexpr Layer kLayers[] = {{"keypoints", &ViewState::show_keypoints, theme::kKeypoint},
                             {"inlier matches", &ViewState::show_matches, theme::kInlier},
                             {"outliers", &ViewState::show_outliers, theme::kOutlier},
                             {"horizon + forward", &ViewState::show_horizon, theme::kHorizon},
                             {"VO info", &ViewState::show_vo_status, 0}};

// The overlay toggles in one row when they fit; in a narrow window (640 px)
// one "overlays" button opening them in a list, so the picture keeps the row.
void DrawLayerToggles(ViewState& v, UiGeometry& geo) {
  const float kGap = Px(14);
  float row_w = 0;
  for (const Layer& layer : kLayers)
    row_w += (layer.colour ? CheckboxWithSwatchWidth(layer.label) : CheckboxWidth(layer.label)) + kGap;
  const bool one_row = row_w - kGap <= ImGui::GetContentRegionAvail().x;
  auto draw = [&](bool in_row) {
    for (size_t i = 0; i < std::size(kLayers); ++i) {
      const Layer& layer = kLayers[i];
      const bool first = !in_row || i == 0;
      if (layer.colour) {
        CheckboxWithSwatch(layer.label, &(v.*layer.on), layer.colour, first);
      } else {
        if (!first) SameLineIfFitsWidth(CheckboxWidth(layer.label), kGap);
        ImGui::Checkbox(layer.label, &(v.*layer.on));
      }
    }
  };
  geo.overlays_button_x = geo.overlays_button_y = 0;
  if (one_row) {
    draw(true);
    return;
  }
  int on = 0;
  for (const Layer& layer : kLayers) on += v.*layer.on;
  const std::string button = "overlays (" + std::to_string(on) + " of " + std::to_string(std::size(kLayers)) + ")";
  if (ImGui::Button(button.c_str())) ImGui::OpenPopup("overlays");
  geo.overlays_button_x = (ImGui::GetItemRectMin().x + ImGui::GetItemRectMax().x) / 2;
  geo.overlays_button_y = (ImGui::GetItemRectMin().y + ImGui::GetItemRectMax().y) / 2;
  if (ImGui::BeginPopup("overlays")) {
    draw(false);
    ImGui::EndPopup();
  }
}

class VideoPanel : public Panel {
 public:
  ~VideoPanel() override { ForgetTexture(reinterpret_cast<uintptr_t>(this)); }
  const char* Title() const override { return "Video"; }
  PanelSlot Slot() const override { return PanelSlot::kVideo; }

  void Draw(AppState& app) override {
    ViewState& v = app.view;
    UiGeometry& geo = app.geometry;
    DrawLayerToggles(v, geo);
    if (!app.doc) {
      ImGui::TextDisabled("No session open. File > Open, or drop a session JSON or a video here.");
      return;
    }
    const dataset::Session& s = app.doc->session;
    ShowCurrentFrame(app);
    // Letterboxed, centred picture in the remaining area.
    const ImVec2 area0 = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(area0, ImVec2(area0.x + avail.x, area0.y + avail.y), IM_COL32(12, 13, 15, 255));
    // The exact frames' shape, also while a scrub-proxy frame (height rounded to even) is shown.
    const double aspect = app.frames && app.frames->Info().height > 0
                              ? double(app.frames->Info().width) / app.frames->Info().height
                          : texture_.empty() ? (s.source.height > 0 ? double(s.source.width) / s.source.height : 16.0 / 9)
                                             : double(texture_.width()) / texture_.height();
    float w = avail.x, h = static_cast<float>(avail.x / aspect);
    if (h > avail.y) {
      h = avail.y;
      w = static_cast<float>(avail.y * aspect);
    }
    w = std::floor(w);
    h = std::floor(h);
    if (w < 8 || h < 8) return;
    const ImVec2 p0(std::floor(area0.x + (avail.x - w) / 2), std::floor(area0.y + (avail.y - h) / 2));
    geo.video_x0 = p0.x;
    geo.video_y0 = p0.y;
    geo.video_x1 = p0.x + w;
    geo.video_y1 = p0.y + h;
    ImGui::SetCursorScreenPos(p0);

    const bool want_inspection = v.show_keypoints || v.show_matches || v.show_outliers;
    std::shared_ptr<const Inspection> ins;
    if (want_inspection && app.inspections) {
      ins = app.wait_for_frames ? app.inspections->Wait(v.frame, 60.0)
                                : app.inspections->Get(v.frame, v.playing ? v.speed * app.fps() : 0.0);
      // From the feature log an inspection is there at once or not at all.
      if (!ins && app.inspections->LastError().empty() && !app.inspections->FromFeatureLog())
        app.awaiting_background = true;
    }
    // The picture is still another frame's (a seek not decoded yet, with no
    // scrub-proxy frame; or a keyframe's preview): this frame's keypoints and
    // matches would sit on the wrong image, so none are drawn until it comes.
    // Not while playing: a picture a frame behind the playhead would blink them
    // (playback falls back to the proxy when it stays behind).
    // No picture yet of this video (another video's is still in the texture).
    const bool picture = !texture_.empty() && shown_ != Shown::kNothing;
    const bool picture_lags = picture && !v.playing && (shown_frame_ != v.frame || shown_ == Shown::kKeyframe);
    geo.video_picture_frame = !picture ? -1 : shown_ == Shown::kKeyframe ? shown_keyframe_ : shown_frame_;
    // No inspection yet for this frame: draw none rather than another frame's
    // keypoints (a frame VO skipped by its stride gets the measured one before
    // it from the feature log, and the info box says so).
    BuildGeometry(s, v, picture_lags ? nullptr : ins);
    geo.overlay_points = geometry_.points.size();
    geo.overlay_lines = geometry_.lines.size() / 2;

    if (!canvas_) canvas_ = std::make_unique<VideoCanvas>();
    geo.video_on_gpu = canvas_->available();
    // The canvas draws the frame with its overlays straight into the UI's
    // framebuffer, from a draw callback at this point of the window's drawing
    // (under the text and horizon drawn next).
    // The canvas draws the texture under the overlays: not another video's.
    if (canvas_->available() && (picture || texture_.empty())) {
      const float dim = (v.show_matches || v.show_outliers) && !geometry_.lines.empty() ? 0.8f : 1.0f;
      QueueCanvasDraw(dl, {static_cast<int>(w), static_cast<int>(h), frame_version_, dim}, p0);
      ImGui::Dummy(ImVec2(w, h));
    } else if (picture) {
      ImGui::Image(texture_.imgui_id(), ImVec2(w, h));
    } else {
      ImGui::Dummy(ImVec2(w, h));
    }
    if (!picture) {
      dl->AddText(ImVec2(p0.x + 12, p0.y + h / 2), IM_COL32(200, 200, 200, 255),
                  app.video_missing ? "video not found (see the prompt)"
                  : !app.frames && VideoMissing(s) ? "no video: labels and plots only (File > Locate video...)"
                  : !app.frames                    ? "the video could not be opened (see the status bar)"
                                    : "decoding...");
    }
    // Overlays are in VO-resolution pixel coordinates scaled to the view.
    const double sx = w / std::max(1, s.camera.width), sy = h / std::max(1, s.camera.height);
    auto to_screen = [&](double x, double y) { return ImVec2(p0.x + float(x * sx), p0.y + float(y * sy)); };
    dl->PushClipRect(p0, ImVec2(p0.x + w, p0.y + h), true);
    if (!canvas_->available()) DrawGeometryFallback(dl, to_screen);
    if (v.show_horizon) DrawHorizon(dl, s, to_screen);
    if (v.show_vo_status) DrawInfo(app, dl, p0, h, ins);
    geo.video_from_proxy = picture && shown_ != Shown::kExact;
    geo.video_keyframe_preview = picture && shown_ == Shown::kKeyframe ? shown_keyframe_ : -1;
    geo.video_note.clear();
    if (geo.video_from_proxy || picture_lags) {  // say why the picture is soft, or not this frame yet
      char note[96] = "scrub proxy";
      if (shown_ == Shown::kKeyframe)
        std::snprintf(note, sizeof note, "keyframe %lld (decoding this frame)", static_cast<long long>(shown_keyframe_));
      else if (picture_lags)
        // Past the end of the file (truncated, or not the file processed) the
        // frame never comes: said so, rather than "decoding" for good.
        std::snprintf(note, sizeof note,
                      app.frames && app.frames->PastEnd(v.frame)    ? "frame %lld (frame %lld is not in the video file)"
                      : app.frames && !app.frames->LastError().empty() ? "frame %lld (frame %lld could not be decoded)"
                                                                       : "frame %lld (decoding frame %lld)",
                      static_cast<long long>(shown_frame_), static_cast<long long>(v.frame));
      geo.video_note = note;
      const ImVec2 size = ImGui::CalcTextSize(note);
      dl->AddText(ImVec2(p0.x + w - size.x - 8, p0.y + h - size.y - 6), IM_COL32(230, 230, 230, 200), note);
    }
    dl->PopClipRect();
  }

 private:
  // Puts the current frame into the texture: the exact frame, or the scrub
  // proxy's until the exact one is decoded, or while the proxy is still being
  // made, the picture of the keyframe at or before it.
  void ShowCurrentFrame(AppState& app) {
    const ViewState& v = app.view;
    if (app.video_serial != shown_video_) {  // another video: nothing shown is of it
      shown_video_ = app.video_serial;
      shown_frame_ = -1;
      shown_ = Shown::kNothing;
    }
    if (!v.playing) late_frames_ = 0;
    if (!app.frames) return;
    // Playback reads the scrub proxy alone when it is fast (two cores do not
    // decode 1080p at 2-4x), when asked to (View menu), or when the exact
    // frames have come late for half a second (a loaded machine): the exact
    // cache chasing the playhead would freeze the picture and starve the UI.
    // Pausing asks for exact frames again.
    const bool fast = v.playing && (v.speed > app.proxy_playback_above_speed || v.play_from_proxy);
    const bool behind = v.playing && late_frames_ >= kLateFramesBeforeProxy;
    const bool skim = (fast || behind) && app.proxy_frames && !app.wait_for_frames;
    app.frames->SetPlaying(v.playing);
    if (app.proxy_frames) app.proxy_frames->SetPlaying(v.playing);
    std::shared_ptr<const cv::Mat> image;
    if (!skim) image = app.wait_for_frames ? app.frames->Wait(v.frame, 30.0) : app.frames->Get(v.frame);
    const bool exact = image != nullptr;
    if (v.playing && !skim) late_frames_ = exact ? 0 : late_frames_ + 1;
    // Not decoded yet (a seek): the scrub proxy's frame until it is.
    Shown source = exact ? Shown::kExact : Shown::kProxy;
    if (!image && app.proxy_frames) image = app.proxy_frames->Get(v.frame);
    // Paused only: while playing, a picture up to a keyframe interval back would jump backwards.
    if (!image && !v.playing && (image = NearerKeyframePicture(app, v.frame))) source = Shown::kKeyframe;
    if (image && (shown_frame_ != v.frame || source > shown_)) {
      texture_.Upload(*image);
      shown_frame_ = v.frame;
      shown_ = source;
      ++frame_version_;
    }
    if (!exact && app.frames->LastError().empty()) app.awaiting_background = true;
  }

  // While the scrub proxy is being made: the picture of the keyframe at or
  // before `frame`, when that keyframe is nearer to `frame` than the picture
  // on screen (a seek far away), else null: stepping back a frame holds the
  // picture rather than flash the keyframe up to a second back.
  std::shared_ptr<const cv::Mat> NearerKeyframePicture(const AppState& app, int64_t frame) {
    if (!app.keyframe_previews) return nullptr;
    const std::optional<int64_t> key = app.keyframe_previews->KeyframeAtOrBefore(frame);
    if (!key) return nullptr;
    if (shown_ != Shown::kNothing) {
      const int64_t on_screen = shown_ == Shown::kKeyframe ? shown_keyframe_ : shown_frame_;
      if (std::llabs(frame - *key) >= std::llabs(frame - on_screen)) return nullptr;
    }
    std::optional<video::KeyframePreview> preview = app.keyframe_previews->AtOrBefore(frame);
    if (!preview) return nullptr;
    shown_keyframe_ = preview->frame_index;
    return std::make_shared<const cv::Mat>(std::move(preview->image));
  }

  void BuildGeometry(const dataset::Session& s, const ViewState& v, const std::shared_ptr<const Inspection>& ins) {
    const bool kp = v.show_keypoints, m = v.show_matches, out = v.show_outliers;
    const bool same_size = geometry_.point_size_px == Px(5);  // the UI size (theme.h) did not change
    if (geometry_built_ && ins == geometry_ins_ && kp == kp_ && m == m_ && out == out_ && same_size) return;
    geometry_built_ = true;
    geometry_ins_ = ins;
    kp_ = kp;
    m_ = m;
    out_ = out;
    geometry_.points.clear();
    geometry_.lines.clear();
    geometry_.image_width_px = static_cast<float>(std::max(1, s.camera.width));
    geometry_.image_height_px = static_cast<float>(std::max(1, s.camera.height));
    geometry_.point_size_px = Px(5);
    geometry_.line_width_px = Px(1);
    ++geometry_.version;
    if (!ins) return;
    const auto& pair = ins->pair;
    if (m || out) {  // each layer on its own: the outliers alone too
      geometry_.lines.reserve(2 * pair.matches.size());
      for (size_t i = 0; i < pair.matches.size(); ++i) {
        const bool inlier = i < pair.inlier.size() && pair.inlier[i];
        if (inlier ? !m : !out) continue;
        const auto& match = pair.matches[i];
        const cv::Point2f a = pair.features1.keypoints_px[match.index1], b = pair.features0.keypoints_px[match.index0];
        const uint32_t c = inlier ? theme::kInlier : theme::kOutlier;
        geometry_.lines.push_back({a.x, a.y, c});
        geometry_.lines.push_back({b.x, b.y, c});
      }
    }
    if (kp) {
      geometry_.points.reserve(pair.features1.keypoints_px.size());
      for (const auto& k : pair.features1.keypoints_px) geometry_.points.push_back({k.x, k.y, theme::kKeypoint});
    }
  }

  // Without GL 3.3: the same geometry through ImDrawList (slower for thousands of items).
  template <typename ToScreen>
  void DrawGeometryFallback(ImDrawList* dl, ToScreen to_screen) const {
    for (size_t i = 0; i + 1 < geometry_.lines.size(); i += 2) {
      const auto& a = geometry_.lines[i];
      const auto& b = geometry_.lines[i + 1];
      dl->AddLine(to_screen(a.x_px, a.y_px), to_screen(b.x_px, b.y_px), a.rgba, 1.0f);
    }
    for (const auto& p : geometry_.points) dl->AddCircleFilled(to_screen(p.x_px, p.y_px), 2.5f, p.rgba, 8);
  }

  static void DrawInfo(const AppState& app, ImDrawList* dl, ImVec2 p0, float h, const std::shared_ptr<const Inspection>& ins) {
    const dataset::Session& s = app.doc->session;
    const auto pos = app.Position(app.view.frame);
    if (pos >= static_cast<int64_t>(s.frames.size())) return;
    const auto& d = s.frames[pos].vo;
    std::optional<VoInfoOverlay> drawn;
    if (ins) {
      drawn = VoInfoOverlay{.frame = ins->frame, .keyframe = ins->keyframe,
                            .matches = static_cast<int>(ins->pair.inlier.size()), .from_log = ins->from_log};
      for (uint8_t in : ins->pair.inlier) drawn->inliers += in;
    }
    std::string text = VoInfoText(s, static_cast<size_t>(pos), drawn ? &*drawn : nullptr);
    // In a small picture (a 640x480 window) the box keeps to the top 40 % of
    // it, its first lines (frame, status) kept: it had covered the whole picture.
    const float line_h = ImGui::GetTextLineHeight();
    const size_t max_lines = static_cast<size_t>(std::max(1.0f, 0.4f * h / line_h));
    for (size_t at = 0, lines = 0; (at = text.find('\n', at)) != std::string::npos; ++at)
      if (++lines == max_lines) {
        text.resize(at);
        break;
      }
    const char* buf = text.c_str();
    const ImVec2 ts = ImGui::CalcTextSize(buf);
    dl->AddRectFilled(ImVec2(p0.x + Px(8), p0.y + Px(8)), ImVec2(p0.x + Px(22) + ts.x, p0.y + Px(16) + ts.y),
                      IM_COL32(0, 0, 0, 170), Px(3));
    dl->AddRectFilled(ImVec2(p0.x + Px(8), p0.y + Px(8)), ImVec2(p0.x + Px(12), p0.y + Px(16) + ts.y),
                      VoStatusColor(static_cast<int>(d.status)));
    dl->AddText(ImVec2(p0.x + Px(16), p0.y + Px(12)), IM_COL32(240, 240, 240, 255), buf);
    // Final label of this frame, bottom-left, in its colour.
    if (pos < static_cast<int64_t>(app.derived.labels.size())) {
      const auto a = app.derived.labels[pos];
      const std::string label =
          motion::ToString(a) + (app.derived.sources[pos] == dataset::LabelSource::kManual ? "  (manual)" : "");
      const ImVec2 ls = ImGui::CalcTextSize(label.c_str());
      dl->AddRectFilled(ImVec2(p0.x + Px(8), p0.y + h - ls.y - Px(18)), ImVec2(p0.x + Px(20) + ls.x, p0.y + h - Px(8)),
                        ActionColor(a.Index()), Px(3));
      dl->AddText(ImVec2(p0.x + Px(14), p0.y + h - ls.y - Px(13)), IM_COL32(0, 0, 0, 255), label.c_str());
    }
  }

  template <typename ToScreen>
  static void DrawHorizon(ImDrawList* dl, const dataset::Session& s, ToScreen to_screen) {
    // Robot frame: x forward, y left, z up (RobotFromCamera). Directions in the
    // camera: d_cam = cam_from_robot * d_robot, projected with the intrinsics.
    const Eigen::Matrix3d cam_from_robot =
        geometry::RobotFromCamera(s.mounting.pitch_down_rad, s.mounting.roll_rad).transpose();
    auto project = [&](const Eigen::Vector3d& d_robot, ImVec2& out) {
      const Eigen::Vector3d d = cam_from_robot * d_robot;
      if (d.z() <= 1e-6) return false;
      out = to_screen(s.camera.fx * d.x() / d.z() + s.camera.cx, s.camera.fy * d.y() / d.z() + s.camera.cy);
      return true;
    };
    ImVec2 a, b, f;
    const double half = 0.6;  // rad either side of forward
    if (project({std::cos(half), std::sin(half), 0}, a) && project({std::cos(half), -std::sin(half), 0}, b)) {
      const ImVec2 d(b.x - a.x, b.y - a.y);
      dl->AddLine(ImVec2(a.x - 4 * d.x, a.y - 4 * d.y), ImVec2(b.x + 4 * d.x, b.y + 4 * d.y), theme::kHorizon,
                  Px(1.5f));
    }
    if (project({1, 0, 0}, f)) {
      dl->AddCircle(f, Px(9), theme::kHorizon, 16, Px(2));
      dl->AddLine(ImVec2(f.x - Px(14), f.y), ImVec2(f.x + Px(14), f.y), theme::kHorizon, Px(1.5f));
      dl->AddLine(ImVec2(f.x, f.y - Px(14)), ImVec2(f.x, f.y + Px(14)), theme::kHorizon, Px(1.5f));
    }
  }

  // What the draw callback needs when ImGui renders, after Draw returned.
  struct CanvasDraw {
    CanvasRequest request;
    ImVec2 top_left;
    uint64_t geometry_version = ~0ull;  // none yet: the first picture is always noted
  };
  // Adds the canvas's draw callback for a picture at `p0`, clipped to it. Its
  // content version (texture_registry.h) changes with the frame, the overlays
  // and the dimming, so the incremental renderer redraws it when they change.
  void QueueCanvasDraw(ImDrawList* dl, const CanvasRequest& request, ImVec2 p0) {
    const CanvasDraw next{request, p0, geometry_.version};
    if (next.request.frame_version != queued_.request.frame_version || next.request.dim != queued_.request.dim ||
        next.geometry_version != queued_.geometry_version)
      NoteTextureContentChanged(reinterpret_cast<uintptr_t>(this), /*opaque=*/true);
    queued_ = next;
    dl->PushClipRect(p0, ImVec2(p0.x + request.width_px, p0.y + request.height_px), true);
    dl->AddCallback(&VideoPanel::DrawCanvasCallback, this);
    dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
    dl->PopClipRect();
  }
  // Runs inside ImGui's renderer; `cmd->ClipRect` is the part to draw (the
  // incremental renderer narrows it to what changed), scissored exactly as
  // ImGui's OpenGL3 backend scissors its own commands.
  static void DrawCanvasCallback(const ImDrawList*, const ImDrawCmd* cmd) {
    auto* self = static_cast<VideoPanel*>(cmd->UserCallbackData);
    const ImDrawData* draw = ImGui::GetDrawData();
    const PixelRect scissor = BackendScissor(cmd->ClipRect, *draw);
    if (scissor.empty()) return;
    const ImVec2 off = draw->DisplayPos, scale = draw->FramebufferScale;
    const int fb_h = static_cast<int>(draw->DisplaySize.y * scale.y);
    CanvasPlacement at;
    at.x_px = static_cast<int>((self->queued_.top_left.x - off.x) * scale.x);
    at.y_px = static_cast<int>((self->queued_.top_left.y - off.y) * scale.y);
    at.framebuffer_height_px = fb_h;
    at.scissor_gl[0] = scissor.x0;
    at.scissor_gl[1] = fb_h - scissor.y1;
    at.scissor_gl[2] = scissor.x1 - scissor.x0;
    at.scissor_gl[3] = scissor.y1 - scissor.y0;
    CanvasRequest request = self->queued_.request;
    request.width_px = static_cast<int>(request.width_px * scale.x);
    request.height_px = static_cast<int>(request.height_px * scale.y);
    self->canvas_->Draw(request, &self->texture_, self->geometry_, at);
  }

  CanvasDraw queued_;
  Texture texture_;
  int64_t shown_frame_ = -1;
  // What the texture holds for shown_frame_, worst to best.
  enum class Shown { kNothing, kKeyframe, kProxy, kExact };
  Shown shown_ = Shown::kNothing;
  int64_t shown_keyframe_ = -1;  // Shown::kKeyframe: the keyframe whose picture it is
  // Consecutive playing UI frames whose exact frame was not decoded in time.
  static constexpr int kLateFramesBeforeProxy = 30;
  int late_frames_ = 0;
  uint64_t shown_video_ = 0;  // AppState::video_serial of the video the texture shows
  uint64_t frame_version_ = 0;
  std::unique_ptr<VideoCanvas> canvas_;
  OverlayGeometry geometry_;
  std::shared_ptr<const Inspection> geometry_ins_;  // what geometry_ was built from
  bool geometry_built_ = false;
  bool kp_ = false, m_ = false, out_ = false;
};

}  // namespace

void SetAllOverlays(ViewState& view, bool on) {
  for (const Layer& layer : kLayers) view.*layer.on = on;
}

void ToggleAllOverlays(ViewState& view) {
  const bool any_on = std::any_of(std::begin(kLayers), std::end(kLayers), [&](const Layer& l) { return view.*l.on; });
  if (any_on) {  // remembered, so that O brings back the layers chosen, not every one
    for (size_t i = 0; i < std::size(kLayers); ++i) view.overlays_before_off[i] = view.*kLayers[i].on;
    SetAllOverlays(view, false);
    return;
  }
  const bool remembered = std::any_of(view.overlays_before_off.begin(), view.overlays_before_off.end(),
                                      [](bool on) { return on; });
  for (size_t i = 0; i < std::size(kLayers); ++i) view.*kLayers[i].on = !remembered || view.overlays_before_off[i];
}

std::unique_ptr<Panel> MakeVideoPanel() { return std::make_unique<VideoPanel>(); }

}  // namespace egonav::ui
