// SuperPoint, following magicleap/SuperGluePretrainedNetwork models/superpoint.py
// operation for operation (same ATen calls in the same order), so that the
// numbers match the Python reference to float rounding.
#include <c10/core/InferenceMode.h>
#include <opencv2/imgproc.hpp>

#include "core/features/learned/learned_features.h"
#include "core/features/learned/superpoint_dnnl.h"
#include "core/features/learned/torch_common.h"

namespace egonav::features {
namespace {

constexpr int kCell = 8;
constexpr int kDescriptorDim = 256;

// Layer name, output channels, input channels, kernel size.
struct ConvSpec {
  const char* name;
  int64_t out, in, k;
};
constexpr ConvSpec kConvs[] = {
    {"conv1a", 64, 1, 3},    {"conv1b", 64, 64, 3},   {"conv2a", 64, 64, 3},   {"conv2b", 64, 64, 3},
    {"conv3a", 128, 64, 3},  {"conv3b", 128, 128, 3}, {"conv4a", 128, 128, 3}, {"conv4b", 128, 128, 3},
    {"convPa", 256, 128, 3}, {"convPb", 65, 256, 1},  {"convDa", 256, 128, 3}, {"convDb", 256, 256, 1},
};

const char* kWeightsHint =
    "SuperPoint needs the official superpoint_v1.pth (magicleap/SuperGluePretrainedNetwork, "
    "models/weights/superpoint_v1.pth; Magic Leap licence: academic/non-commercial research use only) "
    "or a state dict with the same keys (conv1a.weight ... convDb.bias); set weights_path "
    "(egonav --superpoint-weights) or put it in $EGONAV_WEIGHTS (default ~/.local/share/egonav/weights)";

// max_pool2d(x, 2r+1, stride 1, padding r) on a [1, H, W] map, as a row pass
// and a column pass over the window clipped to the map (max is exact, and the
// padding of max_pool2d never wins, so the result is identical). ATen
// parallelises max_pool2d over channels only, and this map has one.
at::Tensor MaxPool(const at::Tensor& x, int64_t r) {
  at::Tensor in = x.contiguous();
  const int64_t h = in.size(1), w = in.size(2);
  at::Tensor rows = at::empty_like(in), out = at::empty_like(in);
  const float* src = in.data_ptr<float>();
  float* tmp = rows.data_ptr<float>();
  float* dst = out.data_ptr<float>();
  at::parallel_for(0, h, 8, [&](int64_t y0, int64_t y1) {
    for (int64_t y = y0; y < y1; ++y) {
      const float* s = src + y * w;
      float* t = tmp + y * w;
      std::copy(s, s + w, t);
      for (int64_t k = 1; k <= r && k < w; ++k) {
        for (int64_t i = 0; i + k < w; ++i) t[i] = std::max(t[i], s[i + k]);
        for (int64_t i = k; i < w; ++i) t[i] = std::max(t[i], s[i - k]);
      }
    }
  });
  at::parallel_for(0, h, 8, [&](int64_t y0, int64_t y1) {
    for (int64_t y = y0; y < y1; ++y) {
      float* d = dst + y * w;
      const int64_t lo = std::max<int64_t>(0, y - r), hi = std::min<int64_t>(h - 1, y + r);
      std::copy(tmp + lo * w, tmp + (lo + 1) * w, d);
      for (int64_t yy = lo + 1; yy <= hi; ++yy) {
        const float* t = tmp + yy * w;
        for (int64_t i = 0; i < w; ++i) d[i] = std::max(d[i], t[i]);
      }
    }
  });
  return out;
}

// Reference simple_nms on a [1, H, W] score map.
at::Tensor SimpleNms(const at::Tensor& scores, int64_t r) {
  at::Tensor zeros = at::zeros_like(scores);
  at::Tensor max_mask = scores == MaxPool(scores, r);
  for (int i = 0; i < 2; ++i) {
    at::Tensor supp_mask = MaxPool(max_mask.to(at::kFloat), r) > 0;
    at::Tensor supp_scores = at::where(supp_mask, zeros, scores);
    at::Tensor new_max_mask = supp_scores == MaxPool(supp_scores, r);
    max_mask = max_mask | (new_max_mask & supp_mask.logical_not());
  }
  return at::where(max_mask, scores, zeros);
}

// nn.ReLU(inplace=True).
at::Tensor Relu(at::Tensor x) { return x.relu_(); }

// F.normalize(x, p=2, dim=1).
at::Tensor Normalize(const at::Tensor& x) {
  return x / at::norm(x, 2, {1}, true).clamp_min(1e-12).expand_as(x);
}

}  // namespace

struct SuperPoint::Impl {
  std::map<std::string, at::Tensor> w;  // "conv1a.weight" ...
  bool channels_last = true;
  // oneDNN path: activations stay in oneDNN's blocked layout from the first
  // convolution to the heads and the weights are reordered once here, instead
  // of a layout conversion in and out of every convolution (about 2x faster
  // on 2 cores than channels-last, where the max pools alone cost 50 ms).
  bool onednn = false;
  std::map<std::string, at::Tensor> packed;  // "conv1a" -> reordered weight

