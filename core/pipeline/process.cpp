#include "core/pipeline/process.h"

#include <algorithm>
#include <cmath>

#include "core/dataset/time_gaps.h"
#include "core/util/error.h"
#include "core/util/text.h"
#include "core/video/content_signature.h"
#include "core/video/frame_source.h"
#ifdef EGONAV_HAVE_TORCH
#include "core/features/learned/learned_features.h"
#endif
#include "core/video/prefetch_source.h"
#include "core/vo/feature_log.h"

namespace egonav::pipeline {
namespace fs = std::filesystem;

namespace {
// Weights for a network that does not run were a mistake in the command (the
// run would measure something else than asked), not a no-op; so is LightGlue
// over features it was not trained on. Checked by every path that builds
// features, with or without libtorch: process and batch (Check), eval relpose,
// features and match (CreateExtractor, which each of them calls first).
void CheckNetworkChoice(const ProcessOptions& options) {
  const std::string& extractor = options.extractor.type;  // an unknown one is CreateExtractor's error
  if (options.matcher.type == "lightglue" && (extractor == "orb" || extractor == "sift"))
    throw Error("matcher options", "type", "lightglue matches SuperPoint features only, and the extractor is '" +
                                               options.extractor.type + "' (use superpoint)");
  if (!options.superpoint_weights.empty() && options.extractor.type != "superpoint")
    throw Error("options", "", "field 'superpoint_weights' is given but the extractor is '" + options.extractor.type +
                                   "' (only superpoint reads them)");
  if (!options.lightglue_weights.empty() && options.matcher.type != "lightglue")
    throw Error("options", "", "field 'lightglue_weights' is given but the matcher is '" + options.matcher.type +
                                   "' (only lightglue reads them)");
}
}  // namespace

void ProcessOptions::Check() const {
  extractor.Check();
  matcher.Check();
  vo.Check();
  motion.Check();
  if (calibration_path.empty() && !(hfov_deg > 1 && hfov_deg < 179))
    throw Error("options", "", "field 'hfov_deg' must be in (1, 179) degrees");
  if (!(folder_fps > 0)) throw Error("options", "", "field 'folder_fps' must be > 0");
  CheckNetworkChoice(*this);
  if (max_frames == 0 || max_frames < -1)
    throw Error("options", "", "field 'max_frames' must be >= 1 (or -1 for all), got " + std::to_string(max_frames));
}

#ifndef EGONAV_HAVE_TORCH
namespace {
[[noreturn]] void NeedsTorch(const std::string& what) {
  throw Error("options", "", what + " needs egonav built with libtorch (cmake -DEGONAV_WITH_TORCH=ON)");
}
}  // namespace
#endif

std::unique_ptr<features::FeatureExtractor> CreateExtractor(const ProcessOptions& options) {
  CheckNetworkChoice(options);
  const std::string& type = options.extractor.type;
  if (type == "orb" || type == "sift") return features::CreateClassicalExtractor(options.extractor);
  if (type == "superpoint") {
#ifdef EGONAV_HAVE_TORCH
    features::SuperPointOptions superpoint;
    superpoint.weights_path = options.superpoint_weights;
    superpoint.max_keypoints = options.extractor.max_keypoints;
    return features::CreateSuperPoint(superpoint);
#else
    NeedsTorch("--features superpoint");
#endif
  }
  throw Error("extractor options", "type", "unknown feature extractor '" + type + "' (known: orb, sift, superpoint)");
}

std::unique_ptr<features::FeatureMatcher> CreateMatcher(const ProcessOptions& options) {
  const std::string& type = options.matcher.type;
  if (type == "mnn") return features::CreateClassicalMatcher(options.matcher);
  if (type == "lightglue") {
#ifdef EGONAV_HAVE_TORCH
    features::LightGlueOptions lightglue;
    lightglue.weights_path = options.lightglue_weights;
    return features::CreateLightGlue(lightglue);
#else
    NeedsTorch("--matcher lightglue");
#endif
  }
  throw Error("matcher options", "type", "unknown matcher '" + type + "' (known: mnn, lightglue)");
}

namespace {

// Intrinsics at the decoded size (after rotation), then scaled to the VO size.
geometry::CameraIntrinsics CameraFor(const video::VideoInfo& info, const ProcessOptions& options) {
  geometry::CameraIntrinsics camera;
  if (!options.calibration_path.empty()) {
    using geometry::CalibrationOrientation;
    const geometry::Calibration calibration = geometry::LoadCalibrationJson(options.calibration_path);
    camera = calibration.camera;
    const double video_aspect = static_cast<double>(info.source_width) / info.source_height;
    auto aspect_is_video = [&](double width, double height) { return std::abs(width / height - video_aspect) < 0.01; };
    bool same_aspect = aspect_is_video(camera.width, camera.height);
    const bool rotated_aspect = aspect_is_video(camera.height, camera.width);
    // Calibrated on the sensor's native orientation (said, or told by the
    // aspect at 90/270 deg); the video is displayed rotated. At 180 deg the
    // aspect cannot tell, and "orientation": "stored" must.
    const bool stored = calibration.orientation == CalibrationOrientation::kStored ||
                        (calibration.orientation == CalibrationOrientation::kAuto && !same_aspect && rotated_aspect &&
                         info.rotation_deg % 180 != 0);
    if (stored && info.rotation_deg != 0) {
      camera = camera.Rotated(info.rotation_deg);
      same_aspect = aspect_is_video(camera.width, camera.height);
    }
    if (!same_aspect) {
      throw Error("calibration", options.calibration_path,
                  "is for " + std::to_string(calibration.camera.width) + "x" +
                      std::to_string(calibration.camera.height) + " images but the video is " +
                      std::to_string(info.source_width) + "x" + std::to_string(info.source_height));
    }
    camera = camera.Scaled(info.source_width, info.source_height);
  } else {
    camera = geometry::CameraFromLongSideFov(info.source_width, info.source_height, options.hfov_deg);
  }
  return camera.Scaled(info.width, info.height);
}

// Frame rate from the timestamps (robust to variable frame rate), falling back
// to the container's nominal rate.
double EffectiveFps(const std::vector<vo::VoFrame>& frames, double nominal_fps) {
  std::vector<double> dts;
  for (size_t k = 1; k < frames.size(); ++k) {
    double dt = frames[k].t_s - frames[k - 1].t_s;
    if (dt > 0) dts.push_back(dt);
  }
  if (dts.empty()) return nominal_fps > 0 ? nominal_fps : 30.0;
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  return 1.0 / dts[dts.size() / 2];
}

void AddSummaryWarnings(dataset::Session& session) {
  int64_t failed = 0;
  for (const auto& f : session.frames)
    if (f.vo.status == vo::FrameStatus::kFailed) ++failed;
  int64_t n = static_cast<int64_t>(session.frames.size());
  if (n > 0 && failed * 5 > n)
    session.warnings.push_back("VO failed on " + std::to_string(failed) + " of " + std::to_string(n) +
                               " frames: labels there are held, not measured");
  if (std::string gaps = dataset::TimeGapWarning(session, dataset::FindTimeGaps(session)); !gaps.empty())
    session.warnings.push_back(std::move(gaps));
}

// The feature log only helps viewers: failing to write it (a full disk) drops
// it with a warning in the session instead of the minutes of VO it goes with.
class OptionalFeatureLog {
 public:
  explicit OptionalFeatureLog(const fs::path& path) {
    if (path.empty()) return;
    try {
      writer_ = std::make_unique<vo::FeatureLogWriter>(path);
    } catch (const std::exception& e) {
      Drop(e);
    }
  }
  bool Active() const { return writer_ != nullptr; }
  void Append(const vo::MeasuredPair& m) {
    if (!writer_) return;
    try {
      writer_->Append(m);
    } catch (const std::exception& e) {
      Drop(e);
    }
  }
  bool Commit(const nlohmann::json& footer) {
    if (!writer_) return false;
    try {
      writer_->Commit(footer);
      return true;
    } catch (const std::exception& e) {
      Drop(e);
      return false;
    }
  }
  const std::string& Warning() const { return warning_; }

