#include "core/dataset/export_common.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/text.h"

namespace egonav::dataset {
namespace fs = std::filesystem;

namespace {
fs::path SiblingName(const fs::path& dir, const std::string& tag) {
  static std::atomic<unsigned> counter{0};
  fs::path name = dir.filename();
  if (name.empty()) name = dir.parent_path().filename();  // "out/" -> "out"
  // Appended piece by piece: GCC 12's -Wrestrict misreads "." + std::string.
  std::string sibling = ".";
  sibling += name.string();
  sibling += "." + tag + "." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return dir.parent_path() / sibling;
}

fs::path WithoutTrailingSlash(fs::path p) {
  if (p.has_filename()) return p;
  return p.parent_path();
}
}  // namespace

StagedOutput::StagedOutput(fs::path out_dir, bool overwrite, std::string what)
    : out_dir_(WithoutTrailingSlash(fs::absolute(std::move(out_dir)))), what_(std::move(what)) {
  std::error_code ec;
  if (fs::exists(out_dir_, ec)) {
    if (!fs::is_directory(out_dir_, ec))
      throw Error(what_, out_dir_.string(), "exists and is not a directory");
    if (!fs::is_empty(out_dir_, ec)) {
      if (!overwrite)
        throw Error(what_, out_dir_.string(),
                    "output directory exists and is not empty; choose a new directory or overwrite it "
                    "(egonav export --overwrite)");
      merge_ = true;
    }
    if (::access(out_dir_.c_str(), W_OK) != 0) throw Error(what_, out_dir_.string(), "directory is not writable");
  }
  EnsureWritableDirectory(out_dir_.parent_path(), what_);
  // What an export that was killed left (gigabytes of a long walk's images).
  RemoveLeftoversOfDeadWriters(out_dir_.parent_path(), ".egonav-tmp.", /*directories=*/true);
  staging_ = SiblingName(out_dir_, "egonav-tmp");
  fs::create_directory(staging_, ec);
  if (ec) throw Error(what_, staging_.string(), "cannot create staging directory: " + ec.message());
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

bool StagedOutput::Replaces(const std::string& name) const {
  std::error_code ec;
  return merge_ && fs::exists(out_dir_ / name, ec);
}

fs::path StagedOutput::StagedFile(const std::string& name) {
  unfinished_.push_back(name);
  return staging_ / (name + kUnfinishedSuffix);
}

void StagedOutput::Commit() {
  std::error_code ec;
  // The files handed out by StagedFile keep their unfinished names until now,
  // the moment before they move into place (only those: an episode folder
  // may end in the suffix too).
  for (const std::string& name : unfinished_) {
    fs::rename(staging_ / (name + kUnfinishedSuffix), staging_ / name, ec);
    if (ec) throw Error(what_, (staging_ / name).string(), "cannot rename the finished file: " + ec.message());
  }
  unfinished_.clear();
  if (!merge_) {
    // rename(2) replaces an empty directory, so a new or empty out_dir gets the
    // whole export in one step. It may have been filled meanwhile: then merge.
    fs::rename(staging_, out_dir_, ec);
    if (!ec) {
      committed_ = true;
      return;
    }
    if (fs::exists(out_dir_) && !fs::is_empty(out_dir_))
      throw Error(what_, out_dir_.string(), "output directory was filled by someone else during the export");
    throw Error(what_, out_dir_.string(), "cannot move the export into place: " + ec.message());
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(staging_)) {
    fs::path target = out_dir_ / entry.path().filename();
    if (entry.is_directory() && fs::exists(target)) {
      fs::path aside = SiblingName(target, "egonav-old");
      fs::rename(target, aside, ec);
      if (ec) throw Error(what_, target.string(), "cannot move the old directory aside: " + ec.message());
      fs::rename(entry.path(), target, ec);
      if (ec) {
        std::error_code ignored;
        fs::rename(aside, target, ignored);
        throw Error(what_, target.string(), "cannot replace directory: " + ec.message());
      }
      fs::remove_all(aside, ec);
    } else {
      fs::rename(entry.path(), target, ec);
      if (ec) throw Error(what_, target.string(), "cannot replace: " + ec.message());
    }
  }
  fs::remove_all(staging_, ec);
  committed_ = true;
}

std::vector<EpisodeSample> PlanSamples(const Session& session, const Episode& episode, double rate_hz) {
  auto by_index = [](const FrameRecord& f, int64_t i) { return f.index < i; };
  const auto& frames = session.frames;
  const size_t first = std::lower_bound(frames.begin(), frames.end(), episode.range.begin, by_index) - frames.begin();
  const size_t last = std::lower_bound(frames.begin() + first, frames.end(), episode.range.end, by_index) - frames.begin();
  if (first >= last)
    throw Error("episode", episode.id,
                "range [" + std::to_string(episode.range.begin) + ", " + std::to_string(episode.range.end) +
                    ") holds no frames of the session");
  if (!(rate_hz >= 0) || !std::isfinite(rate_hz))
    throw Error("export", episode.id, "sample rate must be >= 0 Hz (0 = every frame)");
  std::vector<EpisodeSample> samples;
  auto make = [&](size_t p) { return EpisodeSample{p, frames[p].index, frames[p].t_s}; };
  if (rate_hz == 0) {
    for (size_t p = first; p < last; ++p) samples.push_back(make(p));
    return samples;
  }
  const double t0 = frames[first].t_s, t_end = frames[last - 1].t_s + 1e-6;
  // Ties go to the earlier frame: at twice the video's rate every other
  // target falls between two frames, and neither the last bit of a rate such
  // as 30.000000000000107 nor image names rounded to the millisecond (frames
  // 33 and 34 ms apart) may pick the later one now and then (each frame is
  // then written twice, not once or three times). A tie is within 1 µs or 5 %
  // of the two frames' spacing.
  constexpr double kTieS = 1e-6, kTieOfSpacing = 0.05;
  size_t p = first;  // the last frame at or before the target (timestamps do not decrease)
  for (int64_t i = 0;; ++i) {
    const double target = t0 + static_cast<double>(i) / rate_hz;
    if (target > t_end) break;
    while (p + 1 < last && frames[p + 1].t_s <= target) ++p;
    const bool next_nearer =
        p + 1 < last && frames[p + 1].t_s - target <
                            (target - frames[p].t_s) -
                                std::max(kTieS, kTieOfSpacing * (frames[p + 1].t_s - frames[p].t_s));
    samples.push_back(make(next_nearer ? p + 1 : p));
  }
  return samples;
}

cv::Mat CropResize(const cv::Mat& image, int width_px, int height_px) {
  if (image.empty()) throw Error("export", "", "empty frame");
  if (width_px <= 0 || height_px <= 0) throw Error("export", "", "output image size must be positive");
  cv::Mat color;
  if (image.channels() == 1)
    cv::cvtColor(image, color, cv::COLOR_GRAY2BGR);
  else if (image.channels() == 4)
    cv::cvtColor(image, color, cv::COLOR_BGRA2BGR);
  else
    color = image;
  cv::Mat cropped = color(CropResizeWindow(color.size(), width_px, height_px));
  if (cropped.cols == width_px && cropped.rows == height_px) return cropped.clone();
  cv::Mat out;
  const bool shrink = cropped.cols > width_px;
  cv::resize(cropped, out, cv::Size(width_px, height_px), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

cv::Rect CropResizeWindow(cv::Size input, int width_px, int height_px) {
  // Largest centred window with the target aspect: compare w/h against W/H in integers.
  int crop_w = input.width, crop_h = input.height;
  if (static_cast<int64_t>(input.width) * height_px > static_cast<int64_t>(input.height) * width_px)
    crop_w = static_cast<int>(std::lround(static_cast<double>(input.height) * width_px / height_px));
  else
    crop_h = static_cast<int>(std::lround(static_cast<double>(input.width) * height_px / width_px));
  return cv::Rect((input.width - crop_w) / 2, (input.height - crop_h) / 2, crop_w, crop_h);
}

geometry::CameraIntrinsics CameraAfterCropResize(const geometry::CameraIntrinsics& input, int width_px,
                                                 int height_px) {
  const cv::Rect window = CropResizeWindow(cv::Size(input.width, input.height), width_px, height_px);
  geometry::CameraIntrinsics cropped = input;  // the principal point moves with the window's corner
  cropped.width = window.width;
  cropped.height = window.height;
  cropped.cx -= window.x;
  cropped.cy -= window.y;
  return cropped.Scaled(width_px, height_px);
}

geometry::CameraIntrinsics SourceCamera(const Session& session) {
  const geometry::CameraIntrinsics& vo = session.camera;
  if (session.source.width <= 0 || session.source.height <= 0 || vo.width <= 0 || vo.height <= 0) return vo;
  return vo.Scaled(session.source.width, session.source.height);
}

FrameCursor::FrameCursor(video::FrameSource& source, std::string where)
    : source_(source), where_(std::move(where)) {}

const video::VideoFrame& FrameCursor::At(int64_t index) {
  if (current_ && current_->index == index) return *current_;
  if (!current_ || index < current_->index) {
    if (!source_.Seek(index))
      throw Error("video", where_, "cannot seek to frame " + std::to_string(index) + " (past the end?)");
    current_.reset();
  }
  while (!current_ || current_->index < index) {
    std::optional<video::VideoFrame> frame = source_.Next();
    if (!frame) {
      std::string why = source_.EndWarning();
      throw Error("video", where_,
                  "ended before frame " + std::to_string(index) + (why.empty() ? "" : " (" + why + ")") +
                      "; is it the video the session was made from?");
    }
    current_ = std::move(frame);
  }
  if (current_->index != index)
    throw Error("video", where_,
                "delivered frame " + std::to_string(current_->index) + " where frame " + std::to_string(index) +
                    " was expected");
  return *current_;
}

std::vector<const Episode*> SelectEpisodes(const Session& session, const std::vector<std::string>& episode_ids,
                                           const std::string& what) {
  std::vector<const Episode*> out;
  if (episode_ids.empty()) {
    for (const Episode& e : session.episodes) out.push_back(&e);
  } else {
    std::set<std::string> seen;
    for (const std::string& id : episode_ids) {
      auto it = std::find_if(session.episodes.begin(), session.episodes.end(),
                             [&](const Episode& e) { return e.id == id; });
      if (it == session.episodes.end()) {
        std::string ids;
        for (const Episode& e : session.episodes) ids += (ids.empty() ? "" : ", ") + e.id;
        throw Error(what, id, "no such episode in the session (it has " + (ids.empty() ? "none" : ids) + ")");
      }
      if (!seen.insert(id).second) throw Error(what, id, "episode selected twice");
      out.push_back(&*it);
    }
  }
  if (out.empty()) throw Error(what, session.source.path, "the session of this video has no episodes to export");
  return out;
}

// Every episode without one is named at once: one at a time, a session of a
// dozen had taken a dozen exports to find them.
void RequireInstructions(const std::vector<const Episode*>& episodes, const std::string& what) {
  std::vector<std::string> missing;
  for (const Episode* e : episodes)
    if (Trimmed(e->instruction).empty()) missing.push_back(e->id);  // "   " is no instruction either
  if (missing.empty()) return;
  std::string ids;
  for (size_t i = 0; i < missing.size() && i < 8; ++i) ids += (i ? ", " : "") + missing[i];
  if (missing.size() > 8) ids += " and " + std::to_string(missing.size() - 8) + " more";
  throw Error(what, ids,
              std::string(missing.size() == 1 ? "episode has" : "episodes have") +
                  " no instruction, which a language-conditioned policy trains on; set one (the studio's "
                  "Episodes tab, or egonav export --instruction TEXT for every episode without one)");
}

nlohmann::json ProvenanceJson(const Session& session, const Episode& episode, const nlohmann::json& export_options,
                              const geometry::CameraIntrinsics& image_camera) {
  // Everything but the bulky per-frame table.
  Session head;
  head.egonav_version = session.egonav_version;
  head.id = session.id;  // provenance names the session its labels came from
  head.source = session.source;
  head.camera = session.camera;
  head.extractor = session.extractor;
  head.matcher = session.matcher;
  head.vo = session.vo;
  head.motion = session.motion;
  head.mounting = session.mounting;
  head.gaze_off_path_median_deg = session.gaze_off_path_median_deg;
  nlohmann::json j = SessionToJson(head);
  j.erase("frames");
  j.erase("corrections");
  j.erase("episodes");
  j.erase("warnings");
  j.erase("schema_version");
  j["episode"] = {{"id", episode.id},
                  {"range", {episode.range.begin, episode.range.end}},
                  {"instruction", episode.instruction},
                  {"tags", episode.tags}};
  nlohmann::json prompts = nlohmann::json::array();
  for (const PromptSpan& p : episode.prompts)
    prompts.push_back({{"range", {p.range.begin, p.range.end}}, {"text", p.text}});
  j["episode"]["prompts"] = std::move(prompts);
  j["export"] = export_options;
  // How the output folder was treated and which other episodes went with this
  // one did not make it: an episode's file is the same bytes with or without
  // --overwrite, exported alone or with the whole session.
  j["export"].erase("overwrite");
  j["export"].erase("episode_ids");
  j["image_camera"] = geometry::CameraToJson(image_camera);
  return j;
}

}  // namespace egonav::dataset
