#include "core/features/learned/superpoint_dnnl.h"

#include <oneapi/dnnl/dnnl.hpp>

#include <cstring>

#include <ATen/Parallel.h>

#include "core/util/error.h"

namespace egonav::features::detail {
namespace {

using Tag = dnnl::memory::format_tag;
using Dims = dnnl::memory::dims;
constexpr auto kF32 = dnnl::memory::data_type::f32;

struct LayerSpec {
  const char* name;
  int64_t in, out, k;
  int scale;     // spatial downsampling of the layer's input (1, 2, 4, 8)
  bool relu;     // followed by ReLU (fused as a post-op)
  bool winograd; // a 3x3 layer where Winograd pays (conv1a has one input channel)
};
// In execution order; the pools follow conv1b, conv2b and conv3b.
constexpr LayerSpec kLayers[] = {
    {"conv1a", 1, 64, 3, 1, true, false},    {"conv1b", 64, 64, 3, 1, true, true},
    {"conv2a", 64, 64, 3, 2, true, true},    {"conv2b", 64, 64, 3, 2, true, true},
    {"conv3a", 64, 128, 3, 4, true, true},   {"conv3b", 128, 128, 3, 4, true, true},
    {"conv4a", 128, 128, 3, 8, true, true},  {"conv4b", 128, 128, 3, 8, true, true},
    {"convPa", 128, 256, 3, 8, true, true},  {"convPb", 256, 65, 1, 8, false, false},
    {"convDa", 128, 256, 3, 8, true, true},  {"convDb", 256, 256, 1, 8, false, false},
};
constexpr int kNumLayers = sizeof(kLayers) / sizeof(kLayers[0]);
enum : int { kConv1b = 1, kConv2b = 3, kConv3b = 5, kConv4b = 7, kConvPa = 8, kConvPb = 9, kConvDb = 11 };
// The layer whose output each layer reads (-1: the image).
constexpr int kInputOf[kNumLayers] = {-1, 0, kConv1b, 2, kConv2b, 4, kConv3b, 6, kConv4b, kConvPa, kConv4b, 10};
// The layers a 2x2 max pool follows; the layers reading them read the pool.
constexpr int kPooled[3] = {kConv1b, kConv2b, kConv3b};

// Which pool follows `layer`, or -1.
int PoolAfter(int layer) {
  for (int p = 0; p < 3; ++p)
    if (kPooled[p] == layer) return p;
  return -1;
}

}  // namespace

struct SuperPointDnnl::Net {
  struct Conv {
    dnnl::convolution_forward primitive;
    dnnl::memory::desc src;  // the format the primitive reads
    dnnl::memory weights, bias, dst;
    bool winograd = false;
  };
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  int h = 0, w = 0;
  Conv conv[kNumLayers];
  dnnl::pooling_forward pool[3];
  dnnl::memory pooled[3];
  dnnl::memory input;  // conv1a's source (plain: one channel)

  Net(const std::map<std::string, at::Tensor>& weights, bool winograd, int height, int width) : h(height), w(width) {
    for (int i = 0; i < kNumLayers; ++i) {
      const LayerSpec& l = kLayers[i];
      const Dims src_dims = {1, l.in, h / l.scale, w / l.scale}, dst_dims = {1, l.out, h / l.scale, w / l.scale};
      // Blocked activations throughout (as ATen's oneDNN path); the image is plain.
      const dnnl::memory::desc src(src_dims, kF32, l.in == 1 ? Tag::nchw : Tag::nChw16c);
      const dnnl::memory::desc dst(dst_dims, kF32, Tag::nChw16c);
      conv[i] = MakeConv(l, weights, src, dst, winograd && l.winograd);
    }
    input = dnnl::memory(conv[0].src, engine);
    for (int p = 0; p < 3; ++p) MakePool(p, conv[kPooled[p]].dst);
  }

  Conv MakeConv(const LayerSpec& l, const std::map<std::string, at::Tensor>& weights, const dnnl::memory::desc& src,
                const dnnl::memory::desc& dst, bool winograd) {
    const int64_t pad = l.k / 2;
    const dnnl::memory::desc any_weights({l.out, l.in, l.k, l.k}, kF32, Tag::any), bias({l.out}, kF32, Tag::x);
    dnnl::primitive_attr attr;
    if (l.relu) {
      dnnl::post_ops ops;
      ops.append_eltwise(1.f, dnnl::algorithm::eltwise_relu, 0.f, 0.f);
      attr.set_post_ops(ops);
    }
    auto make = [&](dnnl::algorithm algorithm) {
      dnnl::convolution_forward::desc d(dnnl::prop_kind::forward_inference, algorithm, src, any_weights, bias, dst,
                                        {1, 1}, {pad, pad}, {pad, pad});
      return dnnl::convolution_forward::primitive_desc(d, attr, engine);
    };
    Conv c;
    dnnl::convolution_forward::primitive_desc pd;
    try {
      pd = make(winograd ? dnnl::algorithm::convolution_winograd : dnnl::algorithm::convolution_direct);
      c.winograd = winograd;
    } catch (const dnnl::error&) {  // no Winograd kernel for this CPU: direct
      pd = make(dnnl::algorithm::convolution_direct);
    }
    c.src = pd.src_desc();
    c.primitive = dnnl::convolution_forward(pd);
    const at::Tensor wt = weights.at(std::string(l.name) + ".weight").contiguous();
    const at::Tensor bt = weights.at(std::string(l.name) + ".bias").contiguous();
    dnnl::memory plain({{l.out, l.in, l.k, l.k}, kF32, Tag::oihw}, engine, wt.data_ptr<float>());
    c.weights = dnnl::memory(pd.weights_desc(), engine);
    dnnl::reorder(plain, c.weights).execute(stream, plain, c.weights);
    c.bias = dnnl::memory(bias, engine);
    std::memcpy(c.bias.get_data_handle(), bt.data_ptr<float>(), static_cast<size_t>(l.out) * sizeof(float));
    c.dst = dnnl::memory(pd.dst_desc(), engine);
    stream.wait();
    return c;
  }

