#include "reports/sweep_output.h"

#include <cmath>
#include <iomanip>

#include "io/model_json.h"
#include "oilc_version.h"

namespace oilc {

nlohmann::json intervals_json(const IterationModel& m, FreeGain free, const StabilityIntervals& s) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(m);       // the key of every command's JSON (check, tune, locus, region)
  j["parameters"] = model_json(m);  // the same, the key these commands had first
  j["free"] = free == FreeGain::kLearningGain ? "kl" : "kf";
  nlohmann::json iv = nlohmann::json::array();
  nlohmann::json open = nlohmann::json::array();
  for (const auto& i : s.intervals) {
    iv.push_back({i.lo, i.hi});
    open.push_back({i.lo_open, i.hi_open});
  }
  j["intervals"] = iv;
  j["interval_open_at_search_limit"] = open;
  j["crossings"] = s.crossings;
  j["route"] = s.route;
  j["search_range"] = {s.search_lo, s.search_hi};
  j["tolerance"] = s.tolerance;
  if (free == FreeGain::kLearningGain) {
    j["rule_interval"] = {m.kf_ss - 1.0, m.kf_ss + 1.0};  // |k_f - k_l| < 1 (3.39)
  } else {
    j["rule_interval"] = {m.kl_lateral - 1.0, m.kl_lateral + 1.0};
  }
  return j;
}

void print_intervals(std::ostream& out, const IterationModel& m, FreeGain free, const StabilityIntervals& s) {
  const bool kl = free == FreeGain::kLearningGain;
  out << "oilc boundary: n = " << m.n << ", T_iter = " << m.t_iter << " s, " << (kl ? "k_f = " : "k_l = ")
      << (kl ? m.kf_ss : m.kl_lateral) << "; " << (kl ? "k_l" : "k_f") << " in [" << s.search_lo << ", "
      << s.search_hi << "] (" << s.route << " route)\n"
      << std::setprecision(12);
  if (s.intervals.empty()) out << "  no stable interval in the range\n";
  for (const auto& i : s.intervals) {
    out << "  rho < 1 for " << (kl ? "k_l" : "k_f") << " in (" << i.lo << (i.lo_open ? " (range end)" : "")
        << ", " << i.hi << (i.hi_open ? " (range end)" : "") << ")\n";
  }
  const double c = kl ? m.kf_ss : m.kl_lateral;
  out << "  rule |k_f - k_l| < 1 says (" << c - 1 << ", " << c + 1 << ")\n";
}

nlohmann::json critical_json(const IterationModel& m, const CriticalDuration& c) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(m);       // the key of every command's JSON (check, tune, locus, region)
  j["parameters"] = model_json(m);  // the same, the key these commands had first
  j["crossings"] = c.crossings;
  j["critical_t_iter"] = c.critical;
  j["stable_at_upper_end"] = c.stable_at_upper_end;
  j["search_range"] = {c.search_lo, c.search_hi};
  j["units"] = {{"critical_t_iter", "s"}};
  return j;
}

void print_critical(std::ostream& out, const IterationModel& m, const CriticalDuration& c) {
  out << "oilc boundary: critical T_iter for n = " << m.n << ", k_f = " << m.kf_ss
      << ", k_l = " << m.kl_lateral << " in [" << c.search_lo << ", " << c.search_hi << "] s\n"
      << std::setprecision(12);
  for (double t : c.crossings) out << "  rho = 1 at T_iter = " << t << " s\n";
  if (c.stable_at_upper_end) {
    out << "  stable for T_iter > " << c.critical << " s\n";
  } else {
    out << "  unstable at the upper end of the range\n";
  }
}

