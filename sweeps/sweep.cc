#include "sweeps/sweep.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/noise.h"
#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/model_json.h"
#include "model/errors.h"
#include "model/limits.h"
#include "model/option_table.h"
#include "oilc_version.h"
#include "sweeps/progress.h"
#include "sweeps/threads.h"

namespace oilc {
namespace {

constexpr long kBlock = 2048;  // configurations computed in parallel before they are written

void append_number(std::string& s, double v) {
  if (!std::isfinite(v)) throw NumericalError("sweep produced a non-finite value");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  s += buf;
}

std::vector<std::string> columns(const SweepSpec& spec) {
  std::vector<std::string> c = {"config", "waypoints", "t_iter", "T", "kf", "kl", "b", "kxi"};
  if (spec.eigenvalues) {
    for (const char* x : {"eig", "re", "im", "abs"}) c.emplace_back(x);
  } else {
    c.emplace_back("spectral_radius");
  }
  if (spec.norms) {
    for (const char* x : {"norm2", "transient_peak", "transient_peak_power"}) c.emplace_back(x);
  }
  if (spec.noise_sigma) {
    for (const char* x : {"rms_offset", "stochastic_rms", "noise_stationary"}) c.emplace_back(x);
  }
  return c;
}

IterationModel configuration(const SweepSpec& spec, const std::vector<double>& v) {
  IterationModel m = spec.base;
  const double n = v[0];
  if (n != std::floor(n) || n < 1 || n > limits::kMaxAnalysisWaypoints) {
    std::ostringstream got;
    got.precision(12);
    got << n;
    throw InputError(
        "--waypoints",
        "must be an integer in [1, " + std::to_string(limits::kMaxAnalysisWaypoints) + "], got " + got.str());
  }
  m.n = static_cast<int>(n);
  // The swept duration is named as typed: --t is the waypoint duration T, not T_iter = n T.
  require_positive(spec.sweep_waypoint_duration ? "--t" : "--t-iter", v[1], "s");
  m.t_iter = spec.sweep_waypoint_duration ? v[1] * m.n : v[1];
  m.kf_ss = v[2];
  if (spec.kf_ds_follows_kf) m.kf_ds = v[2];
  m.kl_lateral = v[3];
  if (spec.kl_sagittal_follows_kl) m.kl_sagittal = v[3];
  m.b = v[4];
  m.kxi = v[5];
  return m;
}

std::string evaluate(const SweepSpec& spec, long index, const IterationModel& m) {
  const std::string prefix = sweep_row_prefix(index, m);
  std::string norms;
  if (spec.norms) {
    const Eigen::MatrixXd A = build_iteration_matrix(m);
    const TransientPeak t = transient_peak(A, spec.max_power);
    for (double x : {norm2(A), t.peak, static_cast<double>(t.at)}) {
      norms += ',';
      append_number(norms, x);
    }
  }
  if (spec.noise_sigma) {
    NoiseOptions o;
    o.sigma = *spec.noise_sigma;
    double rms = 0.0, stochastic = 0.0, stationary = 0.0;
    if (spectral_radius_of(m, spec.method) < 1.0) {
      try {
        const NoiseStatistics st = noise_statistics(m, o);
        rms = st.rms_offset;
        stochastic = st.rms_measured_error;
        stationary = 1.0;
      } catch (const NumericalError&) {
        // rho within rounding of 1 by the noise route's own matrix: no stationary statistics.
      }
    }
    for (double x : {rms, stochastic, stationary}) {
      norms += ',';
      append_number(norms, x);
    }
  }
  std::string out;
  if (spec.eigenvalues) {
    SpectrumOptions o;
    o.method = spec.method;
    o.norms = false;
    const SpectrumReport r = analyse_spectrum(m, o);
    for (size_t i = 0; i < r.eigenvalues.size(); ++i) {
      out += prefix;
      out += ',';
      append_number(out, static_cast<double>(i));
      for (double x : {r.eigenvalues[i].real(), r.eigenvalues[i].imag(), std::abs(r.eigenvalues[i])}) {
        out += ',';
        append_number(out, x);
      }
      out += norms;
      out += '\n';
    }
  } else {
    out = prefix;
    out += ',';
    append_number(out, spectral_radius_of(m, spec.method));
    out += norms;
    out += '\n';
  }
  return out;
}

nlohmann::json sidecar(const SweepSpec& spec, const Grid& grid) {
  nlohmann::json axes = nlohmann::json::object();
  for (const auto& a : grid.axes()) axes[a.name] = {{"text", a.text}, {"values", a.values}};
  IterationModel fixed = spec.base;
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["command"] = "sweep";
  j["swept"] = axes;
  j["fixed"] = model_json(fixed);
  j["fixed"].erase("waypoints");
  j["fixed"].erase("t_iter");
  j["fixed"].erase("waypoint_duration");
  j["fixed"].erase("b");
  j["fixed"].erase("kxi");
  j["fixed"].erase("kf_ss");
  j["fixed"].erase("kl_lateral");
  if (spec.kf_ds_follows_kf) j["fixed"]["kf_ds"] = "= kf";
  if (spec.kl_sagittal_follows_kl) j["fixed"]["kl_sagittal"] = "= kl";
  j["sweep_waypoint_duration"] = spec.sweep_waypoint_duration;
  j["method"] = spectrum_method_name(spec.method);
  j["rows"] = spec.eigenvalues ? "one per eigenvalue" : "one per configuration";
  j["norms"] = spec.norms;
  if (spec.norms) j["max_power"] = spec.max_power;
  if (spec.noise_sigma) j["noise_sigma"] = *spec.noise_sigma;
  j["columns"] = columns(spec);
  j["configurations"] = grid.size();
  j["units"] = {{"t_iter", "s"}, {"T", "s"}, {"b", "s"}, {"kxi", "1/s"}};
  return j;
}

}  // namespace

Grid sweep_grid(const SweepSpec& spec) {
  return Grid({parse_values("waypoints", spec.waypoints),
               parse_values(spec.sweep_waypoint_duration ? "T" : "t_iter", spec.duration),
               parse_values("kf", spec.kf), parse_values("kl", spec.kl), parse_values("b", spec.b),
               parse_values("kxi", spec.kxi)});
}

SweepOutcome run_sweep(const SweepSpec& spec, const std::string& csv_path) {
  if (csv_path.empty()) throw InputError("--output", "a sweep needs an output file");
  const auto limit = limit_threads(spec.threads);
  // Refuse an unusable output (or sidecar) path before any work, not after it.
  check_output_pair(csv_path);
  // The range of `oilc noise --sigma` (its row), named as the sweep's flag.
  if (spec.noise_sigma)
    require_option_value(option_row(noise_option_table(), "sigma"), *spec.noise_sigma, "--noise-sigma");
  const Grid grid = sweep_grid(spec);
  // Validate every value of every axis (the others at their first value) before any work.
  for (size_t a = 0; a < grid.axes().size(); ++a) {
    std::vector<double> v = grid.at(0);
    for (double x : grid.axes()[a].values) {
      v[a] = x;
      validate(configuration(spec, v));
    }
  }
  const ShardRange range = shard_range(grid.size(), spec.shard_index, spec.shard_count);
  const auto start = std::chrono::steady_clock::now();
  SweepOutcome outcome;
  outcome.configurations = range.end - range.begin;
  Progress progress(std::cerr, "oilc sweep", outcome.configurations, spec.progress);
  Fnv1a64 checksum;
  AtomicFileSet files;  // the CSV and its sidecar replace the old pair together, or neither does
  files.add(csv_path, [&](std::ostream& os) {
    const auto put = [&](const std::string& text) {
      os << text;
      checksum.update(text);
    };
    const auto cols = columns(spec);
    std::string header;
    for (size_t i = 0; i < cols.size(); ++i) header += (i ? "," : "") + cols[i];
    put(header + '\n');
    std::vector<std::string> block(static_cast<size_t>(kBlock));
    for (long b0 = range.begin; b0 < range.end; b0 += kBlock) {
      const long b1 = std::min(range.end, b0 + kBlock);
      tbb::parallel_for(b0, b1, [&](long i) {
        block[static_cast<size_t>(i - b0)] = evaluate(spec, i, configuration(spec, grid.at(i)));
      });
      for (long i = b0; i < b1; ++i) {
        const std::string& rows = block[static_cast<size_t>(i - b0)];
        put(rows);
        for (char c : rows) outcome.rows += c == '\n';
      }
      progress.set_done(b1 - range.begin);
    }
  });
  nlohmann::json meta = sidecar(spec, grid);
  meta["csv"] = csv_content_json(outcome.rows, checksum);
  if (spec.sharded || spec.shard_count > 1) {
    meta["shard"] = {
        {"index", spec.shard_index}, {"count", spec.shard_count}, {"begin", range.begin}, {"end", range.end}};
  }
  files.add(csv_path + ".json", [&](std::ostream& os) { os << meta.dump(2) << '\n'; });
  files.commit();
  progress.finish();
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

std::vector<std::string> sweep_columns(const SweepSpec& spec) { return columns(spec); }

IterationModel sweep_configuration(const SweepSpec& spec, const std::vector<double>& values) {
  return configuration(spec, values);
}

std::string sweep_row_prefix(long index, const IterationModel& m) {
  std::string prefix;
  append_number(prefix, static_cast<double>(index));
  for (double x :
       {static_cast<double>(m.n), m.t_iter, m.waypoint_duration(), m.kf_ss, m.kl_lateral, m.b, m.kxi}) {
    prefix += ',';
    append_number(prefix, x);
  }
  return prefix;
}

nlohmann::json csv_content_json(long rows, const Fnv1a64& checksum) {
  return {{"rows", rows}, {"bytes", checksum.bytes()}, {"fnv1a64", checksum.hex()}};
}

}  // namespace oilc
