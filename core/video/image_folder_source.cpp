#include "core/video/image_folder_source.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"
#include "core/video/frame_convert.h"

namespace egonav::video::detail {
namespace {

namespace fs = std::filesystem;

bool IsImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff" || ext == ".webp";
}

// The name's time, for names that are timestamps: "1341847980.722988" or
// "frame_1341847980.722988" (seconds with a decimal point; after a prefix,
// Unix seconds of 9 digits or more), or whole Unix times in integer milli-,
// micro- or nanoseconds (13, 16 or 19 digits and nothing else, as ROS bag
// extractors write them). nullopt otherwise: "IMG_20240101_235959.990" is a
// time of day after a date, not seconds, and is sorted by name.
std::optional<double> TimestampName(const std::string& stem) {
  size_t begin = stem.size();
  while (begin > 0 && (std::isdigit(static_cast<unsigned char>(stem[begin - 1])) || stem[begin - 1] == '.')) --begin;
  const std::string digits = stem.substr(begin);
  if (const size_t point = digits.find('.'); point != std::string::npos) {
    if (begin != 0 && point < 9) return std::nullopt;
    double value = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
    return value;
  }
  if (begin != 0 || (digits.size() != 13 && digits.size() != 16 && digits.size() != 19)) return std::nullopt;
  long long whole = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), whole);
  if (ec != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  const double per_second = digits.size() == 13 ? 1e3 : digits.size() == 16 ? 1e6 : 1e9;
  // Whole seconds and the rest apart: a double keeps the fraction exact enough.
  const auto unit = static_cast<long long>(per_second);
  return static_cast<double>(whole / unit) + static_cast<double>(whole % unit) / per_second;
}

// Natural order of file names: runs of digits compare as numbers, the rest
// as text ("frame_9" < "frame_10"; "IMG_20240101_235959_990" <
// "IMG_20240102_000000_010", which the last number alone had put the other
// way round).
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Leading zeros aside, the longer run is the larger number.
      size_t ia = i, jb = j;
      while (ia + 1 < ie && a[ia] == '0') ++ia;
      while (jb + 1 < je && b[jb] == '0') ++jb;
      if (ie - ia != je - jb) return ie - ia < je - jb;
      if (int c = a.compare(ia, ie - ia, b, jb, je - jb); c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;  // "01" before "1": an order, whichever
      i = ie;
      j = je;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::vector<FolderEntry> ReadRgbTxt(const fs::path& dir) {
  fs::path list = dir / "rgb.txt";
  std::ifstream in(list);
  if (!in) throw Error("video", list.string(), "cannot be read");
  std::vector<FolderEntry> entries;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    FolderEntry e;
    std::string name;
    if (!(fields >> e.t_s >> name))
      throw Error("video", list.string() + ":" + std::to_string(line_no), "expected \"timestamp file\"");
    e.file = dir / name;
    entries.push_back(std::move(e));
  }
  std::stable_sort(entries.begin(), entries.end(),
                   [](const FolderEntry& a, const FolderEntry& b) { return a.t_s < b.t_s; });
  return entries;
}

class ImageFolderSource : public FrameSource {
 public:
  ImageFolderSource(const fs::path& dir, const VideoReadOptions& options, double folder_fps)
      : options_(options), entries_(ListImageFolder(dir, folder_fps)) {
    cv::Mat first = cv::imread(entries_.front().file.string(), cv::IMREAD_COLOR);
    if (first.empty()) throw Error("video", entries_.front().file.string(), "is not a readable image");
    size_ = first.size();
    delivered_ = DeliveredSize(size_.width, size_.height, 0, options_.resize_width_px);
    info_.path = dir.string();
    info_.is_image_folder = true;
    info_.source_width = size_.width;
    info_.source_height = size_.height;
    info_.width = delivered_.width;
    info_.height = delivered_.height;
    info_.frame_count_hint = static_cast<int64_t>(entries_.size());
    double span = entries_.back().t_s - entries_.front().t_s;
    info_.nominal_fps = entries_.size() > 1 && span > 0 ? (entries_.size() - 1) / span : folder_fps;
    info_.codec = "images";
    info_.times_from_folder_fps = entries_.front().numbered;
  }

  const VideoInfo& Info() const override { return info_; }