nlohmann::json region_json(const RegionSpec& spec, const RegionMap& map) {
  nlohmann::json j;
  j["oilc_version"] = OILC_VERSION;
  j["model"] = model_json(spec.base);
  j["uncertainty"] = spec.box ? box_json(*spec.box) : nlohmann::json(nullptr);
  if (spec.box) {
    j["delay_values_searched"] = map.delays_searched;
    j["all_delay_values_searched"] = map.all_delays;
  }
  j["kf"] = map.kf.text;
  j["kl"] = map.kl.text;
  j["cells"] = map.cells;
  j["false_stable_cells"] = map.false_stable;
  j["false_unstable_cells"] = map.false_unstable;
  j["false_stable_area"] = map.false_stable_area;
  j["false_unstable_area"] = map.false_unstable_area;
  if (!map.rows.empty()) {
    j["exact"] = {{"area_rule_only", map.area_rule_only},
                  {"area_true_only", map.area_true_only},
                  {"max_rule_only_length", map.max_rule_only},
                  {"max_true_only_length", map.max_true_only}};
  }
  return j;
}

void print_region(std::ostream& out, const RegionSpec& spec, const RegionMap& map) {
  out << "oilc region: n = " << spec.base.n << ", T_iter = " << spec.base.t_iter << " s, k_f " << map.kf.text
      << " x k_l " << map.kl.text << " (" << map.cells << " cells"
      << (spec.box ? "; each the worst case over the uncertainty box" : "") << ")\n";
  if (spec.box && !map.all_delays) {
    out << "  delay: " << map.delays_searched << " of the box's "
        << spec.box->delay_samples.second - spec.box->delay_samples.first + 1
        << " values searched per cell: the worst may lie between them\n";
  }
  out << "  rule |k_f - k_l| < 1 says stable, system is not: " << map.false_stable << " cells ("
      << map.false_stable_area << " in k_f k_l area)\n";
  out << "  rule says unstable, system is stable:          " << map.false_unstable << " cells ("
      << map.false_unstable_area << ")\n";
  if (!map.rows.empty()) {
    out << std::setprecision(6) << "  exact per k_f row: area accepted by the rule only "
        << map.area_rule_only << ", by the system only " << map.area_true_only
        << "; widest wrong k_l stretch " << map.max_rule_only << " (rule only), " << map.max_true_only
        << " (system only)\n";
  }
}

nlohmann::json locus_json(const LocusSpec& spec, const LocusResult& r) {
  nlohmann::json crossings = nlohmann::json::array();
  for (const auto& c : r.crossings) {
    crossings.push_back({{"parameter", c.parameter},
                         {"eigenvalue", {c.eigenvalue.real(), c.eigenvalue.imag()}},
                         {"leaving", c.leaving}});
  }
  return {{"crossings", crossings},
          {"method", r.method},
          {"over", locus_parameter_name(spec.over)},
          {"from", spec.from},
          {"to", spec.to},
          {"steps", spec.steps},
          {"crossing_probes", r.crossing_probes},
          {"crossing_gap", r.crossing_gap},
          {"model", model_json(spec.base)}};
}

void print_locus(std::ostream& out, const LocusSpec& spec, const LocusResult& r) {
  out << "oilc locus: n = " << spec.base.n << ", T_iter = " << spec.base.t_iter << " s, over "
      << locus_parameter_name(spec.over) << " from " << spec.from << " to " << spec.to << " in " << spec.steps
      << " steps, " << r.branches.size() << " branches (" << r.method << ", " << r.refinements
      << " refinements)\n"
      << std::setprecision(12);
  for (const auto& c : r.crossings) {
    out << "  max-eigenvalue locus " << (c.leaving ? "leaves" : "enters") << " the unit circle at "
        << locus_parameter_name(spec.over) << " = " << c.parameter << "  (lambda = " << c.eigenvalue.real()
        << (c.eigenvalue.imag() < 0 ? " - " : " + ") << std::abs(c.eigenvalue.imag()) << "i)\n";
  }
  if (r.crossings.empty()) out << "  no crossing of the unit circle in the range\n";
  out << "  crossings searched between " << r.crossing_probes << " values of "
      << locus_parameter_name(spec.over) << " (largest gap " << r.crossing_gap
      << "): two crossings closer than a gap are not seen\n";
}

}  // namespace oilc