  void MakePool(int p, const dnnl::memory& src) {
    const Dims d = src.get_desc().dims();
    const dnnl::memory::desc dst({d[0], d[1], d[2] / 2, d[3] / 2}, kF32, Tag::nChw16c);
    dnnl::pooling_forward::desc desc(dnnl::prop_kind::forward_inference, dnnl::algorithm::pooling_max, src.get_desc(),
                                     dst, {2, 2}, {2, 2}, {0, 0}, {0, 0});
    dnnl::pooling_forward::primitive_desc pd(desc, engine);
    pool[p] = dnnl::pooling_forward(pd);
    pooled[p] = dnnl::memory(pd.dst_desc(), engine);
  }

  const dnnl::memory& SourceOf(int i) const {
    const int from = kInputOf[i];
    if (from < 0) return input;
    const int p = PoolAfter(from);
    return p >= 0 ? pooled[p] : conv[from].dst;
  }

  void Run(const float* image) {
    dnnl::memory plain({{1, 1, h, w}, kF32, Tag::nchw}, engine, const_cast<float*>(image));
    dnnl::reorder(plain, input).execute(stream, plain, input);
    for (int i = 0; i < kNumLayers; ++i) {
      conv[i].primitive.execute(stream, {{DNNL_ARG_SRC, SourceOf(i)},
                                         {DNNL_ARG_WEIGHTS, conv[i].weights},
                                         {DNNL_ARG_BIAS, conv[i].bias},
                                         {DNNL_ARG_DST, conv[i].dst}});
      const int p = PoolAfter(i);
      if (p >= 0) pool[p].execute(stream, {{DNNL_ARG_SRC, conv[i].dst}, {DNNL_ARG_DST, pooled[p]}});
    }
    stream.wait();
  }

  // A layer's output as a plain [1, C, H, W] tensor.
  at::Tensor Plain(int layer) {
    const Dims d = conv[layer].dst.get_desc().dims();
    at::Tensor out = at::empty({d[0], d[1], d[2], d[3]}, at::kFloat);
    dnnl::memory plain({d, kF32, Tag::nchw}, engine, out.data_ptr<float>());
    dnnl::reorder(conv[layer].dst, plain).execute(stream, conv[layer].dst, plain);
    stream.wait();
    return out;
  }
};

SuperPointDnnl::SuperPointDnnl(const std::map<std::string, at::Tensor>& weights, bool winograd)
    : weights_(weights), winograd_(winograd) {
  for (const LayerSpec& l : kLayers)
    for (const char* part : {".weight", ".bias"})
      if (!weights_.count(std::string(l.name) + part))
        throw Error("SuperPoint", "oneDNN", std::string("missing weight ") + l.name + part);
}

SuperPointDnnl::~SuperPointDnnl() = default;

SuperPointDnnl::Outputs SuperPointDnnl::Run(const float* image, int h, int w, bool want_encoder) {
  if (h < 8 || w < 8) throw Error("SuperPoint", "oneDNN", "image smaller than 8x8");
  // oneDNN (OpenMP build) uses this thread's OpenMP team size: make it
  // torch's, once per thread as ATen's own parallel_for does. Not
  // at::init_num_threads() on every call: it also rebuilds torch's
  // pthreadpool, whose fresh workers then spin beside oneDNN's two threads
  // (on 2 cores that made the conv stack 1.5x slower).
  at::internal::lazy_init_num_threads();
  if (!net_ || net_->h != h || net_->w != w) net_ = std::make_unique<Net>(weights_, winograd_, h, w);
  net_->Run(image);
  Outputs out;
  if (want_encoder) out.encoder = net_->Plain(kConv4b);
  out.semi = net_->Plain(kConvPb);
  out.desc = net_->Plain(kConvDb);
  return out;
}

int SuperPointDnnl::WinogradLayers() const {
  if (!net_) return 0;
  int n = 0;
  for (const auto& c : net_->conv) n += c.winograd;
  return n;
}

}  // namespace egonav::features::detail
