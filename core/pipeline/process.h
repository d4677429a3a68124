// Jobs that chain the core stages; used by both the `egonav` CLI and the GUI.
//
//   egonav::pipeline::ProcessOptions options;             // defaults: ORB + MNN, default preset
//   std::atomic<bool> cancel{false};
//   egonav::Session session = egonav::pipeline::ProcessVideo("walk.mp4", options,
//                                                     {egonav::StderrProgressLine(), &cancel});
//   egonav::dataset::SaveSession(session, "out/session.json");
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "core/dataset/session.h"
#include "core/features/features.h"
#include "core/motion/motion_options.h"
#include "core/util/progress.h"
#include "core/vo/visual_odometry.h"

namespace egonav::pipeline {

struct ProcessOptions {
  features::ExtractorOptions extractor;
  features::MatcherOptions matcher;
  vo::VoOptions vo;
  motion::MotionOptions motion;
  // Intrinsics: a calibration JSON (at the video's decoded size), else from the
  // field of view below.
  std::string calibration_path;
  // Without a calibration file: the field of view across the picture's long
  // side, degrees (a phone's horizontal one, also for portrait video).
  double hfov_deg = geometry::kPhoneMainCameraHfovDeg;
  // Learned features: folder or files holding SuperPoint / LightGlue weights.
  std::string superpoint_weights;
  std::string lightglue_weights;
  double folder_fps = 30.0;   // frame rate of numbered image folders without timestamps
  // folder_fps is the default rather than a rate someone named: a numbered
  // folder's session then warns that its times (and every speed and turn
  // rate) rest on it.
  bool folder_fps_assumed = true;
  int64_t max_frames = -1;    // stop after this many frames (-1 = all)
  std::string instruction;    // language prompt given to the default episode
  // A video in which VO never sees the camera move is rejected (it would give
  // an all-"stop" episode); set this to keep it anyway.
  bool allow_no_motion = false;
  // Where to write the VO feature log (core/vo/feature_log.h), so that viewers
  // draw what VO measured without extracting features again; empty = none.
  // Written atomically once VO has finished; the session records it.
  std::filesystem::path feature_log_path;

  void Check() const;
};

// The feature log that belongs to a session file: `DIR/session.json` ->
// `DIR/session.vo_features.bin`.
std::filesystem::path FeatureLogPathFor(const std::filesystem::path& session_file);
// Keypoints and matches over all frames: the feature log's footer records them
// so that a viewer can tell a log from another run of the same video.
struct FeatureCounts {
  int64_t keypoints = 0, matches = 0;
};
FeatureCounts CountFeatures(const dataset::Session& session);

// Creates the extractor / matcher named in the options (orb, sift, superpoint;
// mnn, lightglue). Throws Error for unknown names or missing weights.
std::unique_ptr<features::FeatureExtractor> CreateExtractor(const ProcessOptions& options);
std::unique_ptr<features::FeatureMatcher> CreateMatcher(const ProcessOptions& options);

// Video or image folder -> VO -> motion -> a session with one episode spanning
// the whole input. Throws Error for bad input; Cancelled when cancelled.
dataset::Session ProcessVideo(const std::filesystem::path& input, const ProcessOptions& options,
                              const Progress& progress = {});

}  // namespace egonav::pipeline
