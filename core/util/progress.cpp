#include "core/util/progress.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <memory>

#include "core/util/error.h"

namespace egonav {
namespace {
// A terminal's progress line is left open (no newline) between updates;
// whatever prints next on stderr must end it first.
std::atomic<bool> g_line_open{false};
}  // namespace

void EndStderrProgressLine() {
  if (g_line_open.exchange(false)) std::fprintf(stderr, "\n");
}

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
      if (!state->stage.empty()) EndStderrProgressLine();
      state->stage = std::string(stage);
      state->stage_start = now;
      state->last_print = Clock::time_point{};
    }
    bool finished = total > 0 && done >= total;
    if (!finished && now - state->last_print < interval) return;
    state->last_print = now;
    const double elapsed = std::chrono::duration<double>(now - state->stage_start).count();
    // The first half second's rate is mostly start-up: no rate, no ETA yet.
    const bool rate_known = elapsed >= 0.5 && done > 0;
    const double rate = rate_known ? done / elapsed : 0.0;
    char rate_text[32] = "   --/s";
    if (rate_known) std::snprintf(rate_text, sizeof rate_text, "%6.1f/s", rate);
    if (total > 0) {
      char eta_text[32] = "eta --";
      if (finished) {
        std::snprintf(eta_text, sizeof eta_text, "in %.1f s", elapsed);  // what a log reader wants at the end
      } else if (rate_known) {
        const int eta_s = static_cast<int>((total - done) / rate);
        std::snprintf(eta_text, sizeof eta_text, "eta %dm%02ds", eta_s / 60, eta_s % 60);
      }
      std::fprintf(stderr, "%s%-8s %lld/%lld  %5.1f%%  %s  %s%s", start, state->stage.c_str(),
                   static_cast<long long>(done), static_cast<long long>(total), 100.0 * done / total, rate_text,
                   eta_text, end);
    } else {
      std::fprintf(stderr, "%s%-8s %lld  %s%s", start, state->stage.c_str(), static_cast<long long>(done),
                   rate_text, end);
    }
    g_line_open = *start != 0;
    if (finished) {
      EndStderrProgressLine();
      state->stage.clear();
    }
    std::fflush(stderr);
  };
}

}  // namespace egonav
