#include "sweeps/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace oilc {
namespace {

double quiet_from_environment(double fallback) {
  const char* text = std::getenv("OILC_PROGRESS_AFTER");
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v < 0.0) {
    throw InputError("OILC_PROGRESS_AFTER",
                     std::string("must be a number of seconds >= 0, got '") + text + "'");
  }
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
  std::snprintf(line, sizeof line, "%s: %5.1f%% (%ld/%ld), %.1f s elapsed, about %.0f s left\n",
                label_.c_str(), 100.0 * fraction, done, total_, elapsed, eta);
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

namespace {

// Mirrors the auto choice of analyse_spectrum (analysis/iteration_model.cc): the dense route
// for SS/DS-varying k_f, the printed terminal, and a turning plane with per-axis gains or a
// plant that is not the model; a polynomial route otherwise. A wrong guess only makes the
// estimate wrong, never a result.
std::string human_seconds(double s) {
  std::ostringstream os;
  os.precision(2);
  if (s < 120)
    os << s << " s";
  else if (s < 7200)
    os << s / 60 << " min";
  else if (s < 48 * 3600)
    os << s / 3600 << " h";
  else
    os << s / 86400 << " days";
  return os.str();
}

std::string human_bytes(double b) {
  std::ostringstream os;
  os.precision(3);
  if (b < 1024.0 * 1024)
    os << b / 1024 << " KiB";
  else if (b < 1024.0 * 1024 * 1024)
    os << b / (1024.0 * 1024) << " MiB";
  else
    os << b / (1024.0 * 1024 * 1024) << " GiB";
  return os.str();
}

double env_limit(const char* name, double fallback) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || !(v > 0.0)) {
    throw InputError(name, std::string("must be a positive number, got '") + text + "'");
  }
  return v;
}

}  // namespace

WorkEstimate spectrum_cost(const IterationModel& m, SpectrumMethod method, bool norms, int max_power) {
  WorkEstimate e;
  const double n = static_cast<double>(std::max(m.n, 1));
  const double d = static_cast<double>(iteration_matrix_dimension(m));
  const SpectrumRoute path = spectrum_route(m, method);
  // Two decoupled axes (a plane without turning) are two matrices of half the dimension.
  const bool two_axes = m.needs_plane() && m.turn_angle == 0.0;
  const double block = two_axes ? d / 2.0 : d;
  const double blocks = two_axes ? 2.0 : 1.0;
  std::ostringstream route;
  if (path == SpectrumRoute::kDense) {
    e.flops = blocks * 10.0 * block * block * block;
    e.memory_bytes = dense_route_memory_bytes(static_cast<long>(block));
    route << "dense " << static_cast<long>(block) << " x " << static_cast<long>(block)
          << (two_axes ? ", two axes" : "");
  } else if (path == SpectrumRoute::kArnoldi) {
    // Two runs (analysis/arnoldi.h) of a few hundred operator products each; a product
    // propagates every coordinate through n step maps of (states per waypoint)^2 work.
    const double per_waypoint = d / n;
    e.flops = kArnoldiProducts * 2.0 * d * per_waypoint * per_waypoint;
    e.memory_bytes = 8.0 * d * kArnoldiSubspace;
    route << "matrix-free Arnoldi, dimension " << static_cast<long>(d);
  } else {
    e.flops = blocks * kPolynomialFlopsPerWaypoint * n;
    e.memory_bytes = 64.0 * n * blocks;
    route << "polynomial, n = " << m.n;
  }
  if (norms && path != SpectrumRoute::kArnoldi) {  // the matrix is built (not by Arnoldi): ||A||_2 and up to
                                                   // max_power products and SVDs
    e.flops += d * d * d * (4.0 + 6.0 * std::max(max_power, 0));
    e.memory_bytes = std::max(e.memory_bytes, 4.0 * 8.0 * d * d);
    route << " + ||A||_2 and up to " << max_power << " powers of the " << static_cast<long>(d) << " x "
          << static_cast<long>(d) << " matrix";
  }
  e.route = route.str();
  return e;
}

WorkEstimate repeated(const WorkEstimate& each, double count, bool memory_adds) {
  WorkEstimate e = each;
  e.flops *= count;
  e.output_bytes *= count;
  if (memory_adds) e.memory_bytes *= count;
  std::ostringstream os;
  os.precision(6);
  os << count << " x (" << each.route << ")";
  e.route = os.str();
  return e;
}

WorkLimits work_limits() {
  WorkLimits l;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0)
    l.memory_bytes = std::min(l.memory_bytes, 0.5 * static_cast<double>(pages) * page);
  l.seconds = env_limit("OILC_LIMIT_SECONDS", l.seconds);
  l.memory_bytes = env_limit("OILC_LIMIT_MEMORY_BYTES", l.memory_bytes);
  l.output_bytes = env_limit("OILC_LIMIT_OUTPUT_BYTES", l.output_bytes);
  return l;
}

void require_feasible(const WorkEstimate& e, const std::string& parameter, bool force, std::ostream& log,
                      const std::string& label, const WorkLimits& limits) {
  std::string over;
  if (e.seconds() > limits.seconds) {
    over = "about " + human_seconds(e.seconds()) + " of arithmetic, more than the limit of " +
           human_seconds(limits.seconds);
  } else if (e.memory_bytes > limits.memory_bytes) {
    over = "about " + human_bytes(e.memory_bytes) + " of memory, more than the limit of " +
           human_bytes(limits.memory_bytes);
  } else if (e.output_bytes > limits.output_bytes) {
    over = "about " + human_bytes(e.output_bytes) + " of output, more than the limit of " +
           human_bytes(limits.output_bytes);
  }
  if (!over.empty() && !force) {
    throw WorkLimitError(parameter,
                         "this needs " + over + " (estimated from " + e.route + "); --force runs it anyway");
  }
  if (!over.empty() || e.seconds() > kEstimateShownAbove) {
    log << label << ": estimated " << human_seconds(e.seconds()) << ", " << human_bytes(e.memory_bytes)
        << " of memory"
        << (e.output_bytes > 0 ? ", " + human_bytes(e.output_bytes) + " of output" : std::string()) << " ("
        << e.route << ")" << (over.empty() ? "" : "; over the limit, run because of --force") << "\n"
        << std::flush;
  }
}

}  // namespace oilc
