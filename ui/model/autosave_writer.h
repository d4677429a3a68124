// Writes autosaves on a background thread, so that the studio's frame never
// waits while a long session is serialised (a 10-minute 60 fps session is a
// 13 MB file, about 0.2 s to write on 2 cores: a visible stall every time
// the edits were autosaved).
//
// One file is written at a time. A request made while one is being written
// waits, and a newer request replaces a waiting one (only the newest edits
// matter). Each write is atomic (temporary file, then rename), so a crash
// mid-write leaves the previous autosave.
//
//   AutosaveWriter writer;
//   writer.Submit(doc.session, AutosavePath(doc.path));   // copies the session
//   writer.Wait();                  // before removing or replacing that file
//   if (std::string e = writer.TakeError(); !e.empty()) Notify(e);
#pragma once

#include <condition_variable>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/dataset/session.h"

namespace egonav::ui {

class AutosaveWriter {
 public:
  AutosaveWriter() = default;
  // Finishes the write in progress; a request still waiting is dropped
  // (whoever destroys the writer has already decided about the edits:
  // saved, discarded, or kept by a last synchronous autosave).
  ~AutosaveWriter();
  AutosaveWriter(const AutosaveWriter&) = delete;
  AutosaveWriter& operator=(const AutosaveWriter&) = delete;

  // Queues `session` to be written to `target` (the thread starts on the
  // first request).
  void Submit(dataset::Session session, std::filesystem::path target);
  // Blocks until nothing is being written or waiting: `target` then holds
  // the last submitted session, unless that write failed (TakeError).
  void Wait();
  // The last failed write's error since the previous call ("" if none).
  std::string TakeError();

  // Tests: runs on the writer's thread before each write (to hold a write in
  // flight). Set before the first Submit.
  std::function<void()> before_write;

 private:
  struct Request {
    dataset::Session session;
    std::filesystem::path target;
  };
  void Run();

  std::mutex mu_;
  std::condition_variable wake_, idle_;
  std::optional<Request> waiting_;
  bool writing_ = false;
  bool stop_ = false;
  std::string error_;
  std::thread thread_;
};

}  // namespace egonav::ui
