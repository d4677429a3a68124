#include "core/pipeline/inspect.h"

#include <opencv2/imgcodecs.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/npy.h"
#ifdef EGONAV_HAVE_TORCH
#include "core/features/learned/learned_features.h"
#endif

namespace egonav::pipeline {
namespace fs = std::filesystem;

cv::Mat ReadGrayImage(const fs::path& path) {
  if (!fs::exists(path)) throw Error("image", path.string(), "file does not exist");
  cv::Mat gray = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (gray.empty()) throw Error("image", path.string(), "cannot be decoded as an image");
  return gray;
}

namespace {

void WriteFeatureArrays(const features::Features& f, const fs::path& dir, const std::string& suffix) {
  const int64_t n = static_cast<int64_t>(f.size());
  std::vector<float> xy;
  xy.reserve(2 * n);
  for (const cv::Point2f& p : f.keypoints_px) xy.insert(xy.end(), {p.x, p.y});
  WriteNpy(dir / ("keypoints" + suffix + ".npy"), MakeNpy(xy, {n, 2}));
  WriteNpy(dir / ("scores" + suffix + ".npy"), MakeNpy(f.scores, {n}));
  const int64_t d = f.descriptors.cols;  // kept by extractors for no keypoints too: shape (0, 32) for ORB
  if (f.type == features::DescriptorType::kBinary) {
    std::vector<uint8_t> values;
    for (int r = 0; r < f.descriptors.rows; ++r)
      values.insert(values.end(), f.descriptors.ptr<uint8_t>(r), f.descriptors.ptr<uint8_t>(r) + d);
    WriteNpy(dir / ("descriptors" + suffix + ".npy"), MakeNpy(values, {n, d}));
  } else {
    std::vector<float> values;
    for (int r = 0; r < f.descriptors.rows; ++r)
      values.insert(values.end(), f.descriptors.ptr<float>(r), f.descriptors.ptr<float>(r) + d);
    WriteNpy(dir / ("descriptors" + suffix + ".npy"), MakeNpy(values, {n, d}));
  }
}

void WriteMatchArrays(const std::vector<features::Match>& matches, size_t n0, const fs::path& dir) {
  std::vector<int64_t> pairs;
  std::vector<float> scores;
  std::vector<int64_t> matches0(n0, -1);
  for (const features::Match& m : matches) {
    pairs.insert(pairs.end(), {m.index0, m.index1});
    scores.push_back(m.score);
    matches0[m.index0] = m.index1;
  }
  const int64_t m = static_cast<int64_t>(matches.size());
  WriteNpy(dir / "matches.npy", MakeNpy(pairs, {m, 2}));
  WriteNpy(dir / "match_scores.npy", MakeNpy(scores, {m}));
  WriteNpy(dir / "matches0.npy", MakeNpy(matches0, {static_cast<int64_t>(n0)}));
}

// The arrays either command writes (the header's list).
std::vector<fs::path> EarlierArrays(const fs::path& dir) {
  static const char* const kNames[] = {"keypoints", "keypoints0", "keypoints1", "scores", "scores0", "scores1",
                                       "descriptors", "descriptors0", "descriptors1", "matches", "match_scores",
                                       "matches0", "log_assignment", "rows0", "cols1"};
  std::vector<fs::path> found;
  for (const char* name : kNames) {
    const fs::path file = dir / (std::string(name) + ".npy");
    std::error_code ec;
    if (fs::exists(file, ec)) found.push_back(file);
  }
  return found;
}

void RefuseEarlierArrays(const fs::path& dir, bool overwrite) {
  const std::vector<fs::path> earlier = EarlierArrays(dir);
  if (!overwrite && !earlier.empty())
    throw Error("output", dir.string(), "already holds " + earlier.front().filename().string() +
                                            " from an earlier run (use --overwrite to replace that run)");
}

// Called once the new arrays are computed: an earlier run's arrays all go,
// so the folder never mixes two runs (a match's arrays beside new features).
void RemoveEarlierArrays(const fs::path& dir) {
  for (const fs::path& file : EarlierArrays(dir)) {
    std::error_code ec;
    fs::remove(file, ec);
    if (ec) throw Error("output", file.string(), "cannot remove the earlier run's array: " + ec.message());
  }
}

}  // namespace

nlohmann::json WriteFeatures(const ProcessOptions& options, const fs::path& image, const fs::path& out_dir,
                             bool overwrite) {
  RefuseEarlierArrays(out_dir, overwrite);
  cv::Mat gray = ReadGrayImage(image);
  auto extractor = CreateExtractor(options);
  features::Features f = extractor->Extract(gray);
  EnsureWritableDirectory(out_dir, "output");
  RemoveEarlierArrays(out_dir);
  WriteFeatureArrays(f, out_dir, "");
  return {{"image", image.string()}, {"extractor", extractor->Name()}, {"keypoints", f.size()},
          {"output", out_dir.string()}};
}

nlohmann::json WriteMatches(const ProcessOptions& options, const fs::path& image0, const fs::path& image1,
                            const fs::path& out_dir, bool overwrite) {
  RefuseEarlierArrays(out_dir, overwrite);
  cv::Mat gray0 = ReadGrayImage(image0), gray1 = ReadGrayImage(image1);
  auto extractor = CreateExtractor(options);
  auto matcher = CreateMatcher(options);
  features::Features f0 = extractor->Extract(gray0), f1 = extractor->Extract(gray1);
  EnsureWritableDirectory(out_dir, "output");
  RemoveEarlierArrays(out_dir);
  WriteFeatureArrays(f0, out_dir, "0");
  WriteFeatureArrays(f1, out_dir, "1");
  std::vector<features::Match> matches;
  nlohmann::json summary = {{"images", {image0.string(), image1.string()}},
                            {"extractor", extractor->Name()},
                            {"matcher", matcher->Name()},
                            {"keypoints", {f0.size(), f1.size()}}};
#ifdef EGONAV_HAVE_TORCH
  if (auto* lightglue = dynamic_cast<features::LightGlue*>(matcher.get())) {
    features::LightGlueResult r = lightglue->Run(f0, f1);
    matches = r.matches;
    const cv::Mat& la = r.log_assignment;
    std::vector<float> values;
    for (int i = 0; i < la.rows; ++i) values.insert(values.end(), la.ptr<float>(i), la.ptr<float>(i) + la.cols);
    WriteNpy(out_dir / "log_assignment.npy", MakeNpy(values, {la.rows, la.cols}));
    std::vector<int64_t> rows0(r.rows0.begin(), r.rows0.end()), cols1(r.cols1.begin(), r.cols1.end());
    WriteNpy(out_dir / "rows0.npy", MakeNpy(rows0, {static_cast<int64_t>(rows0.size())}));
    WriteNpy(out_dir / "cols1.npy", MakeNpy(cols1, {static_cast<int64_t>(cols1.size())}));
    summary["stop_layer"] = r.stop_layer;
  }
#endif
  if (matches.empty() && summary.find("stop_layer") == summary.end()) matches = matcher->MatchFeatures(f0, f1);
  WriteMatchArrays(matches, f0.size(), out_dir);
  summary["matches"] = matches.size();
  summary["output"] = out_dir.string();
  return summary;
}

}  // namespace egonav::pipeline
