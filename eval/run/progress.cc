#include "eval/run/progress.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "eval/stats/statistics.h"

namespace binpick::eval {
namespace {

std::string Duration(double seconds) {
  const auto total = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%lld:%02lld:%02lld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lld:%02lld", total / 60, total % 60);
  }
  return buffer;
}

}  // namespace

std::string FormatProgress(const ProgressState& state, bool bar) {
  std::string line;
  char buffer[128];
  if (bar) {
    constexpr int kWidth = 20;
    const double fraction =
        state.total > 0 ? static_cast<double>(state.done) / static_cast<double>(state.total) : 1.0;
    const int filled = std::clamp(static_cast<int>(fraction * kWidth), 0, kWidth);
    line = "[" + std::string(static_cast<size_t>(filled), '#') +
           std::string(static_cast<size_t>(kWidth - filled), '-') + "] ";
  }
  std::snprintf(buffer, sizeof buffer, "%lld/%lld", static_cast<long long>(state.done),
                static_cast<long long>(state.total));
  line += buffer;
  if (state.run_now > 0 && state.elapsed_s > 0.0) {
    const double rate = static_cast<double>(state.run_now) / state.elapsed_s;
    const double left = static_cast<double>(state.total - state.done) / rate;
    std::snprintf(buffer, sizeof buffer, " %.2f trials/s, %s left", rate, Duration(left).c_str());
    line += buffer;
  } else {
    line += " - trials/s, - left";
  }
  for (size_t c = 0; c < state.criteria.size(); ++c) {
    line += (c == 0 ? " | " : "; ") + state.criteria[c];
    if (state.trials[c] == 0) {
      line += " -";
      continue;
    }
    const Interval w = WilsonInterval(state.successes[c], state.trials[c]);
    std::snprintf(
        buffer, sizeof buffer, " %.1f%% [%.1f, %.1f]",
        100.0 * static_cast<double>(state.successes[c]) / static_cast<double>(state.trials[c]),
        100.0 * w.lo, 100.0 * w.hi);
    line += buffer;
  }
  return line;
}

ProgressReporter::ProgressReporter(std::FILE* out, bool terminal, double line_interval_s,
                                   std::int64_t total, std::vector<std::string> criteria,
                                   ProgressClock clock)
    : out_(out), terminal_(terminal), line_interval_s_(line_interval_s), clock_(std::move(clock)) {
  if (!clock_) {
    clock_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
  }
  start_s_ = clock_();
  last_emit_s_ = start_s_;
  state_.total = total;
  state_.trials.assign(criteria.size(), 0);
  state_.successes.assign(criteria.size(), 0);
  state_.criteria = std::move(criteria);
}

void ProgressReporter::Count(const std::vector<TrialRecord>& records) {
  for (const TrialRecord& r : records) {
    const auto it = std::find(state_.criteria.begin(), state_.criteria.end(), r.criterion);
    if (it == state_.criteria.end()) continue;
    const auto c = static_cast<size_t>(it - state_.criteria.begin());
    ++state_.trials[c];
    if (r.IsSuccess()) ++state_.successes[c];
  }
}

void ProgressReporter::AddResumed(const std::vector<TrialRecord>& records) {
  Count(records);
  state_.done =
      state_.trials.empty() ? 0 : *std::max_element(state_.trials.begin(), state_.trials.end());
}

void ProgressReporter::TrialDone(const std::vector<TrialRecord>& records) {
  Count(records);
  ++state_.done;
  ++state_.run_now;
  Emit(false);
}

void ProgressReporter::Emit(bool force) {
  if (out_ == nullptr) return;
  const double now = clock_();
  state_.elapsed_s = now - start_s_;
  const double interval = terminal_ ? 0.1 : line_interval_s_;
  if (!force && emitted_ && now - last_emit_s_ < interval) return;
  last_emit_s_ = now;
  emitted_ = true;
  if (terminal_) {
    std::fprintf(out_, "\r%s\x1b[K", FormatProgress(state_, true).c_str());
  } else {
    std::fprintf(out_, "%s\n", FormatProgress(state_, false).c_str());
  }
  std::fflush(out_);
}

void ProgressReporter::Finish() {
  if (out_ == nullptr) return;
  Emit(true);
  if (terminal_) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace binpick::eval
