// LightGlue, following cvg/LightGlue lightglue/lightglue.py (file version of
// 2024-04) operation for operation. On CPU with torch 1.13 the reference takes
// the explicit einsum/softmax attention path, so this port does too, with each
// einsum written as the batched matmul it is: the same GEMMs and the same
// numbers, without the permute-and-copy that at::einsum adds around them
// (4.6 ms of 8.4 ms per 1024-point similarity on 2 cores). The products run
// on oneDNN's sgemm (Matmul, LinearGemm) rather than ATen's OpenBLAS.
#include <c10/core/InferenceMode.h>
#include <torch/csrc/jit/serialization/pickle.h>

#include <cmath>
#include <regex>

#include <ATen/Parallel.h>
#include <oneapi/dnnl/dnnl.h>

#include "core/features/learned/learned_features.h"
#include "core/features/learned/torch_common.h"
#include "core/util/atomic_file.h"

namespace egonav::features {
namespace {

constexpr int64_t kDim = 256;
constexpr int64_t kHeads = 4;
constexpr int64_t kHeadDim = kDim / kHeads;

const char* kWeightsHint =
    "LightGlue needs the official superpoint_lightglue.pth "
    "(https://github.com/cvg/LightGlue/releases/download/v0.1_arxiv/superpoint_lightglue.pth; code Apache-2.0, "
    "trained on SuperPoint features whose licence is non-commercial) or a state dict with the same keys; "
    "set weights_path (egonav --lightglue-weights) or put it in $EGONAV_WEIGHTS "
    "(default ~/.local/share/egonav/weights)";

// y = x W^T + b with oneDNN's sgemm rather than the OpenBLAS GEMM behind
// at::linear: 1.2-1.8x faster alone at LightGlue's sizes (512-2048 rows,
// 256-768 wide) on 2 cores; the whole matcher, in three interleaved pairs of
// benchmark runs, 220 vs 224 / 612 vs 865 / 2160 vs 2534 ms at 512 / 1024 /
// 2048 points (medians). Falls back to at::linear where oneDNN declines.
at::Tensor LinearGemm(const at::Tensor& x, const at::Tensor& w, const at::Tensor& b) {
  const at::Tensor xc = x.contiguous();
  const int64_t in = w.size(1), out = w.size(0), rows = in > 0 ? xc.numel() / in : 0;
  at::Tensor y = b.expand({rows, out}).contiguous();
  if (rows == 0 || dnnl_sgemm('N', 'T', rows, out, in, 1.f, xc.data_ptr<float>(), in, w.data_ptr<float>(), in, 1.f,
                              y.data_ptr<float>(), out) != dnnl_success)
    return at::linear(x, w, b);
  std::vector<int64_t> shape = x.sizes().vec();
  shape.back() = out;
  return y.view(shape);
}

// a [..., M, K] times b [..., K, N], or times b^T for b [..., N, K] with
// `transpose_b`: one oneDNN sgemm per batch entry (LightGlue's attention: 4
// heads), 1.5-1.9x faster alone than at::matmul's OpenBLAS at these sizes.
// Batch dimensions must be equal (no broadcasting); otherwise at::matmul.
at::Tensor Matmul(const at::Tensor& a, const at::Tensor& b, bool transpose_b) {
  auto fallback = [&] { return at::matmul(a, transpose_b ? b.transpose(-1, -2) : b); };
  if (a.dim() != b.dim() || a.dim() < 2 || a.sizes().slice(0, a.dim() - 2) != b.sizes().slice(0, b.dim() - 2))
    return fallback();
  const at::Tensor ac = a.contiguous(), bc = b.contiguous();
  const int64_t m = ac.size(-2), k = ac.size(-1), n = transpose_b ? bc.size(-2) : bc.size(-1);
  if ((transpose_b ? bc.size(-1) : bc.size(-2)) != k || m == 0 || n == 0 || k == 0) return fallback();
  std::vector<int64_t> shape = ac.sizes().vec();
  shape.back() = n;
  at::Tensor c = at::empty(shape, ac.options());
  const int64_t batch = ac.numel() / (m * k);
  const float *pa = ac.data_ptr<float>(), *pb = bc.data_ptr<float>();
  float* pc = c.data_ptr<float>();
  for (int64_t i = 0; i < batch; ++i)
    if (dnnl_sgemm('N', transpose_b ? 'T' : 'N', m, n, k, 1.f, pa + i * m * k, k, pb + i * k * n, transpose_b ? k : n,
                   0.f, pc + i * m * n, n) != dnnl_success)
      return fallback();
  return c;
}

struct Linear {
  at::Tensor w, b;
  at::Tensor operator()(const at::Tensor& x) const { return LinearGemm(x, w, b); }
};

struct Ffn {
  Linear l0, l3;
  at::Tensor ln_w, ln_b;
  at::Tensor operator()(const at::Tensor& x) const {
    at::Tensor h = at::layer_norm(l0(x), {2 * kDim}, ln_w, ln_b, 1e-5);
    return l3(at::gelu(h));
  }
};

at::Tensor RotateHalf(const at::Tensor& x) {
  at::Tensor y = x.unflatten(-1, {-1, 2});
  at::Tensor x1 = y.select(-1, 0), x2 = y.select(-1, 1);
  return at::stack({-x2, x1}, -1).flatten(-2);
}

at::Tensor ApplyRotary(const at::Tensor& freqs, const at::Tensor& t) {
  return (t * freqs[0]) + (RotateHalf(t) * freqs[1]);
}

struct SelfBlock {
  Linear wqkv, out_proj;
  Ffn ffn;
  at::Tensor operator()(const at::Tensor& x, const at::Tensor& encoding) const {
    at::Tensor qkv = wqkv(x).unflatten(-1, {kHeads, -1, 3}).transpose(1, 2);
    at::Tensor q = qkv.select(-1, 0), k = qkv.select(-1, 1), v = qkv.select(-1, 2);
    q = ApplyRotary(encoding, q);
    k = ApplyRotary(encoding, k);
    // Scaling q by 1/sqrt(64) = 2^-3 before the product is exact, and spares a
    // pass over the N x N matrix.
    const double s = std::pow(static_cast<double>(kHeadDim), -0.5);
    at::Tensor sim = Matmul(q * s, k, true);
    at::Tensor attn = at::softmax(sim, -1);
    at::Tensor context = Matmul(attn, v, false);
    at::Tensor message = out_proj(context.transpose(1, 2).flatten(-2));
    return x + ffn(at::cat({x, message}, -1));
  }
};

struct CrossBlock {
  Linear to_qk, to_v, to_out;
  Ffn ffn;
  std::pair<at::Tensor, at::Tensor> operator()(const at::Tensor& x0, const at::Tensor& x1) const {
    auto heads = [](const at::Tensor& t) { return t.unflatten(-1, {kHeads, -1}).transpose(1, 2); };
    at::Tensor qk0 = heads(to_qk(x0)), qk1 = heads(to_qk(x1));
    at::Tensor v0 = heads(to_v(x0)), v1 = heads(to_v(x1));
    const double scale_sqrt = std::pow(std::pow(static_cast<double>(kHeadDim), -0.5), 0.5);
    qk0 = qk0 * scale_sqrt;
    qk1 = qk1 * scale_sqrt;
    at::Tensor sim = Matmul(qk0, qk1, true);
    at::Tensor attn01 = at::softmax(sim, -1);
    // The reference softmaxes a transposed copy of `sim`; a second product
    // gives the same matrix (same terms, summed in GEMM order) at a fifth of
    // the cost of the cache-hostile transpose at 2048 points.
    at::Tensor sim10 = Matmul(qk1, qk0, true);
    at::Tensor attn10 = at::softmax(sim10, -1);
    at::Tensor m0 = Matmul(attn01, v1, false);
    at::Tensor m1 = Matmul(attn10, v0, false);
    m0 = to_out(m0.transpose(1, 2).flatten(-2));
    m1 = to_out(m1.transpose(1, 2).flatten(-2));
    return {x0 + ffn(at::cat({x0, m0}, -1)), x1 + ffn(at::cat({x1, m1}, -1))};
  }
};

struct MatchAssignment {
  Linear matchability, final_proj;

