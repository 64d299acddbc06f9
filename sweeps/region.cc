#include "sweeps/region.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>

#include "analysis/spectrum_routes.h"
#include "io/atomic_file.h"
#include "io/checksum.h"
#include "io/model_json.h"
#include "model/errors.h"
#include "oilc_version.h"
#include "sweeps/progress.h"
#include "sweeps/sweep.h"
#include "sweeps/threads.h"

namespace oilc {
namespace {

// Length of (a0, a1) not covered by the union of intervals.
double uncovered(double a0, double a1, const std::vector<GainInterval>& cover) {
  double covered = 0.0;
  for (const auto& iv : cover) covered += std::max(0.0, std::min(a1, iv.hi) - std::max(a0, iv.lo));
  return std::max(0.0, (a1 - a0) - covered);
}

// The mean spacing of the grid values, whatever their order (a range FROM:TO:STEP with a
// negative step and a descending list have the same cells as their ascending forms).
double step_of(const ParameterValues& p) {
  if (p.values.size() < 2) return 0.0;
  const auto [lo, hi] = std::minmax_element(p.values.begin(), p.values.end());
  return (*hi - *lo) / static_cast<double>(p.values.size() - 1);
}

// A value given twice would count its cells twice (and give them no width): refused by name.
void refuse_repeated_values(const ParameterValues& p) {
  std::vector<double> v = p.values;
  std::sort(v.begin(), v.end());
  const auto twice = std::adjacent_find(v.begin(), v.end());
  if (twice != v.end()) {
    char value[32];
    std::snprintf(value, sizeof value, "%.17g", *twice);
    throw InputError(p.name, std::string("gives the value ") + value + " twice ('" + p.text +
                                 "'): each value of the map's grid once");
  }
}

// The width of each value's cell along one axis, in the given order: half the distance to each
// neighbour in ascending order, a whole spacing at either end. A range's cells all have its step
// (n cells of a range cover n step, as before); a list's cells their own widths.
std::vector<double> cell_widths(const ParameterValues& p) {
  const size_t n = p.values.size();
  std::vector<double> w(n, 0.0);
  if (n < 2) return w;
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p.values[a] < p.values[b]; });
  const auto at = [&](size_t k) { return p.values[order[k]]; };
  for (size_t k = 0; k < n; ++k) {
    const double left = k > 0 ? at(k) - at(k - 1) : at(1) - at(0);
    const double right = k + 1 < n ? at(k + 1) - at(k) : at(k) - at(k - 1);
    w[order[k]] = 0.5 * (left + right);
  }
  return w;
}

}  // namespace

bool region_has_exact_rows(const RegionSpec& spec, const ParameterValues& kl) {
  const auto [lo, hi] = std::minmax_element(kl.values.begin(), kl.values.end());
  return lo != kl.values.end() && *hi > *lo && !spec.box && polynomial_route_applies(spec.base) &&
         !spec.base.needs_plane();
}

RegionMap region_grid(const RegionSpec& spec) {
  RegionMap map;
  map.kf = parse_values("kf", spec.kf, 100000);
  map.kl = parse_values("kl", spec.kl, 100000);
  refuse_repeated_values(map.kf);
  refuse_repeated_values(map.kl);
  map.cells = static_cast<long>(map.kf.values.size()) * static_cast<long>(map.kl.values.size());
  map.rho.assign(static_cast<size_t>(map.cells), 0.0);
  map.marginal_cell.assign(static_cast<size_t>(map.cells), 0);
  if (spec.box) {
    map.delays_searched = static_cast<int>(searched_delays(*spec.box, spec.robust, true).size());
    map.all_delays =
        map.delays_searched == spec.box->delay_samples.second - spec.box->delay_samples.first + 1;
  }
  return map;
}

ShardRange region_shard(const RegionSpec& spec, const RegionMap& map) {
  return shard_range(map.cells, spec.shard_index, spec.shard_count);
}

