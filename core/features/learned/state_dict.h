// Reading PyTorch checkpoints (files written by Python's `torch.save`) without
// torch: the zip format (PyTorch >= 1.6) and the legacy format (before 1.6),
// holding a dict or an OrderedDict (a raw `model.state_dict()`) of tensors,
// optionally nested under "state_dict" or "model". This is what the official
// `superpoint_v1.pth` (legacy format) and `superpoint_lightglue.pth` (zip,
// OrderedDict) are; torch::pickle_load rejects both.
//
//   egonav::features::StateDict sd = egonav::features::LoadStateDict(path, "SuperPoint weights");
//   const egonav::features::FloatArray& w = sd.at("conv1a.weight");  // shape {64, 1, 3, 3}
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace egonav::features {

// A float32 array in C order: one tensor of a checkpoint, or a dense intermediate.
struct FloatArray {
  std::vector<int64_t> shape;
  std::vector<float> values;

  int64_t NumElements() const;
  std::string ShapeString() const;  // "64x1x3x3"
};

using StateDict = std::map<std::string, FloatArray>;

// Throws egonav::Error(what, path, ...) for a missing, truncated or foreign file.
// Non-tensor entries are skipped.
StateDict LoadStateDict(const std::filesystem::path& path, const std::string& what);

// Same, from the bytes of a file (`where` names it in errors).
StateDict ParseStateDict(const std::string& bytes, const std::string& what, const std::string& where);

}  // namespace egonav::features
