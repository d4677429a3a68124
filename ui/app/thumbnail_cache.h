// Small decoded frames for the thumbnail strip above the timeline, made on a
// background thread with its own FrameSource at thumbnail size and kept in an
// LRU. The strip asks for the frames it shows (a grid of frame indices that
// depends on the zoom); the worker decodes missing ones in ascending order so
// one forward pass serves a whole strip.
//
//   ThumbnailCache thumbs(session.source.path, {});
//   thumbs.Request({0, 64, 128, 192});
//   if (auto img = thumbs.Get(64)) upload(*img);      // non-blocking, BGR
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>

namespace egonav::ui {

struct ThumbnailOptions {
  int width_px = 112;             // thumbnail width; height follows the video's aspect ratio
  size_t capacity = 2048;         // thumbnails kept (~45 MB at 112x63 BGR)
  std::function<void()> on_ready;  // called on the worker thread after each new thumbnail
};

class ThumbnailCache {
 public:
  // Opens the video on the worker thread; errors are reported by LastError().
  ThumbnailCache(const std::filesystem::path& video, const ThumbnailOptions& options = {});
  ~ThumbnailCache();
  ThumbnailCache(const ThumbnailCache&) = delete;
  ThumbnailCache& operator=(const ThumbnailCache&) = delete;

  // Replaces the wanted set (any order). Cheap when unchanged.
  void Request(std::vector<int64_t> frames);
  // The thumbnail if decoded, else null.
  std::shared_ptr<const cv::Mat> Get(int64_t frame) const;
  // Blocks until every requested frame is decoded (or past the end), an error,
  // or the timeout; true when all are there.
  bool WaitForRequested(double timeout_s) const;
  int64_t decoded() const;
  std::string LastError() const;

 private:
  void Run();

  std::filesystem::path video_;
  ThumbnailOptions options_;
  mutable std::mutex mu_;
  mutable std::condition_variable wake_, done_;
  std::vector<int64_t> wanted_;  // sorted, unique
  uint64_t wanted_serial_ = 0;
  int64_t end_index_ = -1;       // first index past the end, once known
  std::list<int64_t> lru_;
  struct Entry {
    std::shared_ptr<const cv::Mat> image;
    std::list<int64_t>::iterator lru_it;
  };
  mutable std::unordered_map<int64_t, Entry> thumbs_;
  int64_t decoded_ = 0;
  std::string error_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace egonav::ui
