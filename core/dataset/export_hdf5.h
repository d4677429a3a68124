// Episodes as Mobile ALOHA / AgileX CobotMagic HDF5 files, the format the
// robot's own episodes are recorded in, so human-derived and robot-collected
// episodes can be mixed for co-training (SPEC §5). One file per episode,
// `episode_<i>.hdf5` with i the episode's place in the session (0, 1, ...; an
// export of some episodes keeps their numbers):
//
//   /observations/images/cam_high  (T, 480, 640, 3) uint8, RGB, chunked one frame per chunk,
//                                  gzip-compressed per chunk (image_gzip_level; h5py and
//                                  HDF5 builds with zlib, the usual ones, decompress it on read)
//   /observations/qpos             (T, 14) float64   arm joint positions, rad (grippers: normalised)
//   /observations/qvel             (T, 14) float64   arm joint velocities, rad/s
//   /observations/effort           (T, 14) float64   zeros
//   /action                        (T, 14) float64   arm joint targets
//   /base_action                   (T, 2)  float64   [linear m/s, angular rad/s], + angular = left
//   /egonav/source_frame           (T,)    int64     source-video frame of each sample
//   /egonav/t_s                    (T,)    float64   source timestamp of each sample, seconds
//   /egonav/prompt                 (T,)    string    the prompt in effect at each sample
//                                                    (dataset::PromptAt: a range prompt, else
//                                                    the instruction), vlen UTF-8
//   root attributes: sim = False, compress = False (HDF5 enum bools as h5py writes them;
//   compress = True would mean JPEG bytes per row, act-plus-plus's own scheme, which gzip is not),
//   instruction (UTF-8 string), egonav_provenance (JSON: video, frame range,
//   options), egonav_episode_id, egonav_source_video, egonav_frame_begin/end,
//   egonav_rate_hz.
//
// The arms do not move in these episodes: qpos and action hold
// `arm_rest_qpos` on every sample (default all zeros, the joint zero pose of
// the 2 x (6 joints + gripper) layout [left 0..6, right 7..13]), qvel and
// effort are zeros. base_action comes from the final labels (corrections
// win) through motion::ToBaseCommand with the session's
// motion.forward_speed_m_s and motion.turn_rate_rad_s.
//
// Resampling: to `rate_hz` (default 30 Hz, the robot's camera rate) by
// nearest frame, see PlanSamples (export_common.h). Images: centre crop to 4:3
// then resize to 640x480 (CropResize), converted to RGB as recorded by the robot.
// Frames are decoded sequentially from the FrameSource passed in.
//
// Every file is re-read after writing (shapes, base_action values,
// instruction, sim flag, the first/middle/last image) before it is committed;
// a mismatch throws. Writing follows the StagedOutput policy (export_common.h).
// The HDF5 C library is not thread-safe here: one export at a time per process.
//
//   auto source = video::OpenFrameSource(session.source.path);
//   std::vector<fs::path> files = ExportAloha(session, *source, "out/aloha", {}, progress);
//   AlohaEpisode e = ReadAlohaEpisode(files[0]);   // also reads robot-collected episodes
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/dataset/session.h"
#include "core/util/progress.h"
#include "core/video/frame_source.h"

namespace egonav::dataset {

inline constexpr int kAlohaJointCount = 14;  // 2 arms x (6 joints + 1 gripper)

struct AlohaExportOptions {
  double rate_hz = 30.0;               // output sample rate, Hz (> 0)
  int image_width_px = 640;            // output image size, pixels
  int image_height_px = 480;
  std::string camera_name = "cam_high";  // dataset under /observations/images
  // Pose the arms hold, 14 values [left 6 joints rad, left gripper, right 6 joints rad, right gripper].
  std::vector<double> arm_rest_qpos = std::vector<double>(kAlohaJointCount, 0.0);
  // Deflate level of the image dataset, 0 (stored as is) to 9. Level 1 takes
  // most of what gzip gains on video frames for half the time of level 6
  // (scripts/bench.sh, "HDF5 export"): raw, a 10-minute walk at 30 Hz is ~16 GB.
  int image_gzip_level = 1;
  bool require_instruction = true;     // an episode without an instruction is an error
  std::vector<std::string> episode_ids;  // episodes to export, in this order; empty = all
  bool overwrite = false;              // replace files in a non-empty output directory

