// SuperPoint (DeTone et al. 2018, the magicleap SuperGluePretrainedNetwork
// code) and LightGlue (Lindenberger et al. 2023, cvg/LightGlue) as native
// libtorch ports that reproduce the reference PyTorch numbers. No torch type
// appears here: inputs and outputs are OpenCV matrices and plain structs.
//
//   SuperPointOptions sp;                       // weights: DefaultWeightsDir()/superpoint_v1.pth
//   sp.max_keypoints = 1024;
//   auto extractor = CreateSuperPoint(sp);      // throws egonav::Error for missing/bad weights
//   auto matcher = CreateLightGlue({});         // DefaultWeightsDir()/superpoint_lightglue.pth
//   Features a = extractor->Extract(gray0), b = extractor->Extract(gray1);
//   std::vector<Match> m = matcher->MatchFeatures(a, b);
//
// Weights are the user's own downloads (not shipped, see README in this folder):
//   superpoint_v1.pth        github.com/magicleap/SuperGluePretrainedNetwork, models/weights/
//                            (Magic Leap licence: academic / non-commercial research use only)
//   superpoint_lightglue.pth github.com/cvg/LightGlue/releases/download/v0.1_arxiv/
//                            (Apache-2.0 code; the weights are trained on SuperPoint features,
//                            so SuperPoint's non-commercial terms apply in practice)
// Any torch.save file (zip or legacy format) holding a dict or OrderedDict of
// tensors with the reference key names loads; LightGlue's older key names
// (self_attn.{i}.*, cross_attn.{i}.*) are renamed to transformers.{i}.*.
//
// Threads: the constructors call at::set_num_threads(torch_threads) (process
// wide) and, once per process, set glibc's malloc so large buffers stay mapped
// (M_MMAP_MAX 0, M_TRIM_THRESHOLD 2 GiB): without that every frame pays for
// fresh pages (1.4 s instead of 0.2 s per 480x640 frame).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/features/features.h"
#include "core/features/learned/state_dict.h"
#include "core/util/error.h"

namespace egonav::features {

// $EGONAV_WEIGHTS if set, else $XDG_DATA_HOME/egonav/weights, else
// ~/.local/share/egonav/weights. Not created here.
std::filesystem::path DefaultWeightsDir();

struct SuperPointOptions {
  std::string weights_path;          // empty: DefaultWeightsDir() / "superpoint_v1.pth"
  int nms_radius_px = 4;             // non-maximum suppression radius, network-input pixels (>= 0)
  float keypoint_threshold = 0.005f; // minimum detector probability in (0, 1)
  int max_keypoints = 2048;          // keep the best N by score; -1 keeps all (raster order)
  int remove_borders_px = 4;         // drop keypoints closer than this to the score-map border
  // Network input size. Both -1: native size. Both > 0: resize to exactly this
  // (cv::resize INTER_LINEAR on the 8-bit image, as the reference read_image).
  int resize_width_px = -1;
  int resize_height_px = -1;
  int torch_threads = 2;             // at::set_num_threads; 0 leaves the process setting alone
  bool channels_last = true;         // channels-last convolutions (faster on CPU; same numbers to 1e-6)
  // oneDNN blocked tensors and pre-packed weights through the whole network
  // (about 2x faster than channels-last on CPU; same numbers to 1e-6). Used
  // where ATen has oneDNN (Debian's libtorch does); channels_last otherwise.
  bool onednn_layout = true;
  // With onednn_layout: the 3x3 convolutions (all but conv1a) by Winograd,
  // with oneDNN called directly (about 1.4x faster at 480x640 on 2 cores).
  // Not bit-exact: scores move by ~3e-6 and descriptors by ~3e-7 against
  // direct convolution (the reference tolerance is 1e-5).
  bool winograd = true;