  std::optional<VideoFrame> Next() override {
    if (next_ >= entries_.size() || !warning_.empty()) return std::nullopt;
    const FolderEntry& e = entries_[next_];
    cv::Mat image = cv::imread(e.file.string(), options_.grayscale ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (image.empty() || image.size() != size_) {
      warning_ = "stopped at frame " + std::to_string(next_) + ": " + e.file.string() +
                 (image.empty() ? " is not a readable image" : " has a different size than the first image");
      return std::nullopt;
    }
    VideoFrame frame;
    frame.index = static_cast<int64_t>(next_++);
    frame.t_s = e.t_s;
    frame.image = ConvertFrame(image, 0, delivered_, options_);
    return frame;
  }

  bool Seek(int64_t index) override {
    if (index < 0 || index >= static_cast<int64_t>(entries_.size())) return false;
    next_ = static_cast<size_t>(index);
    return true;
  }

  int64_t IndexFrames(const Progress&) override { return static_cast<int64_t>(entries_.size()); }

  std::string EndWarning() const override { return warning_; }

 private:
  VideoReadOptions options_;
  std::vector<FolderEntry> entries_;
  VideoInfo info_;
  cv::Size size_, delivered_;
  size_t next_ = 0;
  std::string warning_;
};

}  // namespace

std::vector<FolderEntry> ListImageFolder(const fs::path& dir, double folder_fps) {
  if (fs::exists(dir / "rgb.txt")) {
    auto entries = ReadRgbTxt(dir);
    if (entries.empty()) throw Error("video", (dir / "rgb.txt").string(), "lists no image");
    if (entries.size() == 1)
      throw Error("video", (dir / "rgb.txt").string(), "lists one image; an image sequence needs at least two frames");
    return entries;
  }
  std::vector<fs::path> files;
  std::error_code ec;
  // Hidden files are not frames: macOS writes "._frame_0050.jpg" beside each
  // image copied to a foreign disk, and the first unreadable one ended the sequence.
  for (const auto& item : fs::directory_iterator(dir, ec))
    if (item.is_regular_file() && IsImageFile(item.path()) && item.path().filename().string()[0] != '.')
      files.push_back(item.path());
  if (ec) throw Error("video", dir.string(), "cannot be listed: " + ec.message());
  if (files.empty())
    throw Error("video", dir.string(), "is a folder without images (png, jpg, bmp, tif, webp) or rgb.txt");
  // One image is a stray file in the wrong folder, not a sequence to run VO on.
  if (files.size() == 1)
    throw Error("video", dir.string(),
                "holds one image (" + files.front().filename().string() +
                    "); an image sequence needs at least two frames");

  std::vector<FolderEntry> entries;
  std::vector<std::string> untimed;  // names that are no timestamp
  for (const auto& f : files) {
    auto t = TimestampName(f.stem().string());
    if (!t) untimed.push_back(f.filename().string());
    entries.push_back({f, t.value_or(0)});
  }
  // Timestamped frames beside a stray image (a cover.jpg): numbering them all
  // by the folder rate had thrown every timestamp away in silence.
  if (!untimed.empty() && untimed.size() < files.size()) {
    std::sort(untimed.begin(), untimed.end());
    std::string names;
    for (size_t i = 0; i < untimed.size() && i < 3; ++i) names += (i ? ", " : "") + untimed[i];
    if (untimed.size() > 3) names += ", ...";
    throw Error("video", dir.string(),
                "holds " + std::to_string(files.size() - untimed.size()) + " images named by their timestamps and " +
                    std::to_string(untimed.size()) + " that are not (" + names +
                    "): move those out of the folder, or name every frame by its time or number");
  }
  if (untimed.empty()) {
    std::sort(entries.begin(), entries.end(), [](const FolderEntry& a, const FolderEntry& b) { return a.t_s < b.t_s; });
    return entries;
  }
  if (!(folder_fps > 0)) throw Error("video", dir.string(), "numbered images need a frame rate > 0");
  std::sort(entries.begin(), entries.end(), [](const FolderEntry& a, const FolderEntry& b) {
    return NaturalLess(a.file.filename().string(), b.file.filename().string());
  });
  for (size_t i = 0; i < entries.size(); ++i) {
    entries[i].t_s = static_cast<double>(i) / folder_fps;
    entries[i].numbered = true;
  }
  return entries;
}

std::unique_ptr<FrameSource> OpenImageFolder(const fs::path& dir, const VideoReadOptions& options, double folder_fps) {
  return std::make_unique<ImageFolderSource>(dir, options, folder_fps);
}

}  // namespace egonav::video::detail
