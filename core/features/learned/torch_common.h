// Internal to egonav_features_learned (includes ATen): converting checkpoint
// arrays to tensors, checking a checkpoint against the expected key shapes,
// and the one-time runtime setup.
#pragma once

#include <malloc.h>

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include "core/features/learned/state_dict.h"
#include "core/util/error.h"

namespace egonav::features::detail {

inline void ConfigureTorchRuntime(int threads) {
  static std::once_flag malloc_once;
  std::call_once(malloc_once, [] {
    // Keep large buffers in the heap and never give them back: freshly
    // mmapped pages on every frame cost several times the network itself.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, static_cast<int>(2147483647));
  });
  if (threads > 0 && at::get_num_threads() != threads) at::set_num_threads(threads);
}

inline at::Tensor ToTensor(const FloatArray& a) {
  return at::from_blob(const_cast<float*>(a.values.data()), a.shape, at::kFloat).clone();
}

inline FloatArray ToArray(const at::Tensor& t) {
  at::Tensor c = t.to(at::kFloat).contiguous();
  FloatArray a;
  a.shape = c.sizes().vec();
  a.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return a;
}

struct ExpectedKey {
  std::string name;
  std::vector<int64_t> shape;
};

inline std::string ShapeText(const std::vector<int64_t>& shape) {
  FloatArray a;
  a.shape = shape;
  return a.ShapeString();
}

// Throws Error(what, path, ...) listing missing and mis-shaped keys, followed by `hint`.
inline void CheckKeys(const StateDict& sd, const std::vector<ExpectedKey>& expected, const std::string& what,
                      const std::string& path, const std::string& hint) {
  std::vector<std::string> missing, wrong;
  for (const ExpectedKey& k : expected) {
    auto it = sd.find(k.name);
    if (it == sd.end()) missing.push_back(k.name);
    else if (it->second.shape != k.shape)
      wrong.push_back(k.name + " is " + it->second.ShapeString() + ", expected " + ShapeText(k.shape));
  }
  if (missing.empty() && wrong.empty()) return;
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    const size_t shown = std::min<size_t>(v.size(), 6);
    for (size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + v[i];
    if (v.size() > shown) s += " and " + std::to_string(v.size() - shown) + " more";
    return s;
  };
  std::string problem;
  if (!missing.empty()) problem += std::to_string(missing.size()) + " missing key(s): " + join(missing);
  if (!wrong.empty()) problem += (problem.empty() ? "" : "; ") + std::string("wrong shapes: ") + join(wrong);
  throw Error(what, path, problem + ". " + hint);
}

}  // namespace egonav::features::detail