 private:
  void Drop(const std::exception& e) {
    writer_.reset();  // removes the temporary file
    warning_ = std::string("no VO feature log (the studio recomputes its overlays): ") + e.what();
  }
  std::unique_ptr<vo::FeatureLogWriter> writer_;
  std::string warning_;
};

bool AnyMotion(const dataset::Session& session) {
  for (const auto& f : session.frames)
    if (f.vo.status == vo::FrameStatus::kOk || f.vo.status == vo::FrameStatus::kPureRotation) return true;
  return false;
}

}  // namespace

FeatureCounts CountFeatures(const dataset::Session& session) {
  FeatureCounts c;
  for (const auto& f : session.frames) {
    c.keypoints += f.vo.keypoints;
    c.matches += f.vo.matches;
  }
  return c;
}

fs::path FeatureLogPathFor(const fs::path& session_file) {
  return session_file.parent_path() / (session_file.stem().string() + ".vo_features.bin");
}

dataset::Session ProcessVideo(const fs::path& input, const ProcessOptions& options,
                              const Progress& progress) {
  options.Check();
  auto extractor = CreateExtractor(options);
  auto matcher = CreateMatcher(options);

  video::VideoReadOptions read;
  read.resize_width_px = options.vo.process_width_px;
  read.grayscale = true;
  vo::VoOptions vo_requested = options.vo;
  std::unique_ptr<video::FrameSource> opened = video::OpenFrameSource(input, read, options.folder_fps);
  if (opened->Info().width > opened->Info().source_width) {
    // Enlarged frames add no detail to match, only work (and memory, without
    // bound as the width grows): VO runs at the video's own width, and the
    // session records that it did.
    read.resize_width_px = vo_requested.process_width_px = 0;
    opened = video::OpenFrameSource(input, read, options.folder_fps);
  }
  // Decoding runs on its own thread, VO on this one: the two cores both work.
  auto source = video::PrefetchingSource::Wrap(std::move(opened));
  const video::VideoInfo& info = source->Info();
  geometry::CameraIntrinsics camera = CameraFor(info, options);

  // frame_stride 0 (auto): measure at about 30 Hz; the session records the stride used.
  const vo::VoOptions vo_options = vo::WithResolvedFrameStride(vo_requested, info.nominal_fps);
  vo::VisualOdometry odometry(vo_options, camera, *extractor, *matcher);
  OptionalFeatureLog feature_log(options.feature_log_path);
  if (feature_log.Active()) odometry.SetMeasurementObserver([&](const vo::MeasuredPair& m) { feature_log.Append(m); });
  int64_t total = info.frame_count_hint;
  if (options.max_frames > 0) total = total > 0 ? std::min(total, options.max_frames) : options.max_frames;
  int64_t decoded = 0;
  video::ContentSignatureBuilder content;
  while (auto frame = source->Next()) {
    content.Offer(frame->index, frame->image);  // before VO, which may keep the image
    odometry.AddFrame(frame->index, frame->t_s, frame->image);
    ++decoded;
    progress.Update("vo", decoded, total);
    if (options.max_frames > 0 && decoded >= options.max_frames) break;
  }
  if (decoded == 0) throw Error("video", input.string(), "contains no decodable frames");
  std::vector<vo::VoFrame> vo_frames = odometry.Finish();

  dataset::Session session;
  session.egonav_version = EGONAV_VERSION;
  session.id = dataset::NewSessionId();
  session.source.path = fs::absolute(input).lexically_normal().string();
  session.source.width = info.source_width;
  session.source.height = info.source_height;
  session.source.fps = EffectiveFps(vo_frames, info.nominal_fps);
  session.source.frame_count = decoded;
  session.source.rotation_deg = info.rotation_deg;
  std::error_code ec;
  if (fs::is_regular_file(input, ec)) session.source.fingerprint = video::FileFingerprint(input);
  session.source.content = content.Finish();
  session.camera = camera;
  session.extractor = options.extractor;
  session.matcher = options.matcher;
  session.vo = vo_options;
  session.motion = options.motion;
  if (!source->EndWarning().empty()) session.warnings.push_back(source->EndWarning());
  if (info.times_from_folder_fps && options.folder_fps_assumed) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", options.folder_fps);
    session.warnings.push_back(input.string() + ": numbered images carry no times: read as " + rate +
                               " fps, the default (egonav process --folder-fps); at another real rate every time, speed and turn "
                               "rate is off by the ratio (a phone's 60 fps frames: turns half as fast)");
  }

