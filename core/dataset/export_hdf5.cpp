#include "core/dataset/export_hdf5.h"

#include <cmath>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/dataset/episodes.h"
#include "core/dataset/export_common.h"
#include "core/dataset/hdf5_io.h"
#include "core/util/json_io.h"

namespace egonav::dataset {
namespace fs = std::filesystem;
namespace {

constexpr const char* kWhat = "aloha export";

// What the re-read check compares against.
struct Written {
  std::vector<std::array<double, 2>> base_action;
  std::vector<std::pair<int64_t, cv::Mat>> probe_images;  // (sample, RGB image)
  int64_t samples = 0;
  std::vector<std::string> prompts;  // per sample
};

std::string ImagesPath(const std::string& camera) { return "/observations/images/" + camera; }

Written WriteEpisode(const fs::path& path, const Session& session, const Episode& episode,
                     const std::vector<EpisodeSample>& samples, const std::vector<motion::Action>& final_actions,
                     FrameCursor& cursor, const AlohaExportOptions& options, const Progress& progress,
                     int64_t& done, int64_t total) {
  h5::Quiet quiet;
  h5::File file = h5::File::Create(path);
  const hsize_t T = samples.size();
  const hsize_t H = options.image_height_px, W = options.image_width_px;
  Written written;
  written.samples = static_cast<int64_t>(T);

  // Low-dimensional datasets.
  std::vector<double> arms(T * kAlohaJointCount), zeros(T * kAlohaJointCount, 0.0), base(T * 2);
  std::vector<int64_t> source_frame(T);
  std::vector<double> t_s(T);
  std::vector<std::string> prompts(T);
  for (hsize_t i = 0; i < T; ++i) {
    for (int j = 0; j < kAlohaJointCount; ++j) arms[i * kAlohaJointCount + j] = options.arm_rest_qpos[j];
    motion::BaseCommand cmd = motion::ToBaseCommand(final_actions[samples[i].position],
                                                    session.motion.forward_speed_m_s, session.motion.turn_rate_rad_s);
    base[2 * i] = cmd.linear_m_s;
    base[2 * i + 1] = cmd.angular_rad_s;
    written.base_action.push_back({cmd.linear_m_s, cmd.angular_rad_s});
    source_frame[i] = samples[i].frame;
    t_s[i] = samples[i].t_s;
    prompts[i] = PromptAt(episode, samples[i].frame);
  }
  const std::vector<hsize_t> joints_shape{T, static_cast<hsize_t>(kAlohaJointCount)};
  file.WriteDataset("/observations/qpos", H5T_NATIVE_DOUBLE, joints_shape, arms.data());
  file.WriteDataset("/observations/qvel", H5T_NATIVE_DOUBLE, joints_shape, zeros.data());
  file.WriteDataset("/observations/effort", H5T_NATIVE_DOUBLE, joints_shape, zeros.data());
  file.WriteDataset("/action", H5T_NATIVE_DOUBLE, joints_shape, arms.data());
  file.WriteDataset("/base_action", H5T_NATIVE_DOUBLE, {T, 2}, base.data());
  file.WriteDataset("/egonav/source_frame", H5T_NATIVE_INT64, {T}, source_frame.data());
  file.WriteDataset("/egonav/t_s", H5T_NATIVE_DOUBLE, {T}, t_s.data());
  file.WriteStrings("/egonav/prompt", prompts);
  written.prompts = prompts;

  // Root attributes.
  file.SetBoolAttribute("sim", false);
  file.SetBoolAttribute("compress", false);
  file.SetStringAttribute("instruction", episode.instruction);
  file.SetStringAttribute("egonav_episode_id", episode.id);
  file.SetStringAttribute("egonav_source_video", session.source.path);
  file.SetInt64Attribute("egonav_frame_begin", episode.range.begin);
  file.SetInt64Attribute("egonav_frame_end", episode.range.end);
  file.SetDoubleAttribute("egonav_rate_hz", options.rate_hz);
  const geometry::CameraIntrinsics image_camera =
      CameraAfterCropResize(SourceCamera(session), options.image_width_px, options.image_height_px);
  file.SetStringAttribute("egonav_provenance", ProvenanceJson(session, episode, ToJson(options), image_camera).dump());

  // Images, one chunk per frame, written as they are decoded.
  {
    h5::Handle images = file.CreateDataset(ImagesPath(options.camera_name), H5T_STD_U8LE, {T, H, W, 3}, {1, H, W, 3},
                                           options.image_gzip_level);
    h5::Handle file_space(H5Dget_space(images), H5Sclose);
    const hsize_t one[4] = {1, H, W, 3};
    h5::Handle mem_space(H5Screate_simple(4, one, nullptr), H5Sclose);
    const std::set<int64_t> probes{0, static_cast<int64_t>(T) / 2, static_cast<int64_t>(T) - 1};
    for (hsize_t i = 0; i < T; ++i) {
      const video::VideoFrame& frame = cursor.At(samples[i].frame);
      cv::Mat bgr = CropResize(frame.image, options.image_width_px, options.image_height_px);
      cv::Mat rgb;
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      const hsize_t start[4] = {i, 0, 0, 0};
      file.Check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, one, nullptr),
                 "cannot select image " + std::to_string(i), 0);
      file.Check(H5Dwrite(images, H5T_NATIVE_UINT8, mem_space, file_space, H5P_DEFAULT, rgb.data),
                 "cannot write image " + std::to_string(i) + " (disk full?)", 0);
      if (probes.count(static_cast<int64_t>(i))) written.probe_images.emplace_back(i, rgb);
      progress.Update("hdf5", ++done, total);
    }
  }
  file.Close();
  return written;
}

