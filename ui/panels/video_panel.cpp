// Video view: the current frame as a GL texture with toggleable overlays
// (keypoints, matches to the keyframe with inliers/outliers, VO numbers and
// status, the robot frame's forward direction and horizon).
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "core/geometry/rotation.h"
#include "ui/app/app_state.h"
#include "ui/gfx/palette.h"
#include "ui/gfx/texture.h"
#include "ui/panels/panel.h"

namespace egonav::ui {
namespace {

class VideoPanel : public Panel {
 public:
  const char* Title() const override { return "Video"; }
  PanelSlot Slot() const override { return PanelSlot::kVideo; }

  void Draw(AppState& app) override {
    ViewState& v = app.view;
    ImGui::Checkbox("keypoints", &v.show_keypoints);
    ImGui::SameLine();
    ImGui::Checkbox("matches", &v.show_matches);
    ImGui::SameLine();
    ImGui::Checkbox("outliers", &v.show_outliers);
    ImGui::SameLine();
    ImGui::Checkbox("VO status", &v.show_vo_status);
    ImGui::SameLine();
    ImGui::Checkbox("horizon", &v.show_horizon);
    if (!app.doc) {
      ImGui::TextDisabled("No session open. File > Open, or drop a session JSON or a video here.");
      return;
    }
    const dataset::Session& s = app.doc->session;
    if (app.frames) {
      auto image = app.wait_for_frames ? app.frames->Wait(v.frame, 30.0) : app.frames->Get(v.frame);
      if (image && shown_frame_ != v.frame) {
        texture_.Upload(*image);
        shown_frame_ = v.frame;
      }
    }
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const double aspect = texture_.empty() ? (s.source.height > 0 ? double(s.source.width) / s.source.height : 16.0 / 9)
                                           : double(texture_.width()) / texture_.height();
    float w = avail.x, h = static_cast<float>(avail.x / aspect);
    if (h > avail.y) {
      h = avail.y;
      w = static_cast<float>(avail.y * aspect);
    }
    if (w < 8 || h < 8) return;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    if (!texture_.empty()) {
      ImGui::Image(texture_.imgui_id(), ImVec2(w, h));
    } else {
      ImGui::Dummy(ImVec2(w, h));
      dl->AddRectFilled(p0, ImVec2(p0.x + w, p0.y + h), IM_COL32(10, 10, 12, 255));
      dl->AddText(ImVec2(p0.x + 10, p0.y + 10), IM_COL32(200, 200, 200, 255),
                  app.video_missing ? "video not found (see the prompt)" : "decoding...");
    }
    // Overlays are drawn in VO-resolution pixel coordinates scaled to the view.
    const double sx = w / std::max(1, s.camera.width), sy = h / std::max(1, s.camera.height);
    auto to_screen = [&](double x, double y) { return ImVec2(p0.x + float(x * sx), p0.y + float(y * sy)); };
    dl->PushClipRect(p0, ImVec2(p0.x + w, p0.y + h), true);
    const bool want_inspection = v.show_keypoints || v.show_matches;
    std::shared_ptr<const Inspection> ins;
    if (want_inspection && app.inspections)
      ins = app.wait_for_frames ? app.inspections->Wait(v.frame, 60.0) : app.inspections->Get(v.frame);
    if (ins) {
      const auto& pair = ins->pair;
      if (v.show_matches) {
        for (size_t i = 0; i < pair.matches.size(); ++i) {
          const bool inlier = i < pair.inlier.size() && pair.inlier[i];
          if (!inlier && !v.show_outliers) continue;
          const auto& m = pair.matches[i];
          const cv::Point2f a = pair.features1.keypoints_px[m.index1], b = pair.features0.keypoints_px[m.index0];
          dl->AddLine(to_screen(a.x, a.y), to_screen(b.x, b.y),
                      inlier ? IM_COL32(60, 230, 90, 220) : IM_COL32(240, 60, 60, 200), 1.0f);
        }
      }
      if (v.show_keypoints)
        for (const auto& k : pair.features1.keypoints_px)
          dl->AddCircle(to_screen(k.x, k.y), 2.5f, IM_COL32(255, 220, 40, 220), 8);
    }
    if (v.show_horizon) DrawHorizon(dl, s, to_screen);
    if (v.show_vo_status) {
      const auto pos = app.Position(v.frame);
      if (pos < static_cast<int64_t>(s.frames.size())) {
        const auto& d = s.frames[pos].vo;
        char buf[200];
        int inliers = d.inliers;
        if (ins) {
          inliers = 0;
          for (uint8_t in : ins->pair.inlier) inliers += in;
        }
        std::snprintf(buf, sizeof(buf), "frame %lld  t %.2f s\n%s  kf %lld\nmatches %d  inliers %d (%.0f%%)\nparallax %.1f px",
                      static_cast<long long>(v.frame), s.frames[pos].t_s, vo::ToString(d.status),
                      static_cast<long long>(d.keyframe), d.matches, inliers, 100 * d.inlier_ratio, d.parallax_px);
        const ImVec2 ts = ImGui::CalcTextSize(buf);
        dl->AddRectFilled(ImVec2(p0.x + 6, p0.y + 6), ImVec2(p0.x + 14 + ts.x, p0.y + 12 + ts.y), IM_COL32(0, 0, 0, 160));
        dl->AddRectFilled(ImVec2(p0.x + 6, p0.y + 6), ImVec2(p0.x + 10, p0.y + 12 + ts.y),
                          VoStatusColor(static_cast<int>(d.status)));
        dl->AddText(ImVec2(p0.x + 12, p0.y + 9), IM_COL32(240, 240, 240, 255), buf);
        // Final label of this frame, bottom-left, in its colour.
        if (pos < static_cast<int64_t>(app.derived.labels.size())) {
          const auto a = app.derived.labels[pos];
          const std::string label = motion::ToString(a) +
                                    (app.derived.sources[pos] == dataset::LabelSource::kManual ? " (manual)" : "");
          dl->AddRectFilled(ImVec2(p0.x + 6, p0.y + h - 28), ImVec2(p0.x + 16 + ImGui::CalcTextSize(label.c_str()).x, p0.y + h - 6),
                            ActionColor(a.Index()));
          dl->AddText(ImVec2(p0.x + 11, p0.y + h - 25), IM_COL32(0, 0, 0, 255), label.c_str());
        }
      }
    }
    dl->PopClipRect();
  }

 private:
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
      dl->AddLine(ImVec2(a.x - 4 * d.x, a.y - 4 * d.y), ImVec2(b.x + 4 * d.x, b.y + 4 * d.y), IM_COL32(80, 200, 255, 200), 1.5f);
    }
    if (project({1, 0, 0}, f)) {
      dl->AddCircle(f, 9, IM_COL32(80, 200, 255, 230), 16, 2.0f);
      dl->AddLine(ImVec2(f.x - 14, f.y), ImVec2(f.x + 14, f.y), IM_COL32(80, 200, 255, 230), 1.5f);
      dl->AddLine(ImVec2(f.x, f.y - 14), ImVec2(f.x, f.y + 14), IM_COL32(80, 200, 255, 230), 1.5f);
    }
  }

  Texture texture_;
  int64_t shown_frame_ = -1;
};

}  // namespace

std::unique_ptr<Panel> MakeVideoPanel() { return std::make_unique<VideoPanel>(); }

}  // namespace egonav::ui