  at::Tensor Conv(const at::Tensor& x, const char* name, int64_t pad) const {
    const std::string n(name);
    if (onednn) return at::mkldnn_convolution(x, packed.at(n), w.at(n + ".bias"), {pad, pad}, {1, 1}, {1, 1}, 1);
    return at::conv2d(x, w.at(n + ".weight"), w.at(n + ".bias"), {1, 1}, {pad, pad});
  }
  at::Tensor ToInput(at::Tensor x) const {
    if (onednn) return x.to_mkldnn();
    return channels_last ? x.contiguous(at::MemoryFormat::ChannelsLast) : x;
  }
  at::Tensor ToDense(const at::Tensor& x) const { return onednn ? x.to_dense() : x; }
  // Winograd path (superpoint_dnnl.h): the whole conv stack on oneDNN; null
  // when not asked for or where ATen has no oneDNN.
  std::unique_ptr<detail::SuperPointDnnl> dnnl;

  // The ATen path: shared encoder and both heads' raw outputs, as plain tensors.
  void EncoderAndHeads(at::Tensor x, at::Tensor& semi, at::Tensor& desc, at::Tensor* encoder) const {
    x = Relu(Conv(ToInput(x), "conv1a", 1));
    x = Relu(Conv(x, "conv1b", 1));
    x = at::max_pool2d(x, {2, 2}, {2, 2});
    x = Relu(Conv(x, "conv2a", 1));
    x = Relu(Conv(x, "conv2b", 1));
    x = at::max_pool2d(x, {2, 2}, {2, 2});
    x = Relu(Conv(x, "conv3a", 1));
    x = Relu(Conv(x, "conv3b", 1));
    x = at::max_pool2d(x, {2, 2}, {2, 2});
    x = Relu(Conv(x, "conv4a", 1));
    x = Relu(Conv(x, "conv4b", 1));
    if (encoder) *encoder = ToDense(x);
    semi = ToDense(Conv(Relu(Conv(x, "convPa", 1)), "convPb", 0)).contiguous();
    desc = ToDense(Conv(Relu(Conv(x, "convDa", 1)), "convDb", 0)).contiguous();
  }
};

SuperPoint::SuperPoint(const SuperPointOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  detail::ConfigureTorchRuntime(options_.torch_threads);
  const std::string path = options_.ResolvedWeightsPath().string();
  if (!std::filesystem::exists(path))
    throw Error("SuperPoint weights", path, std::string("file does not exist. ") + kWeightsHint);
  StateDict sd;
  try {
    sd = LoadStateDict(path, "SuperPoint weights");
  } catch (const Error& e) {
    throw Error("SuperPoint weights", path, e.problem() + ". " + kWeightsHint);
  }
  std::vector<detail::ExpectedKey> expected;
  for (const ConvSpec& c : kConvs) {
    expected.push_back({std::string(c.name) + ".weight", {c.out, c.in, c.k, c.k}});
    expected.push_back({std::string(c.name) + ".bias", {c.out}});
  }
  detail::CheckKeys(sd, expected, "SuperPoint weights", path, kWeightsHint);
  impl_->channels_last = options_.channels_last;
  for (const detail::ExpectedKey& k : expected) {
    at::Tensor t = detail::ToTensor(sd.at(k.name));
    if (options_.channels_last && t.dim() == 4) t = t.contiguous(at::MemoryFormat::ChannelsLast);
    impl_->w[k.name] = t;
  }
  impl_->onednn = options_.onednn_layout && at::hasMKLDNN();
  if (impl_->onednn && options_.winograd) {
    std::map<std::string, at::Tensor> plain;
    for (const auto& [name, t] : impl_->w) plain[name] = t.contiguous();
    impl_->dnnl = std::make_unique<detail::SuperPointDnnl>(plain, true);
  } else if (impl_->onednn) {
    c10::InferenceMode guard;
    for (const ConvSpec& c : kConvs) {
      const int64_t pad = c.k / 2;
      impl_->packed[c.name] = at::mkldnn_reorder_conv2d_weight(
          impl_->w.at(std::string(c.name) + ".weight").contiguous().to_mkldnn(), {pad, pad}, {1, 1}, {1, 1}, 1);
    }
  }
}

SuperPoint::~SuperPoint() = default;

Features SuperPoint::Extract(const cv::Mat& image) {
  Features empty;
  empty.image_size = image.size();
  empty.descriptors = cv::Mat(0, kDescriptorDim, CV_32F);
  if (image.empty()) return empty;
  cv::Mat gray;
  if (image.type() == CV_8UC1) gray = image;
  else if (image.type() == CV_8UC3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else throw Error("SuperPoint", "input image", "must be 8-bit grey (CV_8UC1) or BGR (CV_8UC3)");
  cv::Mat net_u8 = gray;
  const bool resized = options_.resize_width_px > 0;
  if (resized) cv::resize(gray, net_u8, cv::Size(options_.resize_width_px, options_.resize_height_px), 0, 0,
                          cv::INTER_LINEAR);
  // Reference: float32(image) / 255 in float32.
  cv::Mat f(net_u8.size(), CV_32F);
  for (int y = 0; y < net_u8.rows; ++y) {
    const uint8_t* src = net_u8.ptr<uint8_t>(y);
    float* dst = f.ptr<float>(y);
    for (int x = 0; x < net_u8.cols; ++x) dst[x] = static_cast<float>(src[x]) / 255.f;
  }
  Features out = ExtractFromFloat(f);
  if (resized) {
    // Pixel centres aligned, as cv::resize maps them.
    const float sx = static_cast<float>(gray.cols) / static_cast<float>(net_u8.cols);
    const float sy = static_cast<float>(gray.rows) / static_cast<float>(net_u8.rows);
    for (cv::Point2f& p : out.keypoints_px) p = {(p.x + 0.5f) * sx - 0.5f, (p.y + 0.5f) * sy - 0.5f};
  }
  out.image_size = gray.size();
  return out;
}

Features SuperPoint::ExtractFromFloat(const cv::Mat& image, SuperPointDense* dense) {
  if (image.type() != CV_32FC1) throw Error("SuperPoint", "input image", "ExtractFromFloat needs CV_32FC1 in [0, 1]");
  Features out;
  out.type = DescriptorType::kFloat;
  out.image_size = image.size();
  out.descriptors = cv::Mat(0, kDescriptorDim, CV_32F);
  if (image.rows < kCell || image.cols < kCell) return out;

  c10::InferenceMode guard;
  const Impl& m = *impl_;
  cv::Mat contiguous = image.isContinuous() ? image : image.clone();

  at::Tensor semi, desc_raw, encoder;
  if (m.dnnl) {
    detail::SuperPointDnnl::Outputs o = m.dnnl->Run(contiguous.ptr<float>(), image.rows, image.cols, dense != nullptr);
    semi = o.semi;
    desc_raw = o.desc;
    encoder = o.encoder;
  } else {
    m.EncoderAndHeads(at::from_blob(contiguous.data, {1, 1, image.rows, image.cols}, at::kFloat), semi, desc_raw,
                      dense ? &encoder : nullptr);
  }

  // Detector head: softmax over 65 channels, drop the dustbin, depth to space.
  at::Tensor scores = at::softmax(semi, 1).slice(1, 0, 64);
  const int64_t hc = scores.size(2), wc = scores.size(3);
  scores = scores.permute({0, 2, 3, 1}).reshape({1, hc, wc, kCell, kCell});
  scores = scores.permute({0, 1, 3, 2, 4}).reshape({1, hc * kCell, wc * kCell});
  if (dense) dense->scores_before_nms = detail::ToArray(scores[0]);
  scores = SimpleNms(scores, options_.nms_radius_px);

  // Keypoints as (row, col), threshold, borders, top-k.
  at::Tensor s = scores[0];
  at::Tensor kp = at::nonzero(s > options_.keypoint_threshold);
  at::Tensor kp_scores = s.index({kp.select(1, 0), kp.select(1, 1)});
  const int64_t border = options_.remove_borders_px, height = hc * kCell, width = wc * kCell;
  at::Tensor rows = kp.select(1, 0), cols = kp.select(1, 1);
  at::Tensor keep = (rows >= border) & (rows < (height - border)) & (cols >= border) & (cols < (width - border));
  kp = kp.index({keep});
  kp_scores = kp_scores.index({keep});
  if (options_.max_keypoints >= 0 && options_.max_keypoints < kp.size(0)) {
    auto [top_scores, indices] = at::topk(kp_scores, options_.max_keypoints, 0);
    kp = kp.index_select(0, indices);
    kp_scores = top_scores;
  }
  at::Tensor kp_xy = at::flip(kp, {1}).to(at::kFloat);

  // Descriptor head, L2-normalised, sampled bilinearly at the keypoints.
  at::Tensor desc = Normalize(desc_raw);
  if (dense) {
    dense->encoder_out = detail::ToArray(encoder[0]);
    dense->descriptors = detail::ToArray(desc[0]);
  }
  const int64_t n = kp_xy.size(0);
  if (n == 0) return out;
  constexpr double s8 = kCell;
  at::Tensor grid = kp_xy.unsqueeze(0) - s8 / 2 + 0.5;
  grid = grid / at::tensor({static_cast<float>(wc * s8 - s8 / 2 - 0.5), static_cast<float>(hc * s8 - s8 / 2 - 0.5)})
                    .unsqueeze(0);
  grid = grid * 2 - 1;
  at::Tensor sampled = at::grid_sampler(desc, grid.view({1, 1, -1, 2}), 0, 0, true);
  sampled = Normalize(sampled.reshape({1, kDescriptorDim, -1}));

  at::Tensor d = sampled[0].t().contiguous();
  at::Tensor xy = kp_xy.contiguous();
  at::Tensor sc = kp_scores.contiguous();
  out.descriptors = cv::Mat(static_cast<int>(n), kDescriptorDim, CV_32F);
  std::memcpy(out.descriptors.data, d.data_ptr<float>(), n * kDescriptorDim * sizeof(float));
  out.keypoints_px.resize(n);
  out.scores.resize(n);
  const float* pxy = xy.data_ptr<float>();
  const float* ps = sc.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) {
    out.keypoints_px[i] = {pxy[2 * i], pxy[2 * i + 1]};
    out.scores[i] = ps[i];
  }
  return out;
}

}  // namespace egonav::features