void VerifyEpisode(const fs::path& path, const Episode& episode, const Written& written,
                   const AlohaExportOptions& options) {
  auto fail = [&](const std::string& problem) {
    throw Error(kWhat, path.string(), "check after writing failed: " + problem);
  };
  AlohaEpisode e = ReadAlohaEpisode(path, options.camera_name);
  if (e.num_samples != written.samples)
    fail("holds " + std::to_string(e.num_samples) + " samples, wrote " + std::to_string(written.samples));
  if (e.image_height != options.image_height_px || e.image_width != options.image_width_px || e.image_channels != 3)
    fail("image shape differs from " + std::to_string(options.image_height_px) + "x" +
         std::to_string(options.image_width_px) + "x3");
  if (e.sim || e.compressed) fail("attributes sim/compress are not False");
  if (e.image_gzip_level != options.image_gzip_level)
    fail("images are stored with gzip level " + std::to_string(e.image_gzip_level) + ", not " +
         std::to_string(options.image_gzip_level));
  if (e.instruction != episode.instruction) fail("instruction differs");
  if (e.egonav_episode_id != episode.id) fail("egonav_episode_id differs");
  if (e.prompts != written.prompts) fail("/egonav/prompt differs from the episode's prompts");
  if (e.base_action != written.base_action) fail("base_action differs from the labels");
  if (e.qpos_dim != kAlohaJointCount || e.action_dim != kAlohaJointCount) fail("qpos/action are not 14 wide");
  AlohaImageReader images(path, options.camera_name);
  for (const auto& [sample, expected] : written.probe_images) {
    cv::Mat got = images.Read(sample);
    if (got.size() != expected.size() || cv::norm(got, expected, cv::NORM_INF) != 0)
      fail("image " + std::to_string(sample) + " differs from what was written");
  }
}

}  // namespace

void AlohaExportOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw Error("aloha export options", "", "field '" + field + "' " + problem);
  };
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) fail("rate_hz", "must be > 0 Hz");
  if (image_width_px <= 0 || image_width_px > 8192) fail("image_width_px", "must be in 1..8192 pixels");
  if (image_height_px <= 0 || image_height_px > 8192) fail("image_height_px", "must be in 1..8192 pixels");
  if (image_gzip_level < 0 || image_gzip_level > 9)
    fail("image_gzip_level", "must be 0 (uncompressed) to 9");
  if (camera_name.empty() || camera_name.find('/') != std::string::npos)
    fail("camera_name", "must be a non-empty name without '/'");
  if (arm_rest_qpos.size() != kAlohaJointCount)
    fail("arm_rest_qpos", "must hold 14 values (2 arms x 6 joints + gripper), has " +
                              std::to_string(arm_rest_qpos.size()));
  for (double q : arm_rest_qpos)
    if (!std::isfinite(q)) fail("arm_rest_qpos", "must be finite");
}

// The fields of AlohaExportOptions, listed once for both JSON directions.
constexpr auto kAlohaFields = [](auto& o, auto&& field) {
  field("rate_hz", o.rate_hz);
  field("image_width_px", o.image_width_px);
  field("image_height_px", o.image_height_px);
  field("camera_name", o.camera_name);
  field("image_gzip_level", o.image_gzip_level);
  field("arm_rest_qpos", o.arm_rest_qpos);
  field("require_instruction", o.require_instruction);
  field("episode_ids", o.episode_ids);
  field("overwrite", o.overwrite);
};

nlohmann::json ToJson(const AlohaExportOptions& o) {
  return FieldsToJson(o, kAlohaFields);
}

AlohaExportOptions AlohaExportOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  return FieldsFromJson<AlohaExportOptions>(j, "aloha export options", where, kAlohaFields);
}

std::string AlohaFileName(const Session& session, const std::string& episode_id) {
  return "episode_" + std::to_string(FindEpisode(session, episode_id)) + ".hdf5";
}

std::vector<fs::path> ExportAloha(const Session& session, video::FrameSource& source, const fs::path& out_dir,
                                  const AlohaExportOptions& options, const Progress& progress) {
  options.Check();
  std::vector<const Episode*> episodes = SelectEpisodes(session, options.episode_ids, kWhat);
  if (options.require_instruction) RequireInstructions(episodes, kWhat);
  std::vector<std::vector<EpisodeSample>> plans;
  int64_t total = 0;
  for (const Episode* e : episodes) {
    plans.push_back(PlanSamples(session, *e, options.rate_hz));
    total += static_cast<int64_t>(plans.back().size());
  }
  const std::vector<motion::Action> final_actions = session.FinalActions();
  StagedOutput out(out_dir, options.overwrite, kWhat);
  FrameCursor cursor(source, source.Info().path.empty() ? session.source.path : source.Info().path);
  std::vector<fs::path> files;
  int64_t done = 0;
  progress.Update("hdf5", 0, total);
  for (size_t i = 0; i < episodes.size(); ++i) {
    // Numbered by the episode's place in the session, not in this selection:
    // exporting one episode again replaces its own file, not episode_0's.
    const std::string name = AlohaFileName(session, episodes[i]->id);
    const fs::path staged = out.StagedFile(name);
    Written written =
        WriteEpisode(staged, session, *episodes[i], plans[i], final_actions, cursor, options, progress, done, total);
    VerifyEpisode(staged, *episodes[i], written, options);
    files.push_back(out.out_dir() / name);
  }
  out.Commit();
  return files;
}

