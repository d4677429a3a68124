// Small real inputs for the pipeline tests: a short synthetic walk rendered by
// core/sim (cached per test process) and a video in which nothing moves.
#pragma once

#include <filesystem>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/sim/simulate.h"
#include "tests/test_support.h"

namespace egonav::testing {

// A 6 s, 30 fps, 640x360 hand-held walk with a fixed script: walk, stop, turn
// left in place, walk.
inline sim::SimOptions SmallWalkOptions() {
  sim::SimOptions options;
  options.duration_s = 6;
  options.fps = 30;
  options.width = 640;
  options.height = 360;
  options.seed = 5;
  options.walker.style = sim::CameraStyle::kHandheld;
  options.script = {{sim::Intent::kWalk, 2.0}, {sim::Intent::kStop, 1.0},
                    {sim::Intent::kTurnLeft, 1.5}, {sim::Intent::kWalk, 1.5}};
  options.motion_preset_path = (SourceDir() / "assets/presets/default.json").string();
  return options;
}

// SmallWalkOptions rendered once per process into `dir`.
inline std::filesystem::path SmallWalk(const std::filesystem::path& dir) {
  std::filesystem::path out = dir / "walk";
  if (std::filesystem::exists(out / "actions.csv")) return out;
  sim::SimulateWalk(SmallWalkOptions(), out, {});
  return out;
}

// `frames` copies of one textured image: a camera that never moves.
inline std::filesystem::path StaticVideo(const std::filesystem::path& path, int frames = 45,
                                         cv::Size size = cv::Size(640, 360)) {
  cv::Mat image(size, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(image, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.5);
  cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                         image.size());
  for (int i = 0; i < frames; ++i) writer.write(image);
  return path;
}

}  // namespace egonav::testing
