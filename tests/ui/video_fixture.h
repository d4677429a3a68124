// A small real video written with OpenCV (MJPG in AVI): frame k is a flat
// colour whose blue channel encodes k, so tests can tell frames apart.
#pragma once

#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/video/frame_source.h"
#include "tests/ui/session_fixture.h"
#include "ui/app/app_state.h"

namespace egonav::ui::testing {

inline cv::Scalar FrameColour(int k) { return cv::Scalar(4 * (k % 60), 40, 200); }  // BGR

inline void WriteTestVideo(const std::filesystem::path& path, int frames, int w = 320, int h = 180, double fps = 60) {
  cv::VideoWriter out(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(w, h));
  for (int k = 0; k < frames; ++k) {
    cv::Mat img(h, w, CV_8UC3, FrameColour(k));
    // Texture so feature detectors find corners.
    for (int i = 0; i < 40; ++i)
      cv::rectangle(img, cv::Rect((i * 37 + k) % (w - 12), 24 + (i * 53) % (h - 36), 10, 10), cv::Scalar(255, 255, 255), -1);
    out.write(img);
  }
}

// A synthetic session of a test video of `frames` frames at `video`: a left
// turn over its second quarter, and stopping for its last sixth.
inline SyntheticSpec TestVideoSpec(const std::filesystem::path& video, int frames) {
  SyntheticSpec spec;
  spec.frames = frames;
  spec.turn_begin = frames / 4, spec.turn_end = frames / 2, spec.stop_begin = frames * 5 / 6;
  spec.video_path = video.string();
  return spec;
}

// The synthetic session of TestVideoSpec(video, frames) over a test video
// already written there, with what processing records of the file: its
// fingerprint, size, nominal rate and frame count (so that
// pipeline::OtherVideoThanProcessed and RecordingDifferences can tell).
inline dataset::Session MakeSessionOfVideo(const std::filesystem::path& video, int frames) {
  dataset::Session session = MakeSession(TestVideoSpec(video, frames));
  session.source.fingerprint = video::FileFingerprint(video);
  const video::VideoInfo info = video::OpenFrameSource(video)->Info();
  session.source.width = info.source_width;
  session.source.height = info.source_height;
  session.source.fps = info.nominal_fps;
  session.source.frame_count = frames;
  return session;
}

// `dir`/walk.avi (60 frames) and its session saved as `dir`/s.json, its
// episode with an instruction, so that it exports; returns the session file.
inline std::filesystem::path SaveExportableVideoSession(const std::filesystem::path& dir) {
  WriteTestVideo(dir / "walk.avi", 60);
  dataset::Session session = MakeSessionOfVideo(dir / "walk.avi", 60);
  session.episodes[0].instruction = "Go to the door.";
  dataset::SaveSession(session, dir / "s.json");
  return dir / "s.json";
}

// Mean blue of the untextured top-left corner -> frame index (mod 60).
inline int DecodeFrameIndex(const cv::Mat& img) {
  cv::Scalar m = cv::mean(img(cv::Rect(0, 0, 16, 16)));
  return static_cast<int>(std::lround(m[0] / 4));
}

// The synthetic session (no video file), its missing video waved away: no
// modal over the layout.
inline void OpenTestSessionWithoutVideo(AppState& state) {
  Document doc;
  doc.session = MakeSession();
  state.SetDocument(std::move(doc));
  state.video_missing = false;
}

// Writes a `spec.frames`-frame test video into `dir` and opens the synthetic
// session of `spec` over it in `state`, frames and inspections waited for
// (the same pixels every run).
inline void OpenVideoSession(AppState& state, const std::filesystem::path& dir, SyntheticSpec spec) {
  const auto video = dir / "walk.avi";
  WriteTestVideo(video, static_cast<int>(spec.frames));
  spec.video_path = video.string();
  state.wait_for_frames = true;
  Document doc;
  doc.session = MakeSession(spec);
  state.SetDocument(std::move(doc));
}

}  // namespace egonav::ui::testing
