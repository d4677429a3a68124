// Speed of the SuperPoint and LightGlue ports on CPU (2 threads by default).
// Prints median milliseconds per call next to the reference PyTorch figures.
// Weights: the seeded random golden weights in ../shared/data (speed does not
// depend on the values), or --superpoint / --lightglue files.
//
//   egonav_bench_learned [--data ../shared/data] [--threads 2] [--repeats 7] [--pairs 10]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <time.h>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/features/learned/learned_features.h"

using namespace egonav::features;

namespace {

double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Median wall time of `repeats` calls after one warm-up (allocator, thread
// pool); `cpu_ms` gets the median process CPU time (all threads), which with
// --threads 1 measures the work even on a machine shared with other jobs;
// `g_min_ms` the fastest call (on a shared or noisy VM, the run least
// disturbed by others).
double g_cpu_ms = 0, g_min_ms = 0;

template <typename F>
double MedianMs(int repeats, F&& f) {
  f();
  std::vector<double> ms, cpu;
  for (int i = 0; i < repeats; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    const double c0 = CpuMs();
    f();
    cpu.push_back(CpuMs() - c0);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  g_cpu_ms = cpu[cpu.size() / 2];
  g_min_ms = ms.front();
  return ms[ms.size() / 2];
}

Features RandomFeatures(int n, cv::Size size, std::mt19937& rng) {
  Features f;
  f.image_size = size;
  std::uniform_real_distribution<float> ux(0, size.width - 1), uy(0, size.height - 1);
  std::normal_distribution<float> g;
  f.descriptors = cv::Mat(n, 256, CV_32F);
  for (int i = 0; i < n; ++i) {
    f.keypoints_px.emplace_back(std::round(ux(rng)), std::round(uy(rng)));
    f.scores.push_back(1.f);
    float* d = f.descriptors.ptr<float>(i);
    double norm = 0;
    for (int k = 0; k < 256; ++k) norm += (d[k] = g(rng)) * d[k];
    for (int k = 0; k < 256; ++k) d[k] = static_cast<float>(d[k] / std::sqrt(norm));
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("SuperPoint / LightGlue speed");
  std::string data = std::string(EGONAV_SOURCE_DIR) + "/../shared/data";
  std::string sp_weights, lg_weights;
  int threads = 2, repeats = 7, pairs = 10, max_keypoints = 1024;
  app.add_option("--data", data, "shared data folder (golden weights, TUM images)");
  app.add_option("--superpoint", sp_weights, "SuperPoint weights (default: golden random weights)");
  app.add_option("--lightglue", lg_weights, "LightGlue weights (default: golden random weights)");
  app.add_option("--threads", threads, "torch threads");
  app.add_option("--repeats", repeats, "timed calls per figure");
  app.add_option("--pairs", pairs, "TUM pairs for the adaptivity figure");
  app.add_option("--max-keypoints", max_keypoints, "SuperPoint keypoints for the TUM pairs");
  CLI11_PARSE(app, argc, argv);
  std::setvbuf(stdout, nullptr, _IONBF, 0);  // figures appear as they are measured
  if (sp_weights.empty()) sp_weights = data + "/golden_superpoint/superpoint_random_seed0.pth";
  if (lg_weights.empty()) lg_weights = data + "/golden_lightglue/lightglue_random_seed0.pth";

  try {
    SuperPointOptions spo;
    spo.weights_path = sp_weights;
    spo.max_keypoints = max_keypoints;
    spo.torch_threads = threads;
    SuperPoint sp(spo);
    const std::string tum = data + "/tum_fr3_office/";
    cv::Mat gray = cv::imread(tum + "images/1341847981.726650.png", cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw egonav::Error("bench", tum, "TUM images not found");
    std::printf("threads %d, repeats %d (median)\n", threads, repeats);
    // The default (Winograd 3x3 convolutions) and direct oneDNN convolution, alternately per size.
    SuperPointOptions direct_options = spo;
    direct_options.winograd = false;
    SuperPoint sp_direct(direct_options);
    for (cv::Size size : {cv::Size(640, 480), cv::Size(320, 240)}) {
      cv::Mat img;
      cv::resize(gray, img, size);
      for (auto [net, what] : {std::pair<SuperPoint*, const char*>{&sp, "Winograd"}, {&sp_direct, "direct"}}) {
        size_t n = 0;
        const double ms = MedianMs(repeats, [&] { n = net->Extract(img).size(); });
        std::printf("SuperPoint %dx%d (%s): %.1f ms (min %.1f), cpu %.1f ms (%zu keypoints; target %s, reference PyTorch %s)\n",
                    size.height, size.width, what, ms, g_min_ms, g_cpu_ms, n, size.width == 640 ? "<= 170" : "<= 45",
                    size.width == 640 ? "237" : "61");
      }
    }

    LightGlueOptions fixed;
    fixed.weights_path = lg_weights;
    fixed.adaptive = false;
    fixed.torch_threads = threads;
    LightGlue lg_fixed(fixed);
    std::mt19937 rng(1);
    const std::pair<int, double> reference[] = {{512, 259}, {1024, 753}, {2048, 2524}};
    for (auto [n, ref_ms] : reference) {
      Features a = RandomFeatures(n, {640, 480}, rng), b = RandomFeatures(n, {640, 480}, rng);
      const double ms = MedianMs(std::max(3, repeats / (n / 512)), [&] { lg_fixed.Run(a, b); });
      std::printf("LightGlue %d x %d keypoints, adaptivity off: %.1f ms (min %.1f), cpu %.1f ms (reference PyTorch %.0f)\n",
                  n, n, ms, g_min_ms, g_cpu_ms, ref_ms);
    }

    // Adaptive depth and width on real pairs.
    LightGlueOptions adaptive = fixed;
    adaptive.adaptive = true;
    LightGlue lg_adaptive(adaptive);
    std::ifstream list(tum + "pairs_with_gt.txt");
    std::string line;
    double ms_fixed = 0, ms_adaptive = 0, layers = 0, kept = 0;
    int done = 0;
    while (done < pairs && std::getline(list, line)) {
      std::istringstream ss(line);
      std::string n0, n1;
      ss >> n0 >> n1;
      Features f0 = sp.Extract(cv::imread(tum + n0, cv::IMREAD_GRAYSCALE));
      Features f1 = sp.Extract(cv::imread(tum + n1, cv::IMREAD_GRAYSCALE));
      ms_fixed += MedianMs(1, [&] { lg_fixed.Run(f0, f1); });
      LightGlueResult r;
      ms_adaptive += MedianMs(1, [&] { r = lg_adaptive.Run(f0, f1); });
      layers += r.stop_layer;
      kept += 0.5 * (static_cast<double>(r.rows0.size()) / f0.size() + static_cast<double>(r.cols1.size()) / f1.size());
      ++done;
    }
    if (done > 0) {
      std::printf("LightGlue on %d TUM pairs (%d keypoints): adaptivity off %.1f ms, on %.1f ms (saving %.0f%%; "
                  "mean %.1f layers, %.0f%% of points kept at the end)\n",
                  done, max_keypoints, ms_fixed / done, ms_adaptive / done,
                  100.0 * (1.0 - ms_adaptive / ms_fixed), layers / done, 100.0 * kept / done);
    }
  } catch (const egonav::Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
