// The VO feature log: what visual odometry measured at each measured frame
// (its keypoints, its matches to the keyframe and which of them the model kept),
// written while a video is processed so that a viewer can draw exactly what VO
// saw on every frame, while playing, without extracting features again.
//
// One file per session (`session.vo_features.bin` beside session.json). Each
// measured frame is one zlib-compressed record; an index of the records and a JSON
// footer (camera size, extractor, frame count) follow at the end, so a reader
// finds any frame with one read. Keypoints are stored in 1/8 pixel (VO
// resolution, images up to 8191 px wide); about 9 KB per frame with ORB
// 2000 (zlib takes off ~20 %: pixel coordinates are nearly random bits), so a
// 60 fps video measured at 30 Hz logs about 16 MB a minute.
// The file is written to a temporary name and renamed by Commit(): a cancelled
// or failed run leaves no log, never a truncated one.
//
// Byte layout (little-endian), for tools outside egonav:
//   header   "EGONAVFL", u32 version (1), u32 0
//   records  zlib streams, one per measured frame; inflated:
//              i64 frame, i64 keyframe (-1 none), u32 n_keypoints, u32 n_matches,
//              u8 flags (bit 0: inliers are the essential matrix's),
//              n_keypoints x (u16 x, u16 y) in 1/8 px,
//              n_matches x (u16 keyframe keypoint, u16 keypoint),
//              ceil(n_matches / 8) bytes of inlier bits, match j in bit j % 8 of byte j / 8
//   index    per record: i64 frame, u64 file offset, u32 stored bytes, u32 inflated bytes
//   footer   JSON object (video, frame_count, camera_width/height, extractor,
//            frame_stride, keypoints_total, matches_total, records)
//   trailer  u64 index offset, u64 record count, u64 footer bytes, "EGONAVIX"
//
//   FeatureLogWriter log("out/session.vo_features.bin");
//   odometry.SetMeasurementObserver([&](const MeasuredPair& m) { log.Append(m); });
//   ... odometry.Finish();
//   log.Commit({{"camera_width", 640}, ...});
//
//   FeatureLogReader reader("out/session.vo_features.bin");  // Error names the file
//   if (auto m = reader.Read(reader.MeasuredAtOrBefore(frame))) draw(m->keypoints_px);
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/types.hpp>

#include "core/features/features.h"

namespace egonav {
class AtomicFile;
}  // namespace egonav

namespace egonav::vo {

// What VO measured at one frame, against the keyframe of its interval.
struct MeasuredPair {
  int64_t frame = -1;
  int64_t keyframe = -1;                  // -1: the first frame (nothing to match against)
  std::vector<cv::Point2f> keypoints_px;  // this frame's, VO resolution
  // index0 into the keyframe's keypoints (its own MeasuredPair), index1 into keypoints_px.
  std::vector<features::Match> matches;
  std::vector<uint8_t> inlier;  // per match: 1 = kept by the model VO fitted last (E, else rotation)
  bool essential = false;       // the inliers are the essential matrix's (a translation was measured)
};

class FeatureLogWriter {
 public:
  explicit FeatureLogWriter(std::filesystem::path path);  // Error names the file if it cannot be made
  ~FeatureLogWriter();  // without Commit(): the temporary file is removed
  FeatureLogWriter(const FeatureLogWriter&) = delete;
  FeatureLogWriter& operator=(const FeatureLogWriter&) = delete;

  // Frames must come in increasing order. Keypoints beyond 65535 and matches
  // referring to them are not logged (no extractor here makes that many).
  void Append(const MeasuredPair& pair);
  // Writes the index and `footer` (any JSON object; "records" is added), fsyncs, renames.
  void Commit(nlohmann::json footer);
  int64_t RecordCount() const { return static_cast<int64_t>(index_.size()); }
  uint64_t BytesWritten() const { return offset_; }

 private:
  struct Entry {
    int64_t frame;
    uint64_t offset;
    uint32_t stored_bytes, raw_bytes;
  };
  std::unique_ptr<AtomicFile> file_;  // the temporary file being written
  std::ofstream out_;
  std::vector<Entry> index_;
  uint64_t offset_ = 0;
  std::vector<uint8_t> raw_, packed_;  // reused buffers
};

class FeatureLogReader {
 public:
  explicit FeatureLogReader(const std::filesystem::path& path);  // Error names the file and the problem
  const nlohmann::json& Footer() const { return footer_; }
  const std::filesystem::path& Path() const { return path_; }
  // The record of `frame`, or nullopt when VO did not measure that frame.
  // Thread-safe. Error names the file when a record is damaged.
  std::optional<MeasuredPair> Read(int64_t frame) const;
  // The last measured frame at or before `frame` (-1 if none).
  int64_t MeasuredAtOrBefore(int64_t frame) const;
  size_t RecordCount() const { return frames_.size(); }

 private:
  void ReadIndex(const std::vector<uint8_t>& tail, uint64_t count, uint64_t index_offset);
  std::filesystem::path path_;
  nlohmann::json footer_;
  std::vector<int64_t> frames_;  // sorted
  std::vector<uint64_t> offsets_;
  std::vector<uint32_t> stored_bytes_, raw_bytes_;
  mutable std::mutex mu_;
  mutable std::ifstream in_;
};

}  // namespace egonav::vo
