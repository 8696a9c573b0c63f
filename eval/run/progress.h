// Progress of a trial run: on a terminal, a bar redrawn in place; otherwise (a log file,
// a Slurm job) one plain line every few tens of seconds. Both show the trials done, the
// rate, the estimated time left and each criterion's running success rate with its
// Wilson 95% interval.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "eval/io/trial_record.h"

namespace binpick::eval {

/// Everything a progress line shows.
struct ProgressState {
  std::int64_t done = 0;     ///< complete trials, including resumed ones.
  std::int64_t total = 0;    ///< trials in the shard.
  std::int64_t run_now = 0;  ///< trials completed by this process (for the rate).
  double elapsed_s = 0.0;    ///< since this process started running trials.
  std::vector<std::string> criteria;
  std::vector<std::int64_t> trials;     ///< per criterion, including resumed ones.
  std::vector<std::int64_t> successes;  ///< per criterion.
};

/// One progress line, without newline. With `bar`, starts with a 20-character bar.
/// E.g. "[#########-----------] 93/200 2.4 trials/s, 0:45 left | paper 94.6% [88.0, 97.7]".
/// The rate and time left are "-" until a trial of this process has completed.
std::string FormatProgress(const ProgressState& state, bool bar);

/// Seconds since an arbitrary origin (monotonic).
using ProgressClock = std::function<double()>;

/// Writes progress to `out` (not owned; null: does nothing). Not thread-safe: the
/// runner calls it under its lock.
class ProgressReporter {
 public:
  /// `terminal`: redraw one line with '\r' at most 10 times a second; otherwise print
  /// a line when `line_interval_s` has passed since the last one. `clock` defaults to
  /// std::chrono::steady_clock.
  ProgressReporter(std::FILE* out, bool terminal, double line_interval_s, std::int64_t total,
                   std::vector<std::string> criteria, ProgressClock clock = nullptr);

  /// Counts records of trials completed before this process (resumed): no rate effect.
  void AddResumed(const std::vector<TrialRecord>& records);
  /// One trial of this process completed with these records (one per criterion).
  void TrialDone(const std::vector<TrialRecord>& records);
  /// The final line (always printed), ending with a newline.
  void Finish();

  const ProgressState& state() const { return state_; }

 private:
  void Count(const std::vector<TrialRecord>& records);
  void Emit(bool force);

  std::FILE* out_;
  bool terminal_;
  double line_interval_s_;
  ProgressClock clock_;
  double start_s_;
  double last_emit_s_;
  bool emitted_ = false;
  ProgressState state_;
};

}  // namespace binpick::eval
