// egonav_bench_video: how long FrameSource::Seek(i) + Next() take to a random
// frame, after IndexFrames() and on a fresh source, and how fast sequential
// reading and indexing run.
//
//   egonav_bench_video                       # makes 1080p60 20 s H.264 files, GOP 60 and 250
//   egonav_bench_video walk.mp4 --seeks 100 --resize 640 --gray
//
// Test files are written once with the ffmpeg CLI (testsrc2) into --cache.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include <CLI/CLI.hpp>

#include "core/util/error.h"
#include "core/video/frame_source.h"
#include "core/video/packet_index.h"  // internal: the keyframes, to group seeks by how far they decode

namespace {

using namespace egonav;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// CPU seconds of this process (all threads): on a shared machine, CPU time / 2
// estimates the wall time on 2 idle cores (FFmpeg decodes with one thread per core).
double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

fs::path MakeTestVideo(const fs::path& dir, int gop) {
  fs::create_directories(dir);
  fs::path out = dir / ("testsrc2_1080p60_20s_g" + std::to_string(gop) + ".mp4");
  if (fs::exists(out)) return out;
  std::string cmd = "ffmpeg -y -loglevel error -f lavfi -i testsrc2=size=1920x1080:rate=60 -t 20 -c:v libx264 "
                    "-preset veryfast -pix_fmt yuv420p -g " + std::to_string(gop) + " '" + out.string() + ".tmp.mp4'";
  std::fprintf(stderr, "making %s ...\n", out.c_str());
  if (std::system(cmd.c_str()) != 0) throw Error("bench", out.string(), "ffmpeg failed: " + cmd);
  fs::rename(out.string() + ".tmp.mp4", out);
  return out;
}

struct Stats {
  double mean_ms = 0, p50_ms = 0, p95_ms = 0, max_ms = 0;
  double cpu_mean_ms = 0, cpu_p95_ms = 0;  // CPU time of all threads
};

// One timed seek: its target's distance from the keyframe before it, frames.
struct TimedSeek {
  int64_t frames_past_keyframe = 0;
  double ms = 0;
};

Stats Summarise(std::vector<double> ms) {
  Stats s;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  for (double v : ms) s.mean_ms += v / static_cast<double>(ms.size());
  s.p50_ms = ms[ms.size() / 2];
  s.p95_ms = ms[std::min(ms.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(ms.size())))];
  s.max_ms = ms.back();
  return s;
}

// Seek(i) + Next() to `seeks` random frames; fails loudly on a wrong frame number.
Stats TimeSeeks(video::FrameSource& source, int64_t frames, int seeks, unsigned seed,
                const std::vector<int64_t>& keyframes, std::vector<TimedSeek>& timed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int64_t> pick(0, frames - 1);
  std::vector<double> ms, cpu_ms;
  int64_t position = 0;  // the frame the source would decode next
  for (int k = 0; k < seeks; ++k) {
    int64_t i = pick(rng);
    auto start = Clock::now();
    double cpu_start = CpuSeconds();
    bool ok = source.Seek(i);
    auto frame = source.Next();
    ms.push_back(1000 * Seconds(start));
    cpu_ms.push_back(1000 * (CpuSeconds() - cpu_start));
    // Binned by distance from its keyframe only where it decoded from there:
    // a target ahead in the GOP the source stands in decodes on from there.
    auto key = std::upper_bound(keyframes.begin(), keyframes.end(), i);
    if (key != keyframes.begin() && !(*std::prev(key) <= position && position <= i))
      timed.push_back({i - *std::prev(key), ms.back()});
    position = i + 1;
    if (!ok || !frame || frame->index != i) throw Error("bench", source.Info().path, "seek to " + std::to_string(i) + " failed");
  }
  Stats s = Summarise(ms), cpu = Summarise(cpu_ms);
  s.cpu_mean_ms = cpu.mean_ms;
  s.cpu_p95_ms = cpu.p95_ms;
  return s;
}

