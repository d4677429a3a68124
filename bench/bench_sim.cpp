// Speed of the simulator: scene build, render ms/frame at the given sizes,
// and H.264 encoding of rendered frames, on this machine.
//
//   bench_sim                              # 1920x1080 and 640x360, 30 frames each
//   bench_sim --frames 60 --sizes 1280x720 --png /tmp/sim_frames
//   bench_sim --walk-s 2                   # also SimulateWalk end to end (render + encode)
#include <time.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/sim/simulate.h"
#include "core/util/error.h"

namespace {
using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a) { return std::chrono::duration<double, std::milli>(Clock::now() - a).count(); }
// Process CPU time, ms: on a loaded machine CPU time / threads estimates the
// wall time the same work takes on idle cores.
double CpuMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app("bench_sim: synthetic walk render and encode speed");
  int frames = 30;
  std::vector<std::string> sizes = {"1920x1080", "640x360"};
  uint64_t seed = 1;
  int threads = 2, ss = 1, repeat = 3;
  std::string png_dir, style = "head", preset = "veryfast";
  int crf = 20;
  double texels_per_m = 200;
  app.add_option("--frames", frames, "frames to render per size");
  app.add_option("--sizes", sizes, "WxH sizes");
  app.add_option("--seed", seed, "walk and texture seed");
  app.add_option("--threads", threads, "render threads");
  app.add_option("--repeat", repeat, "passes over the frames; the best is reported");
  app.add_option("--supersampling", ss, "rays per pixel side");
  app.add_option("--texels-per-m", texels_per_m, "texture resolution");
  app.add_option("--style", style, "head, handheld or chest");
  app.add_option("--preset", preset, "x264 preset");
  double walk_s = 0;
  app.add_option("--walk-s", walk_s, "also time SimulateWalk end to end for this many seconds at each size");
  app.add_option("--crf", crf, "x264 constant rate factor");
  app.add_option("--png", png_dir, "write every 10th frame as PNG into this folder");
  CLI11_PARSE(app, argc, argv);
  try {
    egonav::sim::SimOptions o;
    o.seed = seed;
    o.scene.texture_seed = seed;
    o.scene.texels_per_m = texels_per_m;
    o.render.threads = threads;
    o.render.supersampling = ss;
    o.walker.style = egonav::sim::CameraStyleFromString(style, "--style");
    o.duration_s = 20;
    o.video.preset = preset;
    o.video.crf = crf;
    auto t = Clock::now();
    egonav::sim::WalkPlan plan = egonav::sim::PlanWalk(o);
    std::printf("scene+walk plan: %.0f ms (%zu boxes, %zu textures)\n", Ms(t), plan.scene.boxes.size(),
                plan.scene.textures.size());
    if (!png_dir.empty()) std::filesystem::create_directories(png_dir);
    for (const std::string& size : sizes) {
      int w = 0, h = 0;
      if (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2) throw egonav::Error("bench", size, "size must be WxH");
      o.width = w;
      o.height = h;
      egonav::geometry::CameraIntrinsics cam = o.Camera();
      std::vector<cv::Mat> rendered;
      cv::Mat img;
      const int stride = std::max<int>(1, static_cast<int>(plan.frames.size()) / frames);
      // Best of `repeat` passes: other jobs on a shared machine only ever add time.
      double best_wall = 1e30, best_cpu = 1e30, worst = 0;
      for (int pass = 0; pass < repeat; ++pass) {
        const double cpu0 = CpuMs();
        double total = 0;
        for (int i = 0; i < frames; ++i) {
          const auto& f = plan.frames[(i * stride) % plan.frames.size()];
          auto t0 = Clock::now();
          egonav::sim::RenderFrame(plan.scene, cam, f.world_from_cam, img, o.render);
          double ms = Ms(t0);
          total += ms;
          worst = std::max(worst, ms);
          if (pass == 0 && rendered.size() < 30) rendered.push_back(img.clone());
          if (pass == 0 && !png_dir.empty() && i % 10 == 0)
            cv::imwrite(png_dir + "/frame_" + size + "_" + std::to_string(i) + ".png", img);
        }
        best_wall = std::min(best_wall, total / frames);
        best_cpu = std::min(best_cpu, (CpuMs() - cpu0) / frames);
      }
      std::printf("render %s: %.1f ms/frame wall (best of %d passes), %.1f ms worst frame; CPU %.1f ms/frame "
                  "(= %.1f ms/frame on %d idle cores) (%d frames, ss %d)\n",
                  size.c_str(), best_wall, repeat, worst, best_cpu, best_cpu / threads, threads, frames, ss);
      // Encoding alone: the rendered frames again, through ffmpeg/libx264.
      std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("bench_sim_" + size + ".mp4");
      auto t1 = Clock::now();
      {
        egonav::video::Mp4Writer writer(tmp, w, h, o.fps, o.video);
        for (int i = 0; i < frames; ++i) writer.Write(rendered[i % rendered.size()]);
        writer.Close();
      }
      double enc = Ms(t1);
      std::printf("encode %s (%s, crf %d): %.1f ms/frame, %.0f fps, %.0f kB for %d frames\n", size.c_str(),
                  o.video.preset.c_str(), o.video.crf, enc / frames, 1000.0 * frames / enc,
                  std::filesystem::file_size(tmp) / 1024.0, frames);
      std::filesystem::remove(tmp);
    }
    if (walk_s > 0)
      for (const std::string& size : sizes) {
        int w = 0, h = 0;
        std::sscanf(size.c_str(), "%dx%d", &w, &h);
        o.width = w;
        o.height = h;
        o.duration_s = walk_s;
        o.overwrite = true;
        std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bench_sim_walk_" + size);
        const double cpu0 = CpuMs();
        auto t0 = Clock::now();
        egonav::sim::SimResult r = egonav::sim::SimulateWalk(o, dir, {});
        const double wall = Ms(t0), cpu_self = CpuMs() - cpu0;
        const size_t n = r.poses.size();
        std::printf("SimulateWalk %s, %.1f s at %.0f fps (%zu frames, %s crf %d): %.1f s wall = %.1f ms/frame "
                    "(render %.1f ms/frame, own CPU %.1f ms/frame, ffmpeg not counted), video %.0f kB\n",
                    size.c_str(), walk_s, o.fps, n, o.video.preset.c_str(), o.video.crf, wall / 1000, wall / n,
                    1000 * r.render_s / n, cpu_self / n, std::filesystem::file_size(dir / "video.mp4") / 1024.0);
        std::filesystem::remove_all(dir);
      }
  } catch (const egonav::Error& e) {
    std::fprintf(stderr, "bench_sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