AlohaEpisode ReadAlohaEpisode(const fs::path& path, const std::string& camera) {
  h5::Quiet quiet;
  h5::File file = h5::File::Open(path, "aloha episode");
  AlohaEpisode e;
  e.path = path;
  std::vector<hsize_t> shape;
  std::vector<double> base = file.ReadDoubles("/base_action", &shape);
  if (shape.size() != 2 || shape[1] != 2) file.Fail("dataset '/base_action' must have shape (T, 2)");
  e.num_samples = static_cast<int64_t>(shape[0]);
  for (hsize_t i = 0; i < shape[0]; ++i) e.base_action.push_back({base[2 * i], base[2 * i + 1]});

  auto read_matrix = [&](const std::string& name, std::vector<double>& data, int& dim) {
    std::vector<hsize_t> s;
    data = file.ReadDoubles(name, &s);
    if (s.size() != 2) file.Fail("dataset '" + name + "' must have shape (T, n)");
    if (static_cast<int64_t>(s[0]) != e.num_samples)
      file.Fail("dataset '" + name + "' has " + std::to_string(s[0]) + " rows, '/base_action' " +
                std::to_string(e.num_samples) + ": every dataset must have one row per sample");
    dim = static_cast<int>(s[1]);
  };
  read_matrix("/observations/qpos", e.qpos, e.qpos_dim);
  read_matrix("/action", e.action, e.action_dim);
  // Not read, but checked where present: ACT-style loaders index them at a
  // random step, and a short one failed only there, mid-training.
  for (const std::string name : {"/observations/qvel", "/observations/effort"}) {
    if (!file.Exists(name)) continue;
    const std::vector<hsize_t> s = file.Shape(file.OpenDataset(name), name);
    if (s.size() != 2 || static_cast<int64_t>(s[0]) != e.num_samples)
      file.Fail("dataset '" + name + "' has " + (s.empty() ? std::string("no") : std::to_string(s[0])) +
                " rows, '/base_action' " + std::to_string(e.num_samples) +
                ": every dataset must have one row per sample");
  }

  e.sim = file.HasAttribute("sim") && file.ReadBoolAttribute("sim");
  e.compressed = file.HasAttribute("compress") && file.ReadBoolAttribute("compress");
  if (file.HasAttribute("instruction")) e.instruction = file.ReadStringAttribute("instruction");
  if (file.HasAttribute("egonav_episode_id")) e.egonav_episode_id = file.ReadStringAttribute("egonav_episode_id");
  if (file.HasAttribute("egonav_rate_hz")) e.egonav_rate_hz = file.ReadDoubleAttribute("egonav_rate_hz");
  if (file.Exists("/egonav/prompt")) {
    e.prompts = file.ReadStrings("/egonav/prompt");
    if (static_cast<int64_t>(e.prompts.size()) != e.num_samples)
      throw Error(kWhat, path.string(), "/egonav/prompt has " + std::to_string(e.prompts.size()) + " entries for " +
                                            std::to_string(e.num_samples) + " samples");
  }
  e.cameras = file.ListGroup("/observations/images");

  h5::Handle images = file.OpenDataset(ImagesPath(camera));
  std::vector<hsize_t> dims = file.Shape(images, ImagesPath(camera));
  e.image_gzip_level = file.GzipLevel(images);
  if (dims.empty() || static_cast<int64_t>(dims[0]) != e.num_samples)
    file.Fail("dataset '" + ImagesPath(camera) + "' must hold T = " + std::to_string(e.num_samples) + " images");
  if (!e.compressed) {
    if (dims.size() != 4) file.Fail("dataset '" + ImagesPath(camera) + "' must have shape (T, H, W, C)");
    e.image_height = static_cast<int>(dims[1]);
    e.image_width = static_cast<int>(dims[2]);
    e.image_channels = static_cast<int>(dims[3]);
  } else if (e.num_samples > 0) {
    images.Reset();
    cv::Mat first = ReadAlohaImage(path, 0, camera);
    e.image_height = first.rows;
    e.image_width = first.cols;
    e.image_channels = first.channels();
  }
  return e;
}

std::string ReadEgonavEpisodeId(const fs::path& path) {
  h5::Quiet quiet;
  h5::File file = h5::File::Open(path, "aloha episode");
  return file.HasAttribute("egonav_episode_id") ? file.ReadStringAttribute("egonav_episode_id") : "";
}