  void Check() const;  // throws Error naming the field
};
nlohmann::json ToJson(const AlohaExportOptions& options);
AlohaExportOptions AlohaExportOptionsFromJson(const nlohmann::json& j, const std::string& where);

// Writes one file per selected episode into `out_dir`; returns the paths.
// Throws Error (bad input, unwritable output, failed check) or Cancelled;
// then nothing is left in out_dir (see StagedOutput).
std::vector<std::filesystem::path> ExportAloha(const Session& session, video::FrameSource& source,
                                               const std::filesystem::path& out_dir,
                                               const AlohaExportOptions& options = {},
                                               const Progress& progress = {});

// "episode_<i>.hdf5", i the episode's place in the session (the ALOHA
// loaders' numbering); throws Error for an id the session does not have.
std::string AlohaFileName(const Session& session, const std::string& episode_id);

// What a reader needs of an ALOHA episode file (robot-collected or ours).
struct AlohaEpisode {
  std::filesystem::path path;
  int64_t num_samples = 0;            // T
  std::vector<std::string> cameras;   // datasets under /observations/images
  // Shape of the images of the requested camera: (T, height, width, channels);
  // for compress=True files (JPEG per frame) the size of the first decoded image.
  int image_height = 0, image_width = 0, image_channels = 0;
  bool compressed = false;            // root attribute compress
  int image_gzip_level = 0;           // deflate level of the camera's image dataset, 0 = none
  bool sim = false;                   // root attribute sim
  std::string instruction;            // root attribute instruction ("" when absent)
  std::string egonav_episode_id;      // root attribute egonav_episode_id: egonav's exports only, else ""
  double egonav_rate_hz = 0;          // root attribute egonav_rate_hz: egonav's exports only, else 0
  // /egonav/prompt: the language prompt in effect at each sample (egonav's
  // exports only, else empty).
  std::vector<std::string> prompts;
  std::vector<std::array<double, 2>> base_action;  // (T, 2) [linear m/s, angular rad/s]
  std::vector<double> qpos;           // (T, qpos_dim) row-major
  int qpos_dim = 0;
  std::vector<double> action;         // (T, action_dim) row-major
  int action_dim = 0;
};

// The root attribute egonav_episode_id of an HDF5 file: the episode an egonav
// export wrote into it, "" for a file egonav did not write (a robot's).
// Throws Error when the file cannot be opened as HDF5.
std::string ReadEgonavEpisodeId(const std::filesystem::path& path);

// The arms' pose at a robot episode's first sample (/observations/qpos row 0),
// for AlohaExportOptions::arm_rest_qpos; throws Error unless it is 14 wide.
std::vector<double> AlohaArmPose(const std::filesystem::path& robot_episode);

// Throws Error naming the file and the missing or malformed dataset/attribute.
// /base_action, /action, /observations/qpos and the camera's images are required.
AlohaEpisode ReadAlohaEpisode(const std::filesystem::path& path, const std::string& camera = "cam_high");
// Image `sample` of `camera` as an RGB (or as stored) 8-bit cv::Mat; decodes JPEG for compress=True files.
cv::Mat ReadAlohaImage(const std::filesystem::path& path, int64_t sample, const std::string& camera = "cam_high");

// The images of one camera of an episode file, read one by one with the file
// kept open (ReadAlohaImage opens it for each image: `egonav episodes` on a 900-image
// export took 19.0 s that way, 6.8 s with the file kept open, 2 busy cores).
// Throws Error naming the file when it, the dataset, a sample or a JPEG is unusable.
class AlohaImageReader {
 public:
  AlohaImageReader(const std::filesystem::path& path, const std::string& camera = "cam_high");
  ~AlohaImageReader();
  int64_t Samples() const;
  cv::Mat Read(int64_t sample);  // as ReadAlohaImage

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<uint8_t> buffer_;  // one sample's bytes, reused
};

}  // namespace egonav::dataset