  // Log assignment [1, M+1, N+1] (sigmoid_log_double_softmax).
  at::Tensor operator()(const at::Tensor& desc0, const at::Tensor& desc1) const {
    const double norm = std::pow(static_cast<double>(kDim), 0.25);
    at::Tensor mdesc0 = final_proj(desc0) / norm, mdesc1 = final_proj(desc1) / norm;
    at::Tensor sim = Matmul(mdesc0, mdesc1, true);
    at::Tensor z0 = matchability(desc0), z1 = matchability(desc1);
    const int64_t m = sim.size(1), n = sim.size(2);
    at::Tensor certainties = at::log_sigmoid(z0) + at::log_sigmoid(z1).transpose(1, 2);
    at::Tensor scores0 = at::log_softmax(sim, 2);
    at::Tensor scores1 = at::log_softmax(sim.transpose(-1, -2).contiguous(), 2).transpose(-1, -2);
    at::Tensor scores = at::zeros({sim.size(0), m + 1, n + 1}, sim.options());
    scores.slice(1, 0, m).slice(2, 0, n).copy_(scores0 + scores1 + certainties);
    scores.slice(1, 0, m).select(2, n).copy_(at::log_sigmoid(-z0.squeeze(-1)));
    scores.select(1, m).slice(1, 0, n).copy_(at::log_sigmoid(-z1.squeeze(-1)));
    return scores;
  }
  at::Tensor Matchability(const at::Tensor& desc) const { return at::sigmoid(matchability(desc)).squeeze(-1); }
};

// Renames the released checkpoint's self_attn.{i}.* / cross_attn.{i}.* keys.
StateDict RenameLegacyKeys(StateDict sd) {
  static const std::regex legacy(R"(^(self_attn|cross_attn)\.(\d+)\.(.*)$)");
  StateDict out;
  for (auto& [key, value] : sd) {
    std::smatch m;
    if (std::regex_match(key, m, legacy))
      out["transformers." + m[2].str() + "." + m[1].str() + "." + m[3].str()] = std::move(value);
    else
      out[key] = std::move(value);
  }
  return out;
}

std::vector<int> ToIntVector(const at::Tensor& t) {
  at::Tensor c = t.to(at::kLong).contiguous();
  return std::vector<int>(c.data_ptr<int64_t>(), c.data_ptr<int64_t>() + c.numel());
}

std::vector<float> ToFloatVector(const at::Tensor& t) {
  at::Tensor c = t.to(at::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace

struct LightGlue::Impl {
  int n_layers = 0;
  at::Tensor posenc_wr;
  std::vector<SelfBlock> self_blocks;
  std::vector<CrossBlock> cross_blocks;
  std::vector<MatchAssignment> assignment;
  std::vector<Linear> token;
  std::vector<float> confidence_thresholds;
};

LightGlue::LightGlue(const LightGlueOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  options_.Check();
  detail::ConfigureTorchRuntime(options_.torch_threads);
  const std::string path = options_.ResolvedWeightsPath().string();
  const std::string what = "LightGlue weights";
  if (!std::filesystem::exists(path)) throw Error(what, path, std::string("file does not exist. ") + kWeightsHint);
  StateDict sd;
  try {
    sd = RenameLegacyKeys(LoadStateDict(path, what));
  } catch (const Error& e) {
    throw Error(what, path, e.problem() + ". " + kWeightsHint);
  }

  // Architecture checks that give a clearer message than a list of keys.
  if (auto it = sd.find("input_proj.weight"); it != sd.end() && it->second.shape.size() == 2)
    throw Error(what, path,
                "this LightGlue expects " + std::to_string(it->second.shape[1]) +
                    "-d descriptors (it has an input projection, as the DISK/ALIKED/SIFT models do), "
                    "not SuperPoint's 256-d ones. " + kWeightsHint);
  if (auto it = sd.find("posenc.Wr.weight"); it != sd.end() && it->second.shape.size() == 2 &&
                                             it->second.shape[1] != 2)
    throw Error(what, path,
                "this LightGlue encodes " + std::to_string(it->second.shape[1]) +
                    " keypoint values (scale/orientation: the SIFT/DoGHardNet models), not SuperPoint's 2. " +
                    kWeightsHint);
  int n_layers = 0;
  while (sd.count("transformers." + std::to_string(n_layers) + ".self_attn.Wqkv.weight")) ++n_layers;
  if (n_layers == 0)
    throw Error(what, path, "no transformer layers (transformers.0.self_attn.Wqkv.weight missing): "
                            "not a LightGlue checkpoint. " + std::string(kWeightsHint));

  std::vector<detail::ExpectedKey> expected = {{"posenc.Wr.weight", {kHeadDim / 2, 2}}};
  auto linear = [&](const std::string& name, int64_t out, int64_t in) {
    expected.push_back({name + ".weight", {out, in}});
    expected.push_back({name + ".bias", {out}});
  };
  auto ffn = [&](const std::string& name) {
    linear(name + ".0", 2 * kDim, 2 * kDim);
    expected.push_back({name + ".1.weight", {2 * kDim}});
    expected.push_back({name + ".1.bias", {2 * kDim}});
    linear(name + ".3", kDim, 2 * kDim);
  };
  for (int i = 0; i < n_layers; ++i) {
    const std::string t = "transformers." + std::to_string(i) + ".";
    linear(t + "self_attn.Wqkv", 3 * kDim, kDim);
    linear(t + "self_attn.out_proj", kDim, kDim);
    ffn(t + "self_attn.ffn");
    linear(t + "cross_attn.to_qk", kDim, kDim);
    linear(t + "cross_attn.to_v", kDim, kDim);
    linear(t + "cross_attn.to_out", kDim, kDim);
    ffn(t + "cross_attn.ffn");
    linear("log_assignment." + std::to_string(i) + ".matchability", 1, kDim);
    linear("log_assignment." + std::to_string(i) + ".final_proj", kDim, kDim);
    if (i + 1 < n_layers) linear("token_confidence." + std::to_string(i) + ".token.0", 1, kDim);
  }
  detail::CheckKeys(sd, expected, what, path, kWeightsHint);

  Impl& m = *impl_;
  m.n_layers = n_layers;
  auto T = [&](const std::string& key) { return detail::ToTensor(sd.at(key)); };
  auto L = [&](const std::string& name) { return Linear{T(name + ".weight"), T(name + ".bias")}; };
  auto F = [&](const std::string& name) {
    return Ffn{L(name + ".0"), L(name + ".3"), T(name + ".1.weight"), T(name + ".1.bias")};
  };
  m.posenc_wr = T("posenc.Wr.weight");
  for (int i = 0; i < n_layers; ++i) {
    const std::string t = "transformers." + std::to_string(i) + ".";
    m.self_blocks.push_back({L(t + "self_attn.Wqkv"), L(t + "self_attn.out_proj"), F(t + "self_attn.ffn")});
    m.cross_blocks.push_back({L(t + "cross_attn.to_qk"), L(t + "cross_attn.to_v"), L(t + "cross_attn.to_out"),
                              F(t + "cross_attn.ffn")});
    m.assignment.push_back({L("log_assignment." + std::to_string(i) + ".matchability"),
                            L("log_assignment." + std::to_string(i) + ".final_proj")});
    if (i + 1 < n_layers) m.token.push_back(L("token_confidence." + std::to_string(i) + ".token.0"));
  }
  // The buffer when the checkpoint has it, else the reference formula (stored as float32 there too).
  auto ct = sd.find("confidence_thresholds");
  for (int i = 0; i < n_layers; ++i) {
    if (ct != sd.end() && ct->second.NumElements() == n_layers) {
      m.confidence_thresholds.push_back(ct->second.values[i]);
    } else {
      const double th = 0.8 + 0.1 * std::exp(-4.0 * i / n_layers);
      m.confidence_thresholds.push_back(static_cast<float>(std::clamp(th, 0.0, 1.0)));
    }
  }
}

LightGlue::~LightGlue() = default;

int LightGlue::num_layers() const { return impl_->n_layers; }

std::vector<Match> LightGlue::MatchFeatures(const Features& features0, const Features& features1) {
  return Run(features0, features1).matches;
}

LightGlueResult LightGlue::Run(const Features& f0, const Features& f1) {
  const Impl& net = *impl_;
  const int64_t m = static_cast<int64_t>(f0.size()), n = static_cast<int64_t>(f1.size());
  LightGlueResult result;
  result.matches0.assign(m, -1);
  result.matches1.assign(n, -1);
  result.matching_scores0.assign(m, 0.f);
  result.matching_scores1.assign(n, 0.f);
  result.prune0.assign(m, net.n_layers);
  result.prune1.assign(n, net.n_layers);
  if (m == 0 || n == 0) return result;

  for (const Features* f : {&f0, &f1}) {
    if (f->descriptors.type() != CV_32F || f->descriptors.cols != kDim ||
        f->descriptors.rows != static_cast<int>(f->size()))
      throw Error("LightGlue", "features",
                  "needs one CV_32F row of 256 values per keypoint (SuperPoint descriptors), got " +
                      std::to_string(f->descriptors.rows) + " x " + std::to_string(f->descriptors.cols) +
                      " of type " + std::to_string(f->descriptors.type()));
    if (f->image_size.width <= 0 || f->image_size.height <= 0)
      throw Error("LightGlue", "features", "image_size must be set (keypoints are normalised by it)");
  }

  c10::InferenceMode guard;
  at::internal::lazy_init_num_threads();  // oneDNN's GEMMs use this thread's OpenMP team: torch's size
  auto keypoints = [](const Features& f) {
    at::Tensor k = at::empty({1, static_cast<int64_t>(f.size()), 2}, at::kFloat);
    float* p = k.data_ptr<float>();
    for (size_t i = 0; i < f.size(); ++i) {
      p[2 * i] = f.keypoints_px[i].x;
      p[2 * i + 1] = f.keypoints_px[i].y;
    }
    // normalize_keypoints: (kpts - size / 2) / (max(size) / 2), size = (w, h).
    at::Tensor size = at::tensor({static_cast<float>(f.image_size.width), static_cast<float>(f.image_size.height)})
                          .unsqueeze(0);
    at::Tensor shift = size / 2;
    at::Tensor scale = std::get<0>(size.max(-1)) / 2;
    return (k - shift.unsqueeze(-2)) / scale.unsqueeze(-1).unsqueeze(-1);
  };
  auto descriptors = [](const Features& f) {
    cv::Mat d = f.descriptors.isContinuous() ? f.descriptors : f.descriptors.clone();
    return at::from_blob(d.data, {1, d.rows, kDim}, at::kFloat).clone();
  };
  auto posenc = [&](const at::Tensor& k) {
    at::Tensor projected = at::linear(k, net.posenc_wr);
    at::Tensor emb = at::stack({at::cos(projected), at::sin(projected)}, 0).unsqueeze(-3);
    return emb.repeat_interleave(2, -1);
  };
  at::Tensor desc0 = descriptors(f0), desc1 = descriptors(f1);
  at::Tensor enc0 = posenc(keypoints(f0)), enc1 = posenc(keypoints(f1));

  const bool early_stop = options_.adaptive && options_.depth_confidence > 0;
  const bool pruning = options_.adaptive && options_.width_confidence > 0;
  at::Tensor ind0 = at::arange(m, at::kLong).unsqueeze(0), ind1 = at::arange(n, at::kLong).unsqueeze(0);
  at::Tensor prune0 = at::ones_like(ind0), prune1 = at::ones_like(ind1);
  at::Tensor token0, token1;

  auto pruning_mask = [&](const at::Tensor& confidences, const at::Tensor& scores, int layer) {
    at::Tensor keep = scores > (1 - options_.width_confidence);
    if (confidences.defined()) keep = keep | (confidences <= net.confidence_thresholds[layer]);
    return keep;
  };

  int i = 0;
  for (i = 0; i < net.n_layers; ++i) {
    if (desc0.size(1) == 0 || desc1.size(1) == 0) break;
    desc0 = net.self_blocks[i](desc0, enc0);
    desc1 = net.self_blocks[i](desc1, enc1);
    std::tie(desc0, desc1) = net.cross_blocks[i](desc0, desc1);
    if (i == net.n_layers - 1) continue;
    if (early_stop) {
      token0 = at::sigmoid(net.token[i](desc0)).squeeze(-1);
      token1 = at::sigmoid(net.token[i](desc1)).squeeze(-1);
      at::Tensor confidences = at::cat({token0, token1}, -1);
      const float threshold = net.confidence_thresholds[i];
      at::Tensor ratio = 1.0 - (confidences < threshold).to(at::kFloat).sum() / static_cast<double>(m + n);
      if ((ratio > options_.depth_confidence).item<bool>()) break;
    }
    if (pruning) {
      at::Tensor keep0 = at::where(pruning_mask(token0, net.assignment[i].Matchability(desc0), i))[1];
      ind0 = ind0.index_select(1, keep0);
      desc0 = desc0.index_select(1, keep0);
      enc0 = enc0.index_select(-2, keep0);
      prune0.index_put_({at::indexing::Slice(), ind0}, prune0.index({at::indexing::Slice(), ind0}) + 1);
      at::Tensor keep1 = at::where(pruning_mask(token1, net.assignment[i].Matchability(desc1), i))[1];
      ind1 = ind1.index_select(1, keep1);
      desc1 = desc1.index_select(1, keep1);
      enc1 = enc1.index_select(-2, keep1);
      prune1.index_put_({at::indexing::Slice(), ind1}, prune1.index({at::indexing::Slice(), ind1}) + 1);
    }
  }
  const int last = std::min(i, net.n_layers - 1);
  result.stop_layer = last + 1;
  if (pruning) {
    result.prune0 = ToIntVector(prune0[0]);
    result.prune1 = ToIntVector(prune1[0]);
  }
  if (desc0.size(1) == 0 || desc1.size(1) == 0) return result;

  at::Tensor scores = net.assignment[last](desc0, desc1);
  // filter_matches
  at::Tensor core = scores.slice(1, 0, -1).slice(2, 0, -1);
  auto [max0_values, max0_indices] = core.max(2);
  auto [max1_values, max1_indices] = core.max(1);
  at::Tensor mm0 = max0_indices, mm1 = max1_indices;
  at::Tensor indices0 = at::arange(mm0.size(1), at::kLong).unsqueeze(0);
  at::Tensor indices1 = at::arange(mm1.size(1), at::kLong).unsqueeze(0);
  at::Tensor mutual0 = indices0 == mm1.gather(1, mm0);
  at::Tensor mutual1 = indices1 == mm0.gather(1, mm1);
  at::Tensor max0_exp = max0_values.exp();
  at::Tensor zero = at::zeros({}, max0_exp.options());
  at::Tensor mscores0 = at::where(mutual0, max0_exp, zero);
  at::Tensor mscores1 = at::where(mutual1, mscores0.gather(1, mm1), zero);
  at::Tensor valid0 = mutual0 & (mscores0 > options_.filter_threshold);
  at::Tensor valid1 = mutual1 & valid0.gather(1, mm1);
  mm0 = at::where(valid0, mm0, at::full({}, -1, at::kLong));
  mm1 = at::where(valid1, mm1, at::full({}, -1, at::kLong));

  // Back to the original indices.
  const std::vector<int> rows0 = ToIntVector(ind0[0]), cols1 = ToIntVector(ind1[0]);
  const std::vector<int> m0v = ToIntVector(mm0[0]), m1v = ToIntVector(mm1[0]);
  const std::vector<float> s0v = ToFloatVector(mscores0[0]), s1v = ToFloatVector(mscores1[0]);
  for (size_t r = 0; r < rows0.size(); ++r) {
    result.matching_scores0[rows0[r]] = s0v[r];
    if (m0v[r] >= 0) {
      result.matches0[rows0[r]] = cols1[m0v[r]];
      result.matches.push_back({rows0[r], cols1[m0v[r]], s0v[r]});
    }
  }
  for (size_t c = 0; c < cols1.size(); ++c) {
    result.matching_scores1[cols1[c]] = s1v[c];
    if (m1v[c] >= 0) result.matches1[cols1[c]] = rows0[m1v[c]];
  }
  at::Tensor la = scores[0].contiguous();
  result.log_assignment = cv::Mat(static_cast<int>(la.size(0)), static_cast<int>(la.size(1)), CV_32F);
  std::memcpy(result.log_assignment.data, la.data_ptr<float>(), la.numel() * sizeof(float));
  result.rows0 = rows0;
  result.cols1 = cols1;
  return result;
}

void SaveStateDict(const std::filesystem::path& path, const StateDict& state) {
  c10::Dict<std::string, at::Tensor> dict;
  for (const auto& [key, value] : state) dict.insert(key, detail::ToTensor(value));
  const std::vector<char> bytes = torch::jit::pickle_save(c10::IValue(dict));
  WriteFileAtomic(path, std::string_view(bytes.data(), bytes.size()));
}

}  // namespace egonav::features
