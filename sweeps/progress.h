#pragma once
// Progress lines for long runs (what long work costs before it starts: sweeps/work_cost.h).
#include <chrono>
#include <memory>
#include <ostream>
#include <string>

namespace oilc {

/// Progress lines on a stream (stderr) for long runs: silent for the first `quiet_seconds`,
/// then one line every `interval_seconds` with the fraction done, elapsed time and ETA. The
/// environment variable OILC_PROGRESS_AFTER (seconds, >= 0) replaces `quiet_seconds`: 0 shows
/// progress from the start (batch logs, tests).
class Progress {
 public:
  Progress(std::ostream& out, std::string label, long total, bool enabled, double quiet_seconds = 3.0,
           double interval_seconds = 2.0);
  void set_done(long done);
  /// Prints a closing line if any progress line was printed.
  void finish();

 private:
  std::ostream& out_;
  std::string label_;
  long total_;
  bool enabled_;
  double quiet_, interval_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

/// Progress lines of work in named stages ("grid", "margin scale", ...): a Progress per stage,
/// the one before finished when the stage changes. `update` fits the progress callbacks of the
/// libraries below the sweeps (analysis/ does not print).
class StagedProgress {
 public:
  StagedProgress(std::ostream& out, std::string label, bool enabled)
      : out_(out), label_(std::move(label)), enabled_(enabled) {}
  void update(const std::string& stage, long done, long total);
  void finish();

 private:
  std::ostream& out_;
  std::string label_;
  bool enabled_;
  std::string stage_;
  std::unique_ptr<Progress> lines_;
};

}  // namespace oilc
