// egonav_bench_vo: how fast decode + monocular VO run on a video, and how
// accurate the two-view geometry is on image pairs with ground truth.
//
//   egonav_bench_vo walk_1080p60.mp4 --features orb          # speed
//   egonav_bench_vo --relpose ../shared/data/tum_fr3_office --features sift --method magsac
//
// Real-time factor = processing fps / video fps: >= 1 is faster than real time.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include <sys/resource.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "core/features/features.h"
#include "core/geometry/camera.h"
#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/prefetch_source.h"
#include "core/vo/relpose_eval.h"
#include "core/vo/visual_odometry.h"

namespace {

using namespace egonav;

// Peak resident memory (VmHWM) in MiB, from /proc/self/status.
double PeakRssMib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      status >> kib;
      return kib / 1024;
    }
    std::getline(status, key);
  }
  return 0;
}

// CPU seconds of the whole process (all threads) and of the calling thread.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one;
}

struct Args {
  std::string video, relpose_dir, features = "orb", method = "ransac";
  int width = 640, max_keypoints = 0, max_frames = 0, queue = 4, cv_threads = -1, frame_stride = 1;
  float ratio = 0.8f;
  double threshold_px = 1.0, confidence = 0.99999;
  bool mutual = true, orb_spread = true, refine = true, track_refine = true;
};

features::ExtractorOptions Extractor(const Args& a, int default_keypoints) {
  features::ExtractorOptions eo;
  eo.type = a.features;
  eo.max_keypoints = a.max_keypoints != 0 ? a.max_keypoints : default_keypoints;
  eo.orb_spread = a.orb_spread;
  return eo;
}

features::MatcherOptions Matcher(const Args& a) {
  features::MatcherOptions mo;
  mo.ratio = a.ratio;
  mo.mutual = a.mutual;
  return mo;
}

int RunVideo(const Args& a) {
  using Clock = std::chrono::steady_clock;
  auto extractor = features::CreateClassicalExtractor(Extractor(a, a.features == "orb" ? 1000 : 800));
  auto matcher = features::CreateClassicalMatcher(Matcher(a));
  video::VideoReadOptions ro{.resize_width_px = a.width, .grayscale = true};
  auto source = video::PrefetchingSource::Wrap(video::OpenFrameSource(a.video, ro), a.queue);
  const video::VideoInfo& info = source->Info();
  auto camera = geometry::CameraFromHorizontalFov(info.width, info.height, geometry::kPhoneMainCameraHfovDeg);
  vo::VoOptions vo_options;
  vo_options.process_width_px = a.width;
  vo_options.ransac_method = a.method;
  vo_options.frame_stride = a.frame_stride;
  vo_options.track_refine = a.track_refine;
  vo::VisualOdometry odometry(vo_options, camera, *extractor, *matcher);

  auto start = Clock::now();
  double cpu0 = ProcessCpuSeconds(), thread_cpu0 = ThreadCpuSeconds();
  double wait_s = 0, first_t = -1, last_t = 0;
  int64_t frames = 0;
  for (;;) {
    auto w = Clock::now();
    auto frame = source->Next();
    wait_s += std::chrono::duration<double>(Clock::now() - w).count();
    if (!frame) break;
    if (first_t < 0) first_t = frame->t_s;
    last_t = frame->t_s;
    odometry.AddFrame(frame->index, frame->t_s, frame->image);
    if (++frames == a.max_frames) break;
  }
  auto results = odometry.Finish();
  double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  double cpu_s = ProcessCpuSeconds() - cpu0, vo_thread_cpu_s = ThreadCpuSeconds() - thread_cpu0;
  const auto& t = odometry.GetTimings();
  double video_fps = info.nominal_fps > 0 ? info.nominal_fps : (frames - 1) / std::max(1e-9, last_t - first_t);
  double fps = frames / wall_s;
  std::map<std::string, int> status;
  for (const auto& r : results) ++status[vo::ToString(r.diagnostics.status)];

  std::printf("video        %s  %dx%d -> %dx%d  %.2f fps  codec %s  rotation %d\n", a.video.c_str(),
              info.source_width, info.source_height, info.width, info.height, info.nominal_fps, info.codec.c_str(),
              info.rotation_deg);
  std::printf("features     %s, max %d keypoints, ratio %.2f, %s, OpenCV threads %d\n", a.features.c_str(),
              Extractor(a, a.features == "orb" ? 1000 : 800).max_keypoints, a.ratio, a.method.c_str(),
              cv::getNumThreads());
  std::printf("frames       %lld in %.2f s: %.1f frames/s\n", static_cast<long long>(frames), wall_s, fps);
  std::printf("real time    %.2fx (processing fps / video fps; >= 1 is faster than real time)\n", fps / video_fps);
  std::printf("time split   decode %.2f s (own thread, overlapped) | VO thread: extract %.2f s, match %.2f s, "
              "geometry %.2f s, waiting for decode %.2f s\n",
              source->DecodeBusySeconds(), t.extract_s, t.match_s, t.geometry_s, wait_s);
  std::printf("per frame    decode %.2f ms, extract %.2f ms, match %.2f ms, geometry %.2f ms\n",
              1e3 * source->DecodeBusySeconds() / frames, 1e3 * t.extract_s / frames, 1e3 * t.match_s / frames,
              1e3 * t.geometry_s / frames);
  // Wall time depends on what else runs on the machine; CPU time much less.
  // On `cores` otherwise idle cores the pipeline can run no faster than the
  // VO thread alone, nor than all its CPU work spread over the cores.
  const int cores = 2;
  double projected_fps = std::min(frames / vo_thread_cpu_s, cores * frames / cpu_s);
  std::printf("cpu time     %.2f ms/frame all threads, %.2f ms/frame VO thread; load average now %s\n",
              1e3 * cpu_s / frames, 1e3 * vo_thread_cpu_s / frames, LoadAverage().c_str());
  std::printf("projected    %.1f frames/s = %.2fx real time on %d idle cores (from CPU time)\n", projected_fps,
              projected_fps / video_fps, cores);
  std::printf("vo status   ");
  for (const auto& [name, n] : status) std::printf(" %s %d", name.c_str(), n);
  std::printf("\npeak memory  %.1f MiB (VmHWM)\n", PeakRssMib());
  if (!source->EndWarning().empty()) std::printf("warning      %s\n", source->EndWarning().c_str());
  return 0;
}

