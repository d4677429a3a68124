// Reading and writing NumPy .npy files (format 1.0 written; 1.0, 2.0 and 3.0
// read), C order, little-endian. Used for golden test data and for dumping
// intermediate arrays that Python tools inspect.
//
//   egonav::NpyArray a = egonav::ReadNpy("keypoints.npy");   // e.g. dtype "<f4", shape {N, 2}
//   std::vector<float> xy = a.Values<float>();                // throws unless dtype is float32
//   egonav::WriteNpy("out.npy", egonav::MakeNpy(xy, {n, 2}));  // atomic write
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/util/error.h"

namespace egonav {

struct NpyArray {
  std::string dtype;           // NumPy type string: "<f4", "<f8", "<i8", "<i4", "<i2", "<u2", "|u1", "|i1", "|b1"
  std::vector<int64_t> shape;  // empty = scalar
  std::vector<uint8_t> bytes;  // element data, C (row-major) order, little-endian

  int64_t NumElements() const;
  size_t ItemSize() const;  // bytes per element, from dtype

  // Copy of the elements as T; throws Error when dtype is not T's type.
  template <typename T>
  std::vector<T> Values() const;
};

// The NumPy type string of T (float -> "<f4", int64_t -> "<i8", uint8_t -> "|u1", ...).
template <typename T>
std::string NpyDtype();
template <> std::string NpyDtype<float>();
template <> std::string NpyDtype<double>();
template <> std::string NpyDtype<int64_t>();
template <> std::string NpyDtype<int32_t>();
template <> std::string NpyDtype<int16_t>();
template <> std::string NpyDtype<uint16_t>();
template <> std::string NpyDtype<uint8_t>();
template <> std::string NpyDtype<int8_t>();
template <> std::string NpyDtype<bool>();

// Builds an array; throws when the product of `shape` differs from values.size().
template <typename T>
NpyArray MakeNpy(const std::vector<T>& values, std::vector<int64_t> shape);

// Throws egonav::Error naming `path` for a missing file, a bad magic string, an
// unsupported dtype (big-endian, object, structured), Fortran order or a
// truncated body.
NpyArray ReadNpy(const std::filesystem::path& path);

// Writes format 1.0 (header padded to a multiple of 64 bytes) via temp + rename.
void WriteNpy(const std::filesystem::path& path, const NpyArray& array);

}  // namespace egonav