  session.frames.resize(vo_frames.size());
  for (size_t k = 0; k < vo_frames.size(); ++k) {
    dataset::FrameRecord& record = session.frames[k];
    record.index = vo_frames[k].index;
    record.t_s = vo_frames[k].t_s;
    record.vo = vo_frames[k].diagnostics;
    record.motion = vo_frames[k].motion;
    record.world_from_cam = vo_frames[k].world_from_cam;
  }
  dataset::RecomputeAutomaticLabels(session);
  AddSummaryWarnings(session);
  if (!options.allow_no_motion && !AnyMotion(session)) {
    // A video cut short is the likelier cause of a few motionless frames, and
    // the one the user can act on: say it first.
    if (!source->EndWarning().empty())
      throw Error("video", input.string(),
                  source->EndWarning() + "; the " + CountOf(decoded, "frame") + " decoded " +
                      (decoded == 1 ? "shows" : "show") + " no camera motion, nothing to label");
    throw Error("video", input.string(),
                "no camera motion found in " + CountOf(decoded, "frame") +
                    " (VO saw the camera stand still or lost it throughout); "
                    "nothing to label (use --allow-no-motion to keep it)");
  }

  const FeatureCounts counts = CountFeatures(session);
  const nlohmann::json footer = {{"video", session.source.path},
                                 {"frame_count", decoded},
                                 {"keypoints_total", counts.keypoints},
                                 {"matches_total", counts.matches},
                                 {"camera_width", camera.width},
                                 {"camera_height", camera.height},
                                 {"extractor", features::ToJson(options.extractor)},
                                 {"frame_stride", vo_options.frame_stride}};
  if (feature_log.Commit(footer))
    session.vo_feature_log = fs::absolute(options.feature_log_path).lexically_normal().string();
  if (!feature_log.Warning().empty()) session.warnings.push_back(feature_log.Warning());

  dataset::Episode episode;
  episode.id = "ep000";
  episode.range = {session.frames.front().index, session.frames.back().index + 1};
  episode.instruction = options.instruction;
  episode.tags["source"] = "human";
  session.episodes.push_back(episode);
  return session;
}

}  // namespace egonav::pipeline