  void Check() const;                // throws Error naming the field
  std::filesystem::path ResolvedWeightsPath() const;
};

struct LightGlueOptions {
  std::string weights_path;          // empty: DefaultWeightsDir() / "superpoint_lightglue.pth"
  float filter_threshold = 0.1f;     // minimum match probability in [0, 1)
  // Adaptive depth: stop after layer i when more than this fraction of points
  // is confident; -1 disables. In (0, 1] otherwise.
  float depth_confidence = 0.95f;
  // Adaptive width: drop points whose matchability is below 1 - this; -1 disables.
  float width_confidence = 0.99f;
  bool adaptive = true;              // false disables both, whatever the two values above
  int torch_threads = 2;             // at::set_num_threads; 0 leaves the process setting alone

  void Check() const;
  std::filesystem::path ResolvedWeightsPath() const;
};

nlohmann::json ToJson(const SuperPointOptions& o);
nlohmann::json ToJson(const LightGlueOptions& o);
SuperPointOptions SuperPointOptionsFromJson(const nlohmann::json& j, const std::string& where);
LightGlueOptions LightGlueOptionsFromJson(const nlohmann::json& j, const std::string& where);

// Dense outputs of one SuperPoint pass, for inspection and tests.
struct SuperPointDense {
  FloatArray encoder_out;        // {128, Hc, Wc} after conv4b + ReLU, Hc = floor(H / 8)
  FloatArray scores_before_nms;  // {8 Hc, 8 Wc} softmax without dustbin, depth-to-space
  FloatArray descriptors;        // {256, Hc, Wc} L2-normalised over channels
};

class SuperPoint final : public FeatureExtractor {
 public:
  explicit SuperPoint(const SuperPointOptions& options);  // loads the weights; throws Error
  ~SuperPoint() override;

  std::string Name() const override { return "superpoint"; }
  // `gray`: CV_8UC1 (CV_8UC3 is converted as BGR). Keypoints are returned in
  // `gray`'s pixels (mapped back through the resize, pixel centres aligned),
  // image_size = gray.size(), descriptors CV_32F N x 256 (L2-normalised).
  Features Extract(const cv::Mat& gray) override;
  // The network on a prepared input: CV_32FC1 in [0, 1] (the reference tensor,
  // no resize). Keypoints in its pixels. Fills `dense` when given.
  Features ExtractFromFloat(const cv::Mat& image, SuperPointDense* dense = nullptr);
  const SuperPointOptions& options() const { return options_; }

 private:
  struct Impl;
  SuperPointOptions options_;
  std::unique_ptr<Impl> impl_;
};

// Everything LightGlue computed for one pair.
struct LightGlueResult {
  // (M' + 1) x (N' + 1), CV_32F: log assignment of the last layer run, over the
  // points still present (all of them when width adaptivity is off); the last
  // row and column are the dustbins (log probability of being unmatched).
  cv::Mat log_assignment;
  std::vector<int> rows0, cols1;        // original keypoint index of each row / column
  std::vector<int> matches0, matches1;  // per keypoint: index in the other image or -1 (threshold applied)
  std::vector<float> matching_scores0, matching_scores1;  // exp(max) where mutual, else 0
  std::vector<Match> matches;           // the accepted matches, ordered by index0
  int stop_layer = 0;                   // number of layers run
  std::vector<int> prune0, prune1;      // per keypoint: layers it took part in
};

class LightGlue final : public FeatureMatcher {
 public:
  explicit LightGlue(const LightGlueOptions& options);  // loads the weights; throws Error
  ~LightGlue() override;

  std::string Name() const override { return "lightglue"; }
  // Needs keypoints, CV_32F N x 256 descriptors and image_size on both sides.
  std::vector<Match> MatchFeatures(const Features& features0, const Features& features1) override;
  // Empty matrices and no matches when either side has no keypoints.
  LightGlueResult Run(const Features& features0, const Features& features1);
  int num_layers() const;
  const LightGlueOptions& options() const { return options_; }

 private:
  struct Impl;
  LightGlueOptions options_;
  std::unique_ptr<Impl> impl_;
};

std::unique_ptr<FeatureExtractor> CreateSuperPoint(const SuperPointOptions& options);
std::unique_ptr<FeatureMatcher> CreateLightGlue(const LightGlueOptions& options);

// Writes `state` in torch.save's zip format (readable by Python torch.load and
// by LoadStateDict), via temp + rename.
void SaveStateDict(const std::filesystem::path& path, const StateDict& state);

}  // namespace egonav::features
