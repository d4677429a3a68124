// The video panel's overlays on a real decoded video (keypoints computed by
// the real InspectionCache) and the thumbnail strip's decoded frames.
#include <atomic>
#include <fstream>
#include <chrono>
#include <set>
#include <thread>

#include "core/pipeline/process.h"
#include "tests/test_support.h"
#include "tests/ui/panel_harness.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "tests/video/video_fixtures.h"
#include "ui/app/thumbnail_cache.h"
#include "ui/gfx/theme.h"

namespace egonav::ui {
namespace {

struct VideoFixture {
  egonav::testing::TempDir dir;
  AppState state;
  std::unique_ptr<OffscreenStudio> studio;
  explicit VideoFixture(int frames = 120) {
    testing::SyntheticSpec spec;
    spec.frames = frames;
    spec.turn_begin = 40, spec.turn_end = 60, spec.stop_begin = 100;
    testing::OpenVideoSession(state, dir.path(), spec);
    studio = std::make_unique<OffscreenStudio>(state, 1000, 700);
  }
};

TEST(VideoPanel, KeypointsAreDrawnByTheShaderAtTheirImagePositions) {
  VideoFixture f;
  auto& v = f.state.view;
  v.show_matches = v.show_horizon = v.show_vo_status = false;
  v.show_keypoints = true;
  f.state.SetFrame(30);
  cv::Mat img = f.studio->Render(2, {}, "Video");
  const UiGeometry& g = f.state.geometry;
  EXPECT_TRUE(g.video_on_gpu);
  auto ins = f.state.inspections->Wait(30, 30.0);
  ASSERT_TRUE(ins);
  const auto& kps = ins->pair.features1.keypoints_px;
  ASSERT_GT(kps.size(), 40u);
  EXPECT_EQ(g.overlay_points, kps.size());
  const auto& cam = f.state.doc->session.camera;
  const float sx = (g.video_x1 - g.video_x0) / cam.width, sy = (g.video_y1 - g.video_y0) / cam.height;
  auto at = [&](const cv::Point2f& k) { return cv::Point(int(g.video_x0 + k.x * sx), int(g.video_y0 + k.y * sy)); };
  size_t hits = 0;
  for (const auto& k : kps) hits += testing::ColourNear(img, at(k).x, at(k).y, theme::kKeypoint, 1, 10);
  EXPECT_GE(hits, kps.size() * 9 / 10) << hits << " of " << kps.size();
  // Turned off, the same pixels show the video again.
  v.show_keypoints = false;
  img = f.studio->Render(2, {}, "Video");
  hits = 0;
  for (const auto& k : kps) hits += testing::ColourNear(img, at(k).x, at(k).y, theme::kKeypoint, 0, 10);
  EXPECT_LT(hits, kps.size() / 20);
  EXPECT_EQ(f.state.geometry.overlay_points, 0u);
}

// A seek whose frame is not decoded yet, with no scrub proxy: the picture
// stays the frame before, and so do the keypoints and matches (the new
// frame's had been drawn over the old picture for seconds); a note says so.
TEST(VideoPanel, OverlaysWaitForThePictureOfTheirFrame) {
  VideoFixture f;
  auto& v = f.state.view;
  v.show_keypoints = v.show_matches = true;
  f.state.SetFrame(30);
  f.studio->Render(2, {}, "Video");
  ASSERT_TRUE(f.state.inspections->Wait(30, 30.0));
  f.studio->Render(2, {}, "Video");
  const UiGeometry& g = f.state.geometry;
  ASSERT_EQ(g.video_picture_frame, 30);
  ASSERT_GT(g.overlay_points, 40u);
  // Exact frames past 9 never come from here on (a cache over a 10-frame video).
  video::testing::MakeVideo(f.dir.path() / "short.mp4", 10, 60.0);
  f.state.frames = std::make_unique<FrameCache>(f.dir.path() / "short.mp4");
  f.state.SetFrame(50);
  ASSERT_TRUE(f.state.inspections->Wait(50, 30.0)) << "its overlays are ready";
  f.studio->Render(3, {}, "Video");
  EXPECT_EQ(g.video_picture_frame, 30) << "the picture is still frame 30's";
  EXPECT_EQ(g.overlay_points, 0u);
  EXPECT_EQ(g.overlay_lines, 0u);
  // Once the decoder has found the file ending before it, the note says so
  // (it had said "decoding frame 50" for good: a truncated file).
  EXPECT_FALSE(f.state.frames->Wait(50, 30.0));
  ASSERT_TRUE(f.state.frames->PastEnd(50));
  f.studio->Render(3, {}, "Video");
  EXPECT_EQ(g.video_note, "frame 30 (frame 50 is not in the video file)");
  // Once a picture of the frame is there, its overlays are drawn.
  f.state.SetFrame(5);
  ASSERT_TRUE(f.state.frames->Wait(5, 30.0));
  ASSERT_TRUE(f.state.inspections->Wait(5, 30.0));
  f.studio->Render(3, {}, "Video");
  EXPECT_EQ(g.video_picture_frame, 5);
  EXPECT_GT(g.overlay_points, 40u);
}

TEST(VideoPanel, MatchLinesJoinKeypointsToTheirKeyframeMatches) {
  VideoFixture f;
  auto& v = f.state.view;
  v.show_keypoints = v.show_horizon = v.show_vo_status = false;
  v.show_matches = true;
  v.show_outliers = false;
  f.state.SetFrame(30);
  cv::Mat img = f.studio->Render(2, {}, "Video");
  auto ins = f.state.inspections->Wait(30, 30.0);
  ASSERT_TRUE(ins);
  size_t inliers = 0;
  for (auto in : ins->pair.inlier) inliers += in;
  ASSERT_GT(inliers, 10u);
  const UiGeometry& g = f.state.geometry;
  EXPECT_EQ(g.overlay_lines, inliers);
  // The midpoint of every inlier line is drawn in the inlier colour (blended over the dimmed frame).
  const auto& cam = f.state.doc->session.camera;
  const float sx = (g.video_x1 - g.video_x0) / cam.width, sy = (g.video_y1 - g.video_y0) / cam.height;
  size_t hits = 0, checked = 0;
  for (size_t i = 0; i < ins->pair.matches.size(); ++i) {
    if (!ins->pair.inlier[i]) continue;
    const auto& m = ins->pair.matches[i];
    const cv::Point2f a = ins->pair.features1.keypoints_px[m.index1], b = ins->pair.features0.keypoints_px[m.index0];
    const float x = g.video_x0 + (a.x + b.x) / 2 * sx, y = g.video_y0 + (a.y + b.y) / 2 * sy;
    ++checked;
    const cv::Vec3b px = testing::Px(img, int(x), int(y));
    bool green = false;
    for (int dy = -1; dy <= 1 && !green; ++dy)
      for (int dx = -1; dx <= 1 && !green; ++dx) {
        const cv::Vec3b p = testing::Px(img, int(x) + dx, int(y) + dy);
        green = p[1] > 150 && p[1] > p[2] + 60 && p[1] > p[0] + 40;
      }
    hits += green;
    (void)px;
  }
  EXPECT_GE(hits, checked * 8 / 10) << hits << " of " << checked;
  // Each layer on its own: the outliers alone (they had needed the inlier layer on).
  ASSERT_GT(ins->pair.matches.size(), inliers) << "the frame has outliers";
  v.show_matches = false;
  v.show_outliers = true;
  f.studio->Render(2, {}, "Video");
  EXPECT_EQ(g.overlay_lines, ins->pair.matches.size() - inliers);
  v.show_keypoints = v.show_matches = v.show_outliers = false;
  f.studio->Render(2, {}, "Video");
  EXPECT_EQ(g.overlay_lines, 0u);
}

// The frame index from the thumbnail's untextured corner (video_fixture.h colours).
int CornerIndex(const cv::Mat& thumb) { return static_cast<int>(std::lround(cv::mean(thumb(cv::Rect(0, 0, 3, 3)))[0] / 4)); }

TEST(Thumbnails, CacheDecodesTheRequestedFramesAtThumbnailSize) {
  egonav::testing::TempDir dir;
  const auto video = dir / "t.avi";
  testing::WriteTestVideo(video, 90);
  ThumbnailCache cache(video, {.width_px = 64});
  cache.Request({50, 5, 20, 80, 5});
  ASSERT_TRUE(cache.WaitForRequested(20.0)) << cache.LastError();
  for (int f : {5, 20, 50, 80}) {
    auto img = cache.Get(f);
    ASSERT_TRUE(img) << f;
    ASSERT_EQ(img->cols, 64);
    ASSERT_EQ(img->rows, 36);
    EXPECT_EQ(CornerIndex(*img), f % 60) << f;
  }
  EXPECT_FALSE(cache.Get(6));
  cache.Request({3});  // backward: reopens and still delivers
  ASSERT_TRUE(cache.WaitForRequested(20.0));
  ASSERT_TRUE(cache.Get(3));
  EXPECT_EQ(CornerIndex(*cache.Get(3)), 3);
}

TEST(Thumbnails, EachNewThumbnailWakesTheUi) {
  egonav::testing::TempDir dir;
  const auto video = dir / "t.avi";
  testing::WriteTestVideo(video, 40);
  std::atomic<int> wakes{0};
  ThumbnailCache cache(video, {.width_px = 64, .on_ready = [&] { ++wakes; }});
  cache.Request({2, 12, 22});
  ASSERT_TRUE(cache.WaitForRequested(20.0)) << cache.LastError();
  for (int i = 0; i < 200 && wakes < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(wakes, 3);
}

TEST(Thumbnails, StripShowsEachSlotsFrameAlongTheTimeAxis) {
  VideoFixture f;
  cv::Mat img = f.studio->Render(3, {}, "Timeline");
  const UiGeometry& g = f.state.geometry;
  ASSERT_GT(g.thumbs_y1, g.thumbs_y0);
  const auto& axis = f.state.view.axis;
  const float w = 1000 - g.thumbs_x0 - ImGui::GetStyle().WindowPadding.x;
  // The first slot starts at frame 0; others at multiples of the step. Look for
  // each decoded frame's colour at its slot's left edge.
  int found = 0;
  for (int frame = 0; frame < 120; ++frame) {
    const float x = axis.ToPixel(frame, g.thumbs_x0, w);
    if (x > 1000 - 10) break;
    auto thumb = f.state.thumbnails->Get(frame);
    if (!thumb) continue;
    const cv::Scalar c = testing::FrameColour(frame);
    EXPECT_TRUE(testing::Near(testing::Px(img, int(x) + 2, int(g.thumbs_y0) + 4), int(c[2]), int(c[1]), int(c[0]), 24))
        << "frame " << frame << " pixel " << testing::Px(img, int(x) + 2, int(g.thumbs_y0) + 4);
    ++found;
  }
  EXPECT_GE(found, 5);
}

}  // namespace
}  // namespace egonav::ui

namespace egonav::ui {
namespace {

// Stepping forward inside a keyframe interval decodes on from the previous
// request and reuses the keyframe's features; the result must equal what a
// fresh cache (seek to the keyframe, extract both) computes.
TEST(InspectionCache, SteppingForwardGivesWhatASeekGives) {
  VideoFixture f;
  dataset::Session s = f.state.doc->session;
  for (auto& frame : s.frames)
    if (frame.index >= 20 && frame.index <= 30) frame.vo.keyframe = 20;  // one keyframe interval
  InspectionCache stepping(s), fresh(s);
  std::shared_ptr<const Inspection> last;
  for (int64_t frame = 21; frame <= 27; ++frame) {
    last = stepping.Wait(frame, 30.0);
    ASSERT_TRUE(last) << stepping.LastError();
  }
  EXPECT_EQ(stepping.Seeks(), 1);  // one seek to the keyframe, then decoding forward
  auto reference = fresh.Wait(27, 30.0);
  ASSERT_TRUE(reference) << fresh.LastError();
  EXPECT_EQ(last->keyframe, reference->keyframe);
  EXPECT_EQ(last->pair.features0.keypoints_px, reference->pair.features0.keypoints_px);
  EXPECT_EQ(last->pair.features1.keypoints_px, reference->pair.features1.keypoints_px);
  ASSERT_EQ(last->pair.matches.size(), reference->pair.matches.size());
  for (size_t i = 0; i < last->pair.matches.size(); ++i) {
    EXPECT_EQ(last->pair.matches[i].index0, reference->pair.matches[i].index0);
    EXPECT_EQ(last->pair.matches[i].index1, reference->pair.matches[i].index1);
  }
  EXPECT_EQ(last->pair.inlier, reference->pair.inlier);
  EXPECT_GT(last->pair.matches.size(), 20u);
}

// While playing, a missing frame queues the frame playback will have reached
// when the work is done, so overlays appear on later frames instead of the
// worker always finishing a frame the display has already left.
TEST(InspectionCache, PlaybackQueuesAFrameAhead) {
  VideoFixture f;
  InspectionCache cache(f.state.doc->session);
  ASSERT_TRUE(cache.Wait(10, 30.0)) << cache.LastError();  // learns the compute time
  EXPECT_FALSE(cache.Get(20, 60.0));
  std::vector<int64_t> ready;
  for (int i = 0; i < 600 && ready.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ready = cache.ReadyFrames();
  }
  ASSERT_EQ(ready.size(), 2u) << cache.LastError();
  EXPECT_GT(ready[1], 21);       // at least one frame of lead past the next one
  EXPECT_LE(ready[1], 20 + 61);  // at most the lead cap
  // Once it is there, playback reaching it gets it without queuing more work.
  EXPECT_TRUE(cache.Get(ready[1], 60.0));
}

TEST(InspectionCache, EachFinishedInspectionWakesTheUi) {
  VideoFixture f;
  std::atomic<int> wakes{0};
  InspectionCache cache(f.state.doc->session, 32, [&] { ++wakes; });
  ASSERT_TRUE(cache.Wait(10, 30.0)) << cache.LastError();
  for (int i = 0; i < 200 && wakes < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(wakes, 1);
  ASSERT_TRUE(cache.Wait(11, 30.0)) << cache.LastError();
  for (int i = 0; i < 200 && wakes < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(wakes, 2);
}

// A session processed for real (VO on the test video), with its feature log;
// made once per test binary.
const dataset::Session& ProcessedSessionWithFeatureLog() {
  static egonav::testing::TempDir dir;
  static const dataset::Session session = [] {
    const auto video = dir.path() / "walk.avi";
    testing::WriteTestVideo(video, 120);
    pipeline::ProcessOptions options;
    options.allow_no_motion = true;  // rectangles sliding over a flat colour: VO need not find a translation
    options.vo.process_width_px = 0;       // the video's own 320 px
    options.vo.ransac_confidence = 0.999;  // fewer RANSAC rounds on the ambiguous matches of repeated squares
    options.feature_log_path = dir.path() / "session.vo_features.bin";
    return pipeline::ProcessVideo(video, options);
  }();
  return session;
}

// With a feature log every frame has its overlay at once, at any playback
// speed, with no decoding, and it is what recomputing the pair gives.
TEST(InspectionCache, FeatureLogGivesEveryPlayedFrameWhatRecomputingGives) {
  const dataset::Session& session = ProcessedSessionWithFeatureLog();
  InspectionCache logged(session);
  ASSERT_TRUE(logged.FromFeatureLog()) << logged.FeatureLogNote();
  size_t with_matches = 0;
  int64_t last_measured = -1;
  for (const auto& f : session.frames) {
    SCOPED_TRACE("frame " + std::to_string(f.index));
    auto ins = logged.Get(f.index, 4 * 60.0);  // 4x playback: no time to wait
    ASSERT_TRUE(ins) << logged.LastError();
    EXPECT_TRUE(ins->from_log);
    EXPECT_EQ(ins->frame, f.vo.measured ? f.index : last_measured) << "a skipped frame shows the measured one before it";
    if (f.vo.measured) last_measured = f.index;
    EXPECT_EQ(static_cast<int>(ins->pair.features1.keypoints_px.size()), session.frames[*session.FramePosition(ins->frame)].vo.keypoints);
    with_matches += !ins->pair.matches.empty();
  }
  EXPECT_EQ(logged.Seeks(), 0) << "nothing was decoded";
  EXPECT_FALSE(logged.Get(session.frames.back().index + 5)) << "past the last measured frame by more than a stride";
  ASSERT_GT(with_matches, session.frames.size() / 2);

  dataset::Session without_log = session;
  without_log.vo_feature_log.clear();
  InspectionCache recomputing(without_log);
  EXPECT_FALSE(recomputing.FromFeatureLog());
  for (int64_t frame : {30, 31, 64, 90}) {
    SCOPED_TRACE("frame " + std::to_string(frame));
    auto a = logged.Get(frame);
    ASSERT_TRUE(a);
    auto b = recomputing.Wait(a->frame, 30.0);
    ASSERT_TRUE(b) << recomputing.LastError();
    ASSERT_EQ(a->keyframe, b->keyframe);
    ASSERT_EQ(a->pair.features1.keypoints_px.size(), b->pair.features1.keypoints_px.size());
    for (size_t i = 0; i < a->pair.features1.keypoints_px.size(); ++i)
      ASSERT_LT(cv::norm(a->pair.features1.keypoints_px[i] - b->pair.features1.keypoints_px[i]), 0.1);
    ASSERT_EQ(a->pair.matches.size(), b->pair.matches.size());
    for (size_t i = 0; i < a->pair.matches.size(); ++i) {
      EXPECT_EQ(a->pair.matches[i].index0, b->pair.matches[i].index0);
      EXPECT_EQ(a->pair.matches[i].index1, b->pair.matches[i].index1);
    }
  }
}

TEST(InspectionCache, AFeatureLogOfAnotherRunIsNotDrawn) {
  dataset::Session session = ProcessedSessionWithFeatureLog();
  session.source.frame_count += 1;  // as if the video had been processed again differently
  InspectionCache other(session);
  EXPECT_FALSE(other.FromFeatureLog());
  EXPECT_NE(other.FeatureLogNote().find("another processing run"), std::string::npos) << other.FeatureLogNote();
  EXPECT_TRUE(other.Wait(30, 30.0)) << "it recomputes instead: " << other.LastError();
  session.source.frame_count -= 1;
  session.frames[40].vo.matches += 1;  // another run with the same size: its counts differ
  InspectionCache rerun(session);
  EXPECT_FALSE(rerun.FromFeatureLog()) << rerun.FeatureLogNote();
  session.frames[40].vo.matches -= 1;
  session.vo_feature_log += ".moved-away";
  InspectionCache missing(session);
  EXPECT_FALSE(missing.FromFeatureLog());
  EXPECT_NE(missing.FeatureLogNote().find("missing"), std::string::npos) << missing.FeatureLogNote();
}

// Playing at 4x with keypoints and matches on: every UI frame draws the
// overlay of the frame it shows (from the log) and none waits for one.
TEST(VideoPanel, OverlaysFollowPlaybackOnEveryFrameWithAFeatureLog) {
  AppState state;
  Document doc;
  doc.session = ProcessedSessionWithFeatureLog();
  state.SetDocument(std::move(doc));
  OffscreenStudio studio(state, 1000, 700);
  auto& v = state.view;
  v.show_keypoints = v.show_matches = true;
  ASSERT_TRUE(state.inspections->FromFeatureLog());
  v.speed = 4.0;
  v.playing = true;
  std::set<int64_t> shown;
  for (int i = 0; i < 20; ++i) {
    studio.Step(1.0 / 60);
    SCOPED_TRACE("UI frame " + std::to_string(i) + ", video frame " + std::to_string(v.frame));
    auto ins = state.inspections->Get(v.frame);
    ASSERT_TRUE(ins);
    EXPECT_EQ(state.geometry.overlay_points, ins->pair.features1.keypoints_px.size());
    EXPECT_GT(state.geometry.overlay_points, 20u);
    shown.insert(v.frame);
  }
  EXPECT_GE(shown.size(), 15u) << "playback moved on every UI frame";
  EXPECT_GT(*shown.rbegin(), 60) << "4x: about 4 video frames a UI frame";
}

// Opens a session over a bar-coded video (tests/video/video_fixtures.h: each
// frame carries its index) twice the fixture's size, with scrub proxies on at
// half that width in `dir`/proxies. Returns the video's path.
std::filesystem::path OpenIndexedVideoWithProxies(AppState& state, const std::filesystem::path& dir, int frames) {
  namespace vt = video::testing;
  const std::filesystem::path video = dir / "indexed.mp4";
  vt::MakeVideo(video, frames, 60.0, "-vf scale=" + std::to_string(2 * vt::kWidth) + ":" +
                                         std::to_string(2 * vt::kHeight) + ":flags=neighbor");
  state.scrub_proxy_enabled = true;
  state.scrub_proxy_folder = dir / "proxies";
  state.scrub_proxy_options.width_px = vt::kWidth;
  testing::SyntheticSpec spec;
  spec.frames = frames;
  spec.video_path = video.string();
  Document doc;
  doc.session = testing::MakeSession(spec);
  state.SetDocument(std::move(doc));
  return video;
}

// The exact frames of frame 10 on never come (a cache over a 10-frame video in
// `dir`), and only the picture is drawn (no VO layers).
void WithExactFramesThatNeverCome(AppState& state, const std::filesystem::path& dir) {
  const std::filesystem::path short_video = dir / "short.mp4";
  video::testing::MakeVideo(short_video, 10, 60.0);
  state.frames = std::make_unique<FrameCache>(short_video);
  auto& v = state.view;
  v.show_keypoints = v.show_matches = v.show_outliers = v.show_horizon = v.show_vo_status = false;
}

// A seek the exact cache has not decoded yet shows the scrub proxy's frame;
// the proxy is made once per video and found in its folder afterwards.
// Frames carry their index as a bar code (tests/video/video_fixtures.h).
TEST(VideoPanel, ShowsTheScrubProxyFrameUntilTheExactFrameIsDecoded) {
  namespace vt = video::testing;
  egonav::testing::TempDir dir;
  AppState state;
  const std::filesystem::path video = OpenIndexedVideoWithProxies(state, dir.path(), 90);
  state.proxy_job.Join();
  state.PollJobs();
  ASSERT_TRUE(state.proxy_frames) << (state.log.empty() ? "" : state.log.back());
  for (int64_t k : {0, 17, 59, 61, 89}) {
    auto frame = state.proxy_frames->Wait(k, 10.0);
    ASSERT_TRUE(frame) << k;
    EXPECT_EQ(frame->cols, vt::kWidth);
    EXPECT_EQ(vt::DecodeIndex(*frame), k) << "proxy frame " << k;
  }
  WithExactFramesThatNeverCome(state, dir.path());
  auto& v = state.view;
  OffscreenStudio studio(state, 1000, 700);
  state.SetFrame(47);
  ASSERT_TRUE(state.proxy_frames->Wait(47, 10.0));
  cv::Mat img = studio.Render(3, {}, "Video");
  const UiGeometry& g = state.geometry;
  const cv::Rect picture(cv::Point(static_cast<int>(g.video_x0), static_cast<int>(g.video_y0)),
                         cv::Point(static_cast<int>(g.video_x1), static_cast<int>(g.video_y1)));
  ASSERT_GT(picture.width, 2 * vt::kWidth);
  EXPECT_EQ(vt::DecodeIndex(img(picture)), 47);
  EXPECT_TRUE(state.awaiting_background) << "the exact frame is still awaited";
  EXPECT_TRUE(g.video_from_proxy);

  // Playing at 1x while the exact frames never come: after half a second of
  // late frames the panel stops asking the exact cache and plays the proxy.
  {
    auto asked = [&] { return state.frames->Stats().hits + state.frames->Stats().misses; };
    state.SetFrame(20);  // 45 frames of playing stay inside the 90-frame session
    v.playing = true;
    for (int i = 0; i < 40; ++i) studio.Step(1.0 / 60);
    const int64_t asked_after_40 = asked();
    for (int i = 0; i < 5; ++i) studio.Step(1.0 / 60);
    EXPECT_EQ(asked(), asked_after_40) << "still asking the exact cache after 45 late frames";
    EXPECT_TRUE(state.geometry.video_from_proxy);
    v.playing = false;
    state.SetFrame(47);
  }
  const cv::Mat proxy_picture = img(picture).clone();

  // The exact frame replaces the proxy's once it is decoded.
  state.frames = std::make_unique<FrameCache>(video);
  ASSERT_TRUE(state.frames->Wait(47, 10.0));
  img = studio.Render(3, {}, "Video");
  EXPECT_EQ(vt::DecodeIndex(img(picture)), 47);
  EXPECT_FALSE(g.video_from_proxy);
  EXPECT_GT(cv::norm(img(picture), proxy_picture, cv::NORM_L1) / picture.area(), 0.5)
      << "the picture must change from the half-size proxy frame to the exact one";

  // Playing faster than proxy_playback_above_speed reads the proxy alone;
  // pausing asks for the exact frame again.
  auto asked = [&] { return state.frames->Stats().hits + state.frames->Stats().misses; };
  const int64_t asked_before = asked();
  v.speed = 4.0;
  v.playing = true;
  for (int i = 0; i < 5; ++i) studio.Step(1.0 / 60);
  v.playing = false;
  const int64_t shown = v.frame;
  EXPECT_GT(shown, 47);
  EXPECT_EQ(asked(), asked_before) << "the exact cache was asked while playing at 4x";
  ASSERT_TRUE(state.proxy_frames->Wait(shown, 10.0));
  img = studio.Render(1, {}, "Video");
  EXPECT_EQ(vt::DecodeIndex(img(picture)), shown);
  EXPECT_GT(asked(), asked_before) << "paused: the exact frame is asked for";
  // The same at 1x with "Play from the scrub proxy" (View menu).
  const int64_t asked_at_1x = asked();
  v.speed = 1.0;
  v.play_from_proxy = true;
  v.playing = true;
  for (int i = 0; i < 5; ++i) studio.Step(1.0 / 60);
  v.playing = false;
  EXPECT_EQ(asked(), asked_at_1x) << "the exact cache was asked while playing from the proxy";

  state.OpenVideo();  // reopening finds the proxy: nothing to build
  EXPECT_FALSE(state.proxy_job.running());
  EXPECT_TRUE(state.proxy_frames);
  size_t proxies = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "proxies")) ++proxies;
  EXPECT_EQ(proxies, 1u);

  // A damaged proxy is removed when it fails to open, and made again next time.
  const std::filesystem::path proxy = std::filesystem::directory_iterator(dir / "proxies")->path();
  std::ofstream(proxy, std::ios::trunc) << "damaged";
  state.OpenVideo();
  EXPECT_FALSE(state.proxy_frames);
  EXPECT_FALSE(std::filesystem::exists(proxy));
  state.OpenVideo();
  state.proxy_job.Join();
  state.PollJobs();
  EXPECT_TRUE(state.proxy_frames);
}

// While the proxy is being made, a paused seek the exact cache has not
// decoded shows the keyframe at or before it (the info says which), and the
// proxy's frame replaces it once there is one; the studio's proxy job makes
// the previews first and drops them when the proxy opens.
TEST(VideoPanel, ShowsTheKeyframeBeforeASeekUntilTheProxyOrTheFrameIsThere) {
  namespace vt = video::testing;
  egonav::testing::TempDir dir;
  AppState state;
  const std::filesystem::path video = OpenIndexedVideoWithProxies(state, dir.path(), 90);
  ASSERT_TRUE(state.keyframe_previews) << "the proxy job fills previews first";
  const std::shared_ptr<video::KeyframePreviews> made = state.keyframe_previews;
  state.proxy_job.Join();
  EXPECT_EQ(made->DecodedCount(), made->KeyframeCount());
  EXPECT_GE(made->KeyframeCount(), 9u) << "a keyframe every 10 frames or sooner";
  state.PollJobs();
  ASSERT_TRUE(state.proxy_frames);
  EXPECT_FALSE(state.keyframe_previews) << "dropped once the proxy is open";

  // The moment before the proxy existed: previews only, exact frames that never come.
  std::unique_ptr<FrameCache> proxy = std::move(state.proxy_frames);
  state.keyframe_previews = made;
  WithExactFramesThatNeverCome(state, dir.path());
  auto& v = state.view;
  OffscreenStudio studio(state, 1000, 700);
  state.SetFrame(47);
  const int64_t key = made->AtOrBefore(47)->frame_index;
  ASSERT_LE(key, 47);
  ASSERT_GT(key, 47 - 10);
  cv::Mat img = studio.Render(3, {}, "Video");
  const UiGeometry& g = state.geometry;
  const cv::Rect picture(cv::Point(static_cast<int>(g.video_x0), static_cast<int>(g.video_y0)),
                         cv::Point(static_cast<int>(g.video_x1), static_cast<int>(g.video_y1)));
  EXPECT_EQ(vt::DecodeIndex(img(picture)), key) << "the keyframe's picture";
  EXPECT_EQ(g.video_keyframe_preview, key);
  EXPECT_TRUE(g.video_from_proxy);
  EXPECT_TRUE(state.awaiting_background);

  // Playing never steps back to a keyframe: the picture holds until a frame comes.
  state.SetFrame(63);
  v.playing = true;
  studio.Step(1.0 / 60);
  v.playing = false;
  EXPECT_EQ(g.video_keyframe_preview, key) << "still the picture shown before playing";

  // The proxy's frame, once there is one, is better than the keyframe's.
  state.proxy_frames = std::move(proxy);
  state.SetFrame(47);
  ASSERT_TRUE(state.proxy_frames->Wait(47, 10.0));
  img = studio.Render(3, {}, "Video");
  EXPECT_EQ(vt::DecodeIndex(img(picture)), 47);
  EXPECT_EQ(g.video_keyframe_preview, -1);
  EXPECT_TRUE(g.video_from_proxy);

  // Without the proxy again: a step back (to a frame that is no keyframe)
  // holds the picture rather than flash its keyframe; a seek far away shows
  // the keyframe there.
  int64_t f = 48;
  while (*made->KeyframeAtOrBefore(f - 1) == f - 1) ++f;
  state.SetFrame(f);
  ASSERT_TRUE(state.proxy_frames->Wait(f, 10.0));
  studio.Render(3, {}, "Video");
  proxy = std::move(state.proxy_frames);
  state.SetFrame(f - 1);
  img = studio.Render(3, {}, "Video");
  EXPECT_EQ(vt::DecodeIndex(img(picture)), f) << "the nearer picture stays";
  EXPECT_EQ(g.video_keyframe_preview, -1);
  state.SetFrame(85);
  const int64_t far_key = *made->KeyframeAtOrBefore(85);
  EXPECT_EQ(far_key, made->AtOrBefore(85)->frame_index);
  img = studio.Render(3, {}, "Video");
  EXPECT_EQ(vt::DecodeIndex(img(picture)), far_key);
  EXPECT_EQ(g.video_keyframe_preview, far_key);
}

// Closing while a proxy is being made cancels it and leaves no partial file.
TEST(VideoPanel, ClosingWhileTheScrubProxyIsMadeLeavesNoPartialFile) {
  egonav::testing::TempDir dir;
  AppState state;
  OpenIndexedVideoWithProxies(state, dir.path(), 300);
  EXPECT_TRUE(state.proxy_job.running());
  state.CloseDocument();
  EXPECT_FALSE(state.proxy_job.running());
  if (std::filesystem::exists(dir / "proxies"))
    for (const auto& e : std::filesystem::directory_iterator(dir / "proxies"))
      EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace egonav::ui