std::vector<double> AlohaArmPose(const fs::path& robot_episode) {
  h5::Quiet quiet;
  h5::File file = h5::File::Open(robot_episode, "aloha episode");
  std::vector<hsize_t> shape;
  const std::vector<double> qpos = file.ReadDoubles("/observations/qpos", &shape);
  if (shape.size() != 2 || shape[0] == 0 || shape[1] != kAlohaJointCount)
    file.Fail("dataset '/observations/qpos' must have a first row of 14 values (2 arms x 6 joints + gripper) to "
              "take the arms' pose from");
  for (size_t j = 0; j < kAlohaJointCount; ++j)
    if (!std::isfinite(qpos[j])) file.Fail("dataset '/observations/qpos' row 0 holds a non-finite value");
  return std::vector<double>(qpos.begin(), qpos.begin() + kAlohaJointCount);
}

// The open file and image dataset; the dataset's shape and type are checked once.
struct AlohaImageReader::Impl {
  h5::Quiet quiet;
  h5::File file;
  std::string name;
  h5::Handle images;
  std::vector<hsize_t> dims;
  size_t bytes = 1;  // one sample's

  Impl(const fs::path& path, const std::string& camera)
      : file(h5::File::Open(path, "aloha episode")), name(ImagesPath(camera)), images(file.OpenDataset(name)) {
    dims = file.Shape(images, name);
    if (dims.size() != 4 && dims.size() != 2) file.Fail("dataset '" + name + "' has an unexpected shape");
    // Other element types would be converted to bytes in silence (float 0..1 -> 0 or 1).
    h5::Handle type(H5Dget_type(images), H5Tclose);
    if (H5Tget_class(type) != H5T_INTEGER || H5Tget_size(type) != 1 || H5Tget_sign(type) != H5T_SGN_NONE)
      file.Fail("dataset '" + name + "' does not hold 8-bit images (uint8), which egonav reads");
    for (size_t k = 1; k < dims.size(); ++k) bytes *= dims[k];
  }
};

AlohaImageReader::AlohaImageReader(const fs::path& path, const std::string& camera)
    : impl_(std::make_unique<Impl>(path, camera)) {}

AlohaImageReader::~AlohaImageReader() = default;

int64_t AlohaImageReader::Samples() const { return static_cast<int64_t>(impl_->dims[0]); }

cv::Mat AlohaImageReader::Read(int64_t sample) {
  Impl& r = *impl_;
  if (sample < 0 || sample >= Samples())
    r.file.Fail("image " + std::to_string(sample) + " is out of range for '" + r.name + "'");
  h5::Handle file_space(H5Dget_space(r.images), H5Sclose);
  std::vector<hsize_t> start(r.dims.size(), 0), count = r.dims;
  start[0] = static_cast<hsize_t>(sample);
  count[0] = 1;
  r.file.Check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
               "cannot select image " + std::to_string(sample), 0);
  h5::Handle mem_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  buffer_.resize(r.bytes);
  r.file.Check(H5Dread(r.images, H5T_NATIVE_UINT8, mem_space, file_space, H5P_DEFAULT, buffer_.data()),
               "cannot read image " + std::to_string(sample) + " of '" + r.name + "'", 0);
  if (r.dims.size() == 4)
    return cv::Mat(static_cast<int>(r.dims[1]), static_cast<int>(r.dims[2]), CV_8UC(static_cast<int>(r.dims[3])),
                   buffer_.data())
        .clone();
  // compress=True: one zero-padded JPEG per row
  cv::Mat decoded = cv::imdecode(buffer_, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) r.file.Fail("image " + std::to_string(sample) + " of '" + r.name + "' is not a valid JPEG");
  return decoded;
}

cv::Mat ReadAlohaImage(const fs::path& path, int64_t sample, const std::string& camera) {
  return AlohaImageReader(path, camera).Read(sample);
}

}  // namespace egonav::dataset
