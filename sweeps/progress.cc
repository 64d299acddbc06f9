#include "sweeps/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {
namespace {

double quiet_from_environment(double fallback) {
  const char* text = std::getenv("OILC_PROGRESS_AFTER");
  if (text == nullptr || *text == '\0') return fallback;
  const double v = parse_real("OILC_PROGRESS_AFTER", text);  // finite, or refused by name
  if (v < 0.0)
    throw InputError("OILC_PROGRESS_AFTER", std::string("must be seconds >= 0, got '") + text + "'");
  return v;
}

}  // namespace

Progress::Progress(std::ostream& out, std::string label, long total, bool enabled, double quiet_seconds,
                   double interval_seconds)
    : out_(out),
      label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      quiet_(enabled ? quiet_from_environment(quiet_seconds) : quiet_seconds),
      interval_(interval_seconds),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::set_done(long done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (elapsed < quiet_ || (printed_ && since < interval_)) return;
  const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  char line[256];
  if (fraction > 0) {
    std::snprintf(line, sizeof line, "%s: %5.1f%% (%ld/%ld), %.1f s elapsed, about %.0f s left\n",
                  label_.c_str(), 100.0 * fraction, done, total_, elapsed, eta);
  } else {  // nothing done yet: no rate to estimate the rest from
    std::snprintf(line, sizeof line, "%s: %5.1f%% (%ld/%ld), %.1f s elapsed\n", label_.c_str(), 0.0, done,
                  total_, elapsed);
  }
  out_ << line << std::flush;
  printed_ = true;
  last_ = now;
}

void Progress::finish() {
  if (!enabled_ || !printed_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char line[256];
  std::snprintf(line, sizeof line, "%s: done, %ld in %.1f s\n", label_.c_str(), total_, elapsed);
  out_ << line << std::flush;
}

void StagedProgress::update(const std::string& stage, long done, long total) {
  if (!lines_ || stage != stage_) {
    if (lines_) lines_->finish();
    lines_ = std::make_unique<Progress>(out_, label_ + " (" + stage + ")", total, enabled_);
    stage_ = stage;
  }
  lines_->set_done(done);
}

void StagedProgress::finish() {
  if (lines_) lines_->finish();
}

}  // namespace oilc
