// Batch processing of many videos: a folder or a manifest in, one `egonav
// process` output folder per video out. Resumable (a finished output, marked by
// its session.json, is skipped, with a warning when it was made with another
// preset, extractor or matcher; a partial one is redone), parallel (--jobs), and
// shardable for cluster job arrays (--shard i/N takes every N-th video).
//
//   auto items = ListBatchInputs("videos/", "out/");
//   items = SelectShard(items, 3, 8);
//   BatchReport report = RunBatch(items, process_options, {.jobs = 2}, progress);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/pipeline/process.h"

namespace egonav::pipeline {

struct BatchItem {
  std::filesystem::path input;       // video file or image folder
  std::filesystem::path output_dir;  // where its session goes
};

struct BatchOptions {
  int jobs = 1;            // videos processed at once
  bool overwrite = false;  // redo finished outputs too
  bool feature_logs = true;  // write each session's VO feature log (pipeline::FeatureLogPathFor)
  void Check() const;
};

struct BatchReport {
  int processed = 0;
  int skipped = 0;  // already finished
  int busy = 0;     // another run held the output folder (two runs over one root): left to it
  std::vector<std::pair<std::string, std::string>> failures;  // input, error
  // What the processed sessions said of what they replaced (edits kept as
  // session.previous.json), and skipped outputs made with other settings,
  // for the user to see.
  std::vector<std::string> warnings;
  // Per item, in the list's order: its output folder, and "processed",
  // "skipped", "busy" or "failed" ("" for one a cancel left undone). Output names
  // depend on the other inputs (clashing stems), so the JSON says them.
  struct Outcome {
    std::string input, output, result;
  };
  std::vector<Outcome> outcomes;
  // Cancelled (Ctrl+C): the report of what was done until then, whose items
  // not done have result "" (a script reads what finished without rescanning).
  bool cancelled = false;
  nlohmann::json ToJson() const;
};

// `source` is a folder (its video files, sorted by name; image-sequence
// subfolders are not searched) or a manifest text file: one input path per
// line, relative to the manifest's folder, optionally followed by a tab and an
// output name (a folder name: no '/'); a line starting with '#' is a comment.
// Output folders are `out_root/<name>`, named after the input's stem, made
// unique when two inputs share one; an input whose session is already in a
// folder there keeps that folder.
std::vector<BatchItem> ListBatchInputs(const std::filesystem::path& source,
                                       const std::filesystem::path& out_root);

// Items whose position k in the list has k % shard_count == shard_index.
std::vector<BatchItem> SelectShard(const std::vector<BatchItem>& items, int shard_index, int shard_count);
// Parses "i/N" (0 <= i < N); throws Error.
std::pair<int, int> ParseShard(const std::string& text);

// Failures of single videos are recorded, not thrown.
// Cancelling through `progress` ends it with the report so far, `cancelled` set.
BatchReport RunBatch(const std::vector<BatchItem>& items, const ProcessOptions& options,
                     const BatchOptions& batch, const Progress& progress = {});

}  // namespace egonav::pipeline
