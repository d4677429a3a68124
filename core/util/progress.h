// Progress reporting and cancellation for long jobs. Core functions take a
// `const Progress&`; the CLI prints a line on stderr, the GUI reads the same
// updates into a progress bar, and either can set the cancel flag.
//
//   std::atomic<bool> cancel{false};
//   egonav::Progress progress{StderrProgressLine(), &cancel};
//   for (...) progress.Update("vo", i, n);   // throws egonav::Cancelled if cancel is set
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace egonav {

// `total` <= 0 means unknown.
using ProgressCallback = std::function<void(std::string_view stage, int64_t done, int64_t total)>;

struct Progress {
  ProgressCallback report;                  // may be empty
  const std::atomic<bool>* cancel = nullptr;  // may be null

  // Reports and throws Cancelled if cancellation was requested.
  void Update(std::string_view stage, int64_t done, int64_t total) const;
  bool Cancelled() const { return cancel && cancel->load(); }
};

// A callback that rewrites one line on stderr at most ~10 times a second:
// "vo  1234/36000  3.4%  212 fps  eta 2m49s".
ProgressCallback StderrProgressLine();

// Ends a progress line left open on a terminal, so that what prints next on
// stderr (an error, a warning) starts on a line of its own; nothing otherwise.
void EndStderrProgressLine();

}  // namespace egonav