// A seek decodes from the keyframe before its target: its cost grows with
// the target's distance from that keyframe. Mean per quarter of the longest
// distance seen.
void PrintByKeyframeDistance(const std::vector<TimedSeek>& timed) {
  if (timed.empty()) return;
  int64_t longest = 0;
  for (const TimedSeek& t : timed) longest = std::max(longest, t.frames_past_keyframe);
  const int64_t width = longest / 4 + 1;
  std::printf("  by frames past the keyframe:");
  for (int64_t lo = 0; lo <= longest; lo += width) {
    double sum = 0;
    int n = 0;
    for (const TimedSeek& t : timed)
      if (t.frames_past_keyframe >= lo && t.frames_past_keyframe < lo + width) sum += t.ms, ++n;
    if (n > 0)
      std::printf("  %lld-%lld: %.0f ms (%d)", static_cast<long long>(lo), static_cast<long long>(lo + width - 1),
                  sum / n, n);
  }
  std::printf("\n");
}

void Bench(const fs::path& path, const video::VideoReadOptions& options, int seeks) {
  std::printf("%s\n", path.c_str());
  {
    auto source = video::OpenFrameSource(path, options);
    auto start = Clock::now();
    double cpu_start = CpuSeconds();
    int n = 0;
    while (n < 600 && source->Next()) ++n;
    std::printf("  sequential Next()      %7.1f fps (%d frames; %.1f ms CPU per frame)\n", n / Seconds(start), n,
                1000 * (CpuSeconds() - cpu_start) / n);
  }
  auto source = video::OpenFrameSource(path, options);
  auto start = Clock::now();
  double cpu_start = CpuSeconds();
  int64_t frames = source->IndexFrames({});
  double index_s = Seconds(start);
  std::printf("  IndexFrames()          %7.2f s  (%lld frames, %.1f fps; %.1f ms CPU per frame)\n", index_s,
              static_cast<long long>(frames), static_cast<double>(frames) / index_s,
              1000 * (CpuSeconds() - cpu_start) / static_cast<double>(frames));
  std::vector<int64_t> keyframes;
  if (auto packets = video::detail::ReadPacketIndex(path, {})) keyframes = packets->keyframes;
  std::vector<TimedSeek> timed;
  Stats s = TimeSeeks(*source, frames, seeks, 1, keyframes, timed);
  std::printf("  seek+Next, indexed     mean %6.1f ms  p50 %6.1f  p95 %6.1f  max %6.1f  (%d seeks)\n", s.mean_ms,
              s.p50_ms, s.p95_ms, s.max_ms, seeks);
  std::printf("  seek+Next CPU time     mean %6.1f ms  p95 %6.1f  (/2 = wall time on 2 idle cores)\n", s.cpu_mean_ms,
              s.cpu_p95_ms);
  PrintByKeyframeDistance(timed);
  // A fresh source knows only frame 0: the first forward seek decodes up to its target.
  auto fresh = video::OpenFrameSource(path, options);
  start = Clock::now();
  fresh->Seek(frames / 2);
  fresh->Next();
  std::printf("  first seek to the middle, no index: %.2f s\n", Seconds(start));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"egonav video seek benchmark"};
  std::vector<std::string> videos;
  std::string cache = (fs::temp_directory_path() / "egonav_bench_video").string();
  int seeks = 60, resize = 0;
  bool gray = false;
  app.add_option("videos", videos, "video files (default: make 1080p60 test files with GOP 60 and 250)");
  app.add_option("--cache", cache, "folder for the generated test files");
  app.add_option("--seeks", seeks, "random seeks per file");
  app.add_option("--resize", resize, "resize width in px (0 = native)");
  app.add_flag("--gray", gray, "deliver grey frames");
  CLI11_PARSE(app, argc, argv);
  try {
    if (videos.empty())
      for (int gop : {60, 250}) videos.push_back(MakeTestVideo(cache, gop).string());
    for (const auto& v : videos) Bench(v, {.resize_width_px = resize, .grayscale = gray}, seeks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
