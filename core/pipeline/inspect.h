// `egonav features` and `egonav match`: the extractor / matcher on one image or
// pair, written as NumPy arrays so that any user can compare egonav with
// another implementation (e.g. the original SuperPoint / LightGlue code).
//
// features OUT/: keypoints.npy (N,2 float32 x,y pixels), scores.npy (N float32),
//                descriptors.npy (N,D float32, or uint8 for binary descriptors)
// match OUT/:    keypoints0/1.npy, scores0/1.npy, descriptors0/1.npy as above,
//                matches.npy (M,2 int64 index0,index1), match_scores.npy (M float32),
//                matches0.npy (N0 int64, index in image 1 or -1), and for LightGlue
//                log_assignment.npy ((N0+1),(N1+1) float32 incl. dustbins; over the
//                points kept when width pruning is on: rows0.npy / cols1.npy map them)
#pragma once

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pipeline/process.h"

namespace egonav::pipeline {

// Reads an image as 8-bit grey; throws Error naming the file.
cv::Mat ReadGrayImage(const std::filesystem::path& path);

// Both throw Error, before extracting anything, when out_dir already holds
// arrays of this kind (any of the names above) and `overwrite` is false.
nlohmann::json WriteFeatures(const ProcessOptions& options, const std::filesystem::path& image,
                             const std::filesystem::path& out_dir, bool overwrite = false);
nlohmann::json WriteMatches(const ProcessOptions& options, const std::filesystem::path& image0,
                            const std::filesystem::path& image1, const std::filesystem::path& out_dir,
                            bool overwrite = false);

}  // namespace egonav::pipeline
