#include "core/dataset/export_folder.h"

#include <cmath>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/dataset/actions_csv.h"
#include "core/dataset/export_common.h"
#include "core/util/atomic_file.h"
#include "core/util/json_io.h"

namespace egonav::dataset {
namespace fs = std::filesystem;
namespace {

constexpr const char* kWhat = "folder export";

std::string FrameName(int64_t sample) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06lld.jpg", static_cast<long long>(sample));
  return buf;
}

cv::Mat Prepare(const cv::Mat& image, const FolderExportOptions& o) {
  if (o.image_width_px > 0 && o.image_height_px > 0) return CropResize(image, o.image_width_px, o.image_height_px);
  cv::Mat color = image;
  if (image.channels() == 1) cv::cvtColor(image, color, cv::COLOR_GRAY2BGR);
  if (o.image_width_px <= 0 || o.image_width_px == color.cols) return color;
  const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(color.rows) * o.image_width_px / color.cols)));
  cv::Mat out;
  cv::resize(color, out, cv::Size(o.image_width_px, height), 0, 0,
             o.image_width_px < color.cols ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

// First sample whose source frame is >= frame (samples are sorted by frame).
int64_t SampleAt(const std::vector<EpisodeSample>& samples, int64_t frame) {
  auto it = std::lower_bound(samples.begin(), samples.end(), frame,
                             [](const EpisodeSample& s, int64_t f) { return s.frame < f; });
  return static_cast<int64_t>(it - samples.begin());
}

void Verify(const fs::path& dir, const std::vector<ActionRow>& rows, const cv::Size& image_size) {
  auto fail = [&](const std::string& problem) {
    throw Error(kWhat, dir.string(), "check after writing failed: " + problem);
  };
  std::vector<ActionRow> back = ReadActionsCsv(dir / "actions.csv");
  if (back.size() != rows.size()) fail("actions.csv holds " + std::to_string(back.size()) + " rows");
  for (size_t i = 0; i < rows.size(); ++i)
    if (back[i].frame != rows[i].frame || !(back[i].action == rows[i].action) || back[i].source != rows[i].source ||
        std::abs(back[i].linear_m_s - rows[i].linear_m_s) > 1e-9 ||
        std::abs(back[i].angular_rad_s - rows[i].angular_rad_s) > 1e-9)
      fail("actions.csv row " + std::to_string(i) + " differs from the labels");
  nlohmann::json meta = ReadJsonFile(dir / "episode.json", kWhat);
  if (meta.value("num_samples", int64_t{-1}) != static_cast<int64_t>(rows.size())) fail("episode.json num_samples");
  size_t jpgs = 0;
  for (const auto& entry : fs::directory_iterator(dir / "frames"))
    if (entry.path().extension() == ".jpg") ++jpgs;
  if (jpgs != rows.size()) fail("frames/ holds " + std::to_string(jpgs) + " JPEGs for " + std::to_string(rows.size()) + " samples");
  for (int64_t sample : {int64_t{0}, static_cast<int64_t>(rows.size()) - 1}) {
    cv::Mat image = cv::imread((dir / "frames" / FrameName(sample)).string(), cv::IMREAD_COLOR);
    if (image.empty() || image.size() != image_size) fail("frames/" + FrameName(sample) + " does not decode to the written size");
  }
}

fs::path WriteEpisode(const fs::path& dir, const Session& session, const Episode& episode,
                      const std::vector<EpisodeSample>& samples, const std::vector<motion::Action>& actions,
                      const std::vector<LabelSource>& sources, FrameCursor& cursor, const FolderExportOptions& options,
                      const Progress& progress, int64_t& done, int64_t total) {
  fs::create_directories(dir / "frames");
  const std::vector<int> jpeg_params{cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality};
  std::vector<ActionRow> rows;
  cv::Size image_size;
  const double t0 = samples.front().t_s;
  for (size_t i = 0; i < samples.size(); ++i) {
    const EpisodeSample& s = samples[i];
    cv::Mat image = Prepare(cursor.At(s.frame).image, options);
    image_size = image.size();
    std::vector<uint8_t> jpeg;
    if (!cv::imencode(".jpg", image, jpeg, jpeg_params)) throw Error(kWhat, dir.string(), "JPEG encoding failed");
    WriteFileAtomic(dir / "frames" / FrameName(static_cast<int64_t>(i)),
                    std::string_view(reinterpret_cast<const char*>(jpeg.data()), jpeg.size()));
    ActionRow row;
    row.frame = static_cast<int64_t>(i);
    row.t_s = options.rate_hz > 0 ? static_cast<double>(i) / options.rate_hz : s.t_s - t0;
    row.action = actions[s.position];
    motion::BaseCommand cmd =
        motion::ToBaseCommand(row.action, session.motion.forward_speed_m_s, session.motion.turn_rate_rad_s);
    row.linear_m_s = cmd.linear_m_s;
    row.angular_rad_s = cmd.angular_rad_s;
    row.source = ToString(sources[s.position]);
    rows.push_back(std::move(row));
    progress.Update("folder", ++done, total);
  }
  WriteActionsCsv(dir / "actions.csv", rows);
  // The camera of the frames as written (Prepare's crop or resize of the source's).
  const bool cropped = options.image_width_px > 0 && options.image_height_px > 0;
  const geometry::CameraIntrinsics image_camera =
      cropped ? CameraAfterCropResize(SourceCamera(session), image_size.width, image_size.height)
              : SourceCamera(session).Scaled(image_size.width, image_size.height);

  nlohmann::json prompts = nlohmann::json::array();
  for (const PromptSpan& p : episode.prompts)
    prompts.push_back({{"text", p.text},
                       {"range", {p.range.begin, p.range.end}},
                       {"sample_range", {SampleAt(samples, p.range.begin), SampleAt(samples, p.range.end)}}});
  nlohmann::json source_frame = nlohmann::json::array(), source_t = nlohmann::json::array();
  for (const EpisodeSample& s : samples) {
    source_frame.push_back(s.frame);
    source_t.push_back(s.t_s);
  }
  nlohmann::json meta = {
      {"format", "egonav-folder"},
      {"format_version", kFolderFormatVersion},
      {"episode",
       {{"id", episode.id},
        {"range", {episode.range.begin, episode.range.end}},
        {"instruction", episode.instruction},
        {"tags", episode.tags},
        {"prompts", std::move(prompts)}}},
      {"rate_hz", options.rate_hz},
      {"num_samples", samples.size()},
      {"image",
       {{"width", image_size.width},
        {"height", image_size.height},
        {"format", "jpg"},
        {"camera", geometry::CameraToJson(image_camera)}}},
      {"samples", {{"source_frame", std::move(source_frame)}, {"source_t_s", std::move(source_t)}}},
      {"robot",
       {{"forward_speed_m_s", session.motion.forward_speed_m_s}, {"turn_rate_rad_s", session.motion.turn_rate_rad_s}}},
      {"provenance", ProvenanceJson(session, episode, ToJson(options), image_camera)},
  };
  WriteJsonFile(dir / "episode.json", meta);
  Verify(dir, rows, image_size);
  return dir;
}

}  // namespace

void FolderExportOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw Error("folder export options", "", "field '" + field + "' " + problem);
  };
  if (!(rate_hz >= 0) || !std::isfinite(rate_hz)) fail("rate_hz", "must be >= 0 Hz (0 = every frame)");
  if (image_width_px < 0 || image_width_px > 8192) fail("image_width_px", "must be in 0..8192 pixels");
  if (image_height_px < 0 || image_height_px > 8192) fail("image_height_px", "must be in 0..8192 pixels");
  if (image_height_px > 0 && image_width_px == 0) fail("image_height_px", "needs image_width_px as well");
  if (jpeg_quality < 1 || jpeg_quality > 100) fail("jpeg_quality", "must be in 1..100");
}

// The fields of FolderExportOptions, listed once for both JSON directions.
constexpr auto kFolderFields = [](auto& o, auto&& field) {
  field("rate_hz", o.rate_hz);
  field("image_width_px", o.image_width_px);
  field("image_height_px", o.image_height_px);
  field("jpeg_quality", o.jpeg_quality);
  field("episode_ids", o.episode_ids);
  field("overwrite", o.overwrite);
  field("require_instruction", o.require_instruction);
};

nlohmann::json ToJson(const FolderExportOptions& o) {
  return FieldsToJson(o, kFolderFields);
}

FolderExportOptions FolderExportOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<FolderExportOptions>(j, "folder export options", where, kFolderFields);
}

std::vector<fs::path> ExportFolder(const Session& session, video::FrameSource& source, const fs::path& out_dir,
                                   const FolderExportOptions& options, const Progress& progress) {
  options.Check();
  std::vector<const Episode*> episodes = SelectEpisodes(session, options.episode_ids, kWhat);
  if (options.require_instruction) RequireInstructions(episodes, kWhat);
  std::vector<std::vector<EpisodeSample>> plans;
  int64_t total = 0;
  for (const Episode* e : episodes) {
    if (e->id.find('/') != std::string::npos || e->id == "." || e->id == "..")
      throw Error(kWhat, e->id, "episode id cannot be used as a folder name");
    plans.push_back(PlanSamples(session, *e, options.rate_hz));
    total += static_cast<int64_t>(plans.back().size());
  }
  const std::vector<motion::Action> actions = session.FinalActions();
  const std::vector<LabelSource> sources = session.FinalSources();
  StagedOutput out(out_dir, options.overwrite, kWhat);
  FrameCursor cursor(source, source.Info().path.empty() ? session.source.path : source.Info().path);
  std::vector<fs::path> dirs;
  int64_t done = 0;
  progress.Update("folder", 0, total);
  for (size_t i = 0; i < episodes.size(); ++i) {
    WriteEpisode(out.staging() / episodes[i]->id, session, *episodes[i], plans[i], actions, sources, cursor, options,
                 progress, done, total);
    dirs.push_back(out.out_dir() / episodes[i]->id);
  }
  out.Commit();
  return dirs;
}

}  // namespace egonav::dataset
