#include "ui/model/autosave_writer.h"

#include <exception>
#include <utility>

namespace egonav::ui {

AutosaveWriter::~AutosaveWriter() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
    waiting_.reset();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void AutosaveWriter::Submit(dataset::Session session, std::filesystem::path target) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    // The thread first: if it cannot start, nothing waits that Wait() would wait for.
    if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
    waiting_ = Request{std::move(session), std::move(target)};
  }
  wake_.notify_all();
}

void AutosaveWriter::Wait() {
  std::unique_lock<std::mutex> lock(mu_);
  idle_.wait(lock, [this] { return !writing_ && !waiting_; });
}

std::string AutosaveWriter::TakeError() {
  std::lock_guard<std::mutex> lock(mu_);
  return std::exchange(error_, {});
}

void AutosaveWriter::Run() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || waiting_; });
    if (stop_) break;
    Request request = std::move(*waiting_);
    waiting_.reset();
    writing_ = true;
    lock.unlock();
    std::string error;
    try {
      if (before_write) before_write();
      dataset::SaveSession(request.session, request.target);
    } catch (const std::exception& e) {
      error = e.what();
    }
    lock.lock();
    writing_ = false;
    if (!error.empty()) error_ = std::move(error);
    idle_.notify_all();
  }
  writing_ = false;
  idle_.notify_all();
}

}  // namespace egonav::ui