RegionMap compute_region(const RegionSpec& spec, bool exact_rows) {
  RegionMap map = region_grid(spec);
  const long nl = static_cast<long>(map.kl.values.size());
  IterationModel probe = spec.base;
  probe.kf_ss = map.kf.values.front();
  probe.kl_lateral = map.kl.values.front();
  validate(probe);
  const auto limit = limit_threads(spec.threads);
  const ShardRange range = region_shard(spec, map);
  // Blocks of about 20000 cells, whole k_f rows where a row is shorter, for the progress lines.
  const long block = std::max(1L, 20000 / std::max(1L, nl)) * nl;
  Progress progress(std::cerr, "oilc region", range.end - range.begin, spec.progress);
  for (long c0 = range.begin; c0 < range.end; c0 += block) {
    const long c1 = std::min(range.end, c0 + block);
    tbb::parallel_for(c0, c1, [&](long c) {
      IterationModel m = spec.base;
      const double kf = map.kf.values[static_cast<size_t>(c / nl)];
      const double kl = map.kl.values[static_cast<size_t>(c % nl)];
      m.kf_ss = kf;
      m.kf_ds = kf + (spec.base.kf_ds - spec.base.kf_ss);
      m.kl_lateral = kl;
      m.kl_sagittal = spec.base.kl_sagittal == spec.base.kl_lateral ? kl : spec.base.kl_sagittal;
      if (!spec.box) {
        const RadiusEstimate e = spectral_radius_estimate(m);
        map.rho[static_cast<size_t>(c)] = e.rho;
        map.marginal_cell[static_cast<size_t>(c)] = e.marginal;
      } else {
        map.rho[static_cast<size_t>(c)] = worst_case(m, *spec.box, spec.robust, true).spectral_radius;
      }
    });
    progress.set_done(c1 - range.begin);
  }
  progress.finish();
  if (!spec.sharded) region_summary(spec, map, exact_rows);
  return map;
}

void region_summary(const RegionSpec& spec, RegionMap& map, bool exact_rows) {
  const long nf = static_cast<long>(map.kf.values.size()), nl = static_cast<long>(map.kl.values.size());
  const std::vector<double> kf_width = cell_widths(map.kf), kl_width = cell_widths(map.kl);
  for (long c = 0; c < map.cells; ++c) {
    const double kf = map.kf.values[static_cast<size_t>(c / nl)];
    const double kl = map.kl.values[static_cast<size_t>(c % nl)];
    const bool rule = std::abs(kf - kl) < 1.0, stable = map.rho[static_cast<size_t>(c)] < 1.0;
    if (map.marginal_cell[static_cast<size_t>(c)]) {
      ++map.marginal;
      continue;
    }
    const double area = kf_width[static_cast<size_t>(c / nl)] * kl_width[static_cast<size_t>(c % nl)];
    map.false_stable += rule && !stable;
    map.false_unstable += !rule && stable;
    if (rule && !stable) map.false_stable_area += area;
    if (!rule && stable) map.false_unstable_area += area;
  }
  map.cell_area = step_of(map.kf) * step_of(map.kl);
  const auto [kl_min, kl_max] = std::minmax_element(map.kl.values.begin(), map.kl.values.end());
  if (exact_rows && region_has_exact_rows(spec, map.kl)) {
    const double lo = *kl_min, hi = *kl_max;
    map.rows.resize(static_cast<size_t>(nf));
    tbb::parallel_for(0L, nf, [&](long i) {
      RowBoundary& row = map.rows[static_cast<size_t>(i)];
      row.kf = map.kf.values[static_cast<size_t>(i)];
      IterationModel m = spec.base;
      m.kf_ss = m.kf_ds = row.kf;
      row.true_intervals =
          stability_intervals(m, FreeGain::kLearningGain, std::min(lo, hi), std::max(lo, hi));
      const double a0 = std::max(std::min(lo, hi), row.kf - 1.0),
                   a1 = std::min(std::max(lo, hi), row.kf + 1.0);
      row.rule_only = a1 > a0 ? uncovered(a0, a1, row.true_intervals.intervals) : 0.0;
      double true_len = 0.0;
      for (const auto& iv : row.true_intervals.intervals) true_len += iv.hi - iv.lo;
      row.true_only = true_len - ((a1 > a0 ? a1 - a0 : 0.0) - row.rule_only);
    });
    // Trapezoids over the rows in ascending k_f: the area does not depend on the order the
    // k_f values were given in (the rows themselves stay in the given order).
    std::vector<size_t> order(map.rows.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return map.rows[a].kf < map.rows[b].kf; });
    for (size_t k = 0; k < order.size(); ++k) {
      const RowBoundary& row = map.rows[order[k]];
      map.max_rule_only = std::max(map.max_rule_only, row.rule_only);
      map.max_true_only = std::max(map.max_true_only, row.true_only);
      if (k > 0) {
        const RowBoundary& prev = map.rows[order[k - 1]];
        const double dk = row.kf - prev.kf;
        map.area_rule_only += 0.5 * dk * (row.rule_only + prev.rule_only);
        map.area_true_only += 0.5 * dk * (row.true_only + prev.true_only);
      }
    }
  }
}

