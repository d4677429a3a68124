#include "ui/app/workers.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "core/util/error.h"

namespace egonav::ui {

void LowerThisThreadPriority(int nice_increment) {
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  errno = 0;
  const int current = getpriority(PRIO_PROCESS, tid);
  if (errno == 0) setpriority(PRIO_PROCESS, tid, std::min(19, current + nice_increment));
}

Job::~Job() {
  cancel_ = true;
  Join();
}

void Job::Start(std::string name, std::function<void(const Progress&)> work) {
  if (running()) throw Error("job", name, "another job is running (" + Snapshot().name + ")");
  Join();
  cancel_ = false;
  {
    std::lock_guard lock(mu_);
    snap_ = JobSnapshot{name, "starting", 0, 0, true};
    outcome_.reset();
  }
  thread_ = std::thread([this, work = std::move(work)] {
    Progress progress{[this](std::string_view stage, int64_t done, int64_t total) {
                        std::lock_guard lock(mu_);
                        snap_.stage = std::string(stage);
                        snap_.done = done;
                        snap_.total = total;
                      },
                      &cancel_};
    std::string outcome;
    try {
      work(progress);
    } catch (const Cancelled& e) {
      // What the cancelled work left is said with it ("hdf5 had been written and stays ...").
      outcome = e.note().empty() ? "cancelled" : "cancelled; " + e.note();
    } catch (const std::exception& e) {
      outcome = e.what();
    }
    std::lock_guard lock(mu_);
    snap_.running = false;
    outcome_ = outcome;
  });
}

JobSnapshot Job::Snapshot() const {
  std::lock_guard lock(mu_);
  return snap_;
}

std::optional<std::string> Job::TakeOutcome() {
  std::lock_guard lock(mu_);
  if (snap_.running) return std::nullopt;
  auto out = outcome_;
  outcome_.reset();
  return out;
}

void Job::Join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace egonav::ui