int RunRelPose(const Args& a) {
  auto extractor = features::CreateClassicalExtractor(Extractor(a, a.features == "orb" ? 4000 : -1));
  auto matcher = features::CreateClassicalMatcher(Matcher(a));
  auto pairs = vo::ReadRelPosePairs(std::filesystem::path(a.relpose_dir) / "pairs_with_gt.txt");
  vo::RelPoseOptions o;
  o.method = a.method;
  o.threshold_px = a.threshold_px;
  o.confidence = a.confidence;
  o.refine = a.refine;
  vo::RelPoseReport r = vo::EvaluateRelativePose(pairs, a.relpose_dir, *extractor, *matcher, o);
  std::printf("%s max_kp %d ratio %.2f mutual %d %s thr %.2f px conf %g refine %d: AUC@5/10/20 %.1f / %.1f / %.1f  "
              "median R %.2f deg t %.2f deg  sign flips %d  failures %d\n",
              a.features.c_str(), Extractor(a, a.features == "orb" ? 4000 : -1).max_keypoints, a.ratio, a.mutual,
              a.method.c_str(), a.threshold_px, a.confidence, a.refine, r.auc5, r.auc10, r.auc20, r.median_rot_err_deg,
              r.median_t_err_deg, r.sign_flips, r.failures);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  CLI::App app("egonav_bench_vo: decode + VO speed on a video, or relative-pose AUC with --relpose");
  app.add_option("video", a.video, "video file or image folder");
  app.add_option("--relpose", a.relpose_dir, "folder with pairs_with_gt.txt (e.g. ../shared/data/tum_fr3_office)");
  app.add_option("--features", a.features, "orb | sift")->check(CLI::IsMember({"orb", "sift"}));
  app.add_option("--width", a.width, "VO process width in pixels (0 = native)");
  app.add_option("--max-keypoints", a.max_keypoints, "keypoints per frame (0 = default: video orb 1000, sift 800; "
                                                     "relpose orb 4000, sift all)");
  app.add_option("--frame-stride", a.frame_stride, "VO measures every Nth frame (VoOptions::frame_stride)");
  app.add_option("--frames", a.max_frames, "stop after this many frames (0 = all)");
  app.add_option("--queue", a.queue, "frames decoded ahead on the decode thread");
  app.add_option("--cv-threads", a.cv_threads, "cv::setNumThreads (-1 = OpenCV default)");
  app.add_option("--ratio", a.ratio, "Lowe ratio");
  app.add_flag("!--no-mutual", a.mutual, "disable the mutual check");
  app.add_flag("!--no-spread", a.orb_spread, "ORB without grid spreading");
  app.add_option("--method", a.method, "ransac | magsac")->check(CLI::IsMember({"ransac", "magsac"}));
  app.add_option("--threshold", a.threshold_px, "epipolar threshold, pixels (relpose)");
  app.add_option("--confidence", a.confidence, "RANSAC confidence (relpose)");
  app.add_flag("!--no-track-refine", a.track_refine, "VO fits the matches as detected (VoOptions::track_refine)");
  app.add_flag("!--no-refine", a.refine, "keep RANSAC's best-sample pose (relpose; EssentialOptions::refine)");
  CLI11_PARSE(app, argc, argv);
  if (a.cv_threads >= 0) cv::setNumThreads(a.cv_threads);
  try {
    if (!a.relpose_dir.empty()) return RunRelPose(a);
    if (a.video.empty()) {
      std::cerr << "egonav_bench_vo: give a video, or --relpose DIR\n";
      return 2;
    }
    return RunVideo(a);
  } catch (const std::exception& e) {
    std::cerr << "egonav_bench_vo: " << e.what() << "\n";
    return 1;
  }
}