std::string region_header(const RegionSpec& spec) {
  return spec.box ? "kf,kl,worst_spectral_radius,stable,rule_stable"
                  : "kf,kl,spectral_radius,stable,rule_stable";
}

nlohmann::json region_sidecar(const RegionSpec& spec, const RegionMap& map) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["command"] = "region";
  j["model"] = model_json(spec.base);
  j["uncertainty"] = spec.box ? box_json(*spec.box) : nlohmann::json(nullptr);
  if (spec.box) {
    j["delay_values_searched"] = map.delays_searched;
    j["all_delay_values_searched"] = map.all_delays;
  }
  j["kf"] = {{"text", map.kf.text}, {"count", map.kf.values.size()}};
  j["kl"] = {{"text", map.kl.text}, {"count", map.kl.values.size()}};
  j["cells"] = map.cells;
  return j;
}

void add_region_summary(nlohmann::json& j, const RegionMap& map) {
  j["false_stable_cells"] = map.false_stable;
  j["false_unstable_cells"] = map.false_unstable;
  j["marginal_cells"] = map.marginal;
  j["cell_area"] = map.cell_area;
  j["false_stable_area"] = map.false_stable_area;
  j["false_unstable_area"] = map.false_unstable_area;
  j["exact_rows"] = !map.rows.empty();
  if (!map.rows.empty()) {
    j["area_rule_only"] = map.area_rule_only;
    j["area_true_only"] = map.area_true_only;
    j["max_rule_only_length"] = map.max_rule_only;
    j["max_true_only_length"] = map.max_true_only;
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : map.rows) {
      nlohmann::json iv = nlohmann::json::array();
      for (const auto& i : r.true_intervals.intervals) iv.push_back({i.lo, i.hi});
      rows.push_back(
          {{"kf", r.kf}, {"stable_kl", iv}, {"rule_only", r.rule_only}, {"true_only", r.true_only}});
    }
    j["rows"] = rows;
  }
}

void write_region_pair(const RegionSpec& spec, const RegionMap& map, const std::string& path,
                       const ShardRange& range, nlohmann::json sidecar, bool content) {
  const long nl = static_cast<long>(map.kl.values.size());
  Fnv1a64 checksum;
  AtomicFileSet files;  // the CSV and its sidecar replace the old pair together, or neither does
  files.add(path, [&](std::ostream& os) {
    const auto put = [&](const char* text) {
      os << text;
      checksum.update(text);
    };
    put((region_header(spec) + "\n").c_str());
    char buf[128];
    for (long c = range.begin; c < range.end; ++c) {
      const double kf = map.kf.values[static_cast<size_t>(c / nl)];
      const double kl = map.kl.values[static_cast<size_t>(c % nl)];
      const double r = map.rho[static_cast<size_t>(c)];
      if (!std::isfinite(r)) throw NumericalError("region: non-finite spectral radius");
      const bool stable = r < 1.0 && !map.marginal_cell[static_cast<size_t>(c)];
      std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%d,%d\n", kf, kl, r, stable ? 1 : 0,
                    std::abs(kf - kl) < 1.0 ? 1 : 0);
      put(buf);
    }
  });
  if (content) sidecar["csv"] = csv_content_json(range.end - range.begin, checksum);
  files.add(path + ".json", [&](std::ostream& os) { os << sidecar.dump(2) << '\n'; });
  files.commit();
}

void write_region_csv(const RegionSpec& spec, const RegionMap& map, const std::string& path) {
  nlohmann::json j = region_sidecar(spec, map);
  if (!spec.sharded) {
    add_region_summary(j, map);
    write_region_pair(spec, map, path, {0, map.cells}, j, false);
    return;
  }
  const ShardRange range = region_shard(spec, map);
  j["shard"] = {
      {"index", spec.shard_index}, {"count", spec.shard_count}, {"begin", range.begin}, {"end", range.end}};
  if (!spec.box) {
    // rho and "stable" do not tell a marginal cell of rho >= 1 from an unstable one.
    std::vector<long> marginal;
    for (long c = range.begin; c < range.end; ++c) {
      if (map.marginal_cell[static_cast<size_t>(c)]) marginal.push_back(c);
    }
    j["shard"]["marginal_cells"] = marginal;
  }
  write_region_pair(spec, map, path, range, j, true);
}

}  // namespace oilc
