#include "core/util/progress.h"

#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <memory>

#include "core/util/error.h"

namespace egonav {

void Progress::Update(std::string_view stage, int64_t done, int64_t total) const {
  if (report) report(stage, done, total);
  if (Cancelled()) throw egonav::Cancelled();
}

ProgressCallback StderrProgressLine() {
  using Clock = std::chrono::steady_clock;
  struct State {
    std::string stage;
    Clock::time_point stage_start, last_print;
  };
  auto state = std::make_shared<State>();
  // On a terminal the line is rewritten in place; in a log file (CI, batch
  // jobs) a fresh line every 5 s keeps the log readable.
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  const auto interval = terminal ? std::chrono::milliseconds(100) : std::chrono::milliseconds(5000);
  const char* start = terminal ? "\r" : "";
  const char* end = terminal ? "   " : "\n";
  return [state, interval, start, end](std::string_view stage, int64_t done, int64_t total) {
    auto now = Clock::now();
    if (state->stage != stage) {
      if (!state->stage.empty() && *start) std::fprintf(stderr, "\n");
      state->stage = std::string(stage);
      state->stage_start = now;
      state->last_print = Clock::time_point{};
    }
    bool finished = total > 0 && done >= total;
    if (!finished && now - state->last_print < interval) return;
    state->last_print = now;
    double elapsed = std::chrono::duration<double>(now - state->stage_start).count();
    double rate = elapsed > 0 ? done / elapsed : 0.0;
    if (total > 0) {
      double eta = rate > 0 ? (total - done) / rate : 0.0;
      std::fprintf(stderr, "%s%-8s %lld/%lld  %5.1f%%  %6.1f/s  eta %dm%02ds%s", start, state->stage.c_str(),
                   static_cast<long long>(done), static_cast<long long>(total),
                   100.0 * done / total, rate, static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, end);
    } else {
      std::fprintf(stderr, "%s%-8s %lld  %6.1f/s%s", start, state->stage.c_str(), static_cast<long long>(done),
                   rate, end);
    }
    if (finished) {
      if (*start) std::fprintf(stderr, "\n");
      state->stage.clear();
    }
    std::fflush(stderr);
  };
}

}  // namespace egonav
