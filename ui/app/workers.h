// One long job (processing a video, exporting episodes) on a worker thread.
// The job reports through egonav::Progress; the UI thread reads a snapshot
// each frame, can cancel, and collects the outcome once.
//
//   job.Start("process", [=](const Progress& p) { result = ProcessVideo(path, options, p); });
//   JobSnapshot s = job.Snapshot();          // stage, done/total, running
//   if (auto outcome = job.TakeOutcome()) ...  // "" on success, else the error line
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/util/progress.h"

namespace egonav::ui {

// Lowers the calling thread's CPU priority by `nice_increment` (Linux nice
// levels, per thread). Background caches call it first so that, on a machine
// with few cores, their work yields to the UI thread and the decoder instead
// of stretching the frame time. Best effort: failure changes nothing.
void LowerThisThreadPriority(int nice_increment);

struct JobSnapshot {
  std::string name, stage;
  int64_t done = 0, total = 0;
  bool running = false;
  double fraction() const { return total > 0 ? static_cast<double>(done) / total : 0.0; }
};

class Job {
 public:
  ~Job();
  // Throws Error if a job is already running.
  void Start(std::string name, std::function<void(const Progress&)> work);
  void Cancel() { cancel_ = true; }
  JobSnapshot Snapshot() const;
  bool running() const { return Snapshot().running; }
  // Once per finished job: "" on success, "cancelled", or the error line.
  std::optional<std::string> TakeOutcome();
  // Blocks until the job ends (scripts).
  void Join();

 private:
  mutable std::mutex mu_;
  JobSnapshot snap_;
  std::optional<std::string> outcome_;
  std::atomic<bool> cancel_{false};
  std::thread thread_;
};

}  // namespace egonav::ui
