#include "model/parameters.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <set>
#include <vector>

#include "model/choice_names.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "model/limits.h"
#include "model/yaml_document.h"

namespace oilc {
namespace {

using Type = ParameterSpec::Type;

}  // namespace

using namespace parameter_specs;

const std::vector<ParameterSpec>& simulation_parameters() {
  namespace d = defaults;
  static const std::vector<ParameterSpec> specs = {
      real("walking.t_ss", d::kSingleSupport, 0.01, 10.0, "s",
           "single support duration T_SS (Section 4.1.1)"),
      real("walking.t_ds", d::kDoubleSupport, 0.01, 10.0, "s",
           "double support duration T_DS (Section 4.1.1)"),
      real("walking.step_length", d::kStepLength, -1.0, 1.0, "m",
           "sagittal advance per step (Section 4.1.1: 0.15 m)"),
      real("walking.step_lateral", 0.0, -0.5, 0.5, "m",
           "lateral advance per step, + to the left (lateral walking, Table A.2)"),
      real("walking.foot_separation", d::kFootSeparation, 0.0, 1.0, "m",
           "lateral distance between the feet centres (not in the thesis; toolkit choice)"),
      real("walking.turn_angle", 0.0, -90.0, 90.0, "deg",
           "heading change per iteration, Delta alpha of R_Delta (3.1) (Table A.2: +-10 deg)"),
      integer("walking.iterations", 10, 1, limits::kMaxWalkIterations,
              "walking iterations K (2 steps each, Section 3.1.1)"),
      choice("walking.polynomial_order", {"1", "3", "5"},
             "order of the VRP interpolation polynomial f of (2.7)"),
      real("walking.start_transfer", d::kStartTransfer, 0.05, 10.0, "s",
           "duration of the start transfer carrying the [EMO17] continuity waypoint (Fig. 2.2b)"),
      real("walking.stand_hold", d::kStandHold, 0.0, 100.0, "s", "standing time after the last step"),
      real("walking.dt_ilc", d::kIlcInterval, 1e-4, 10.0, "s",
           "ILC update interval dt_ILC (Definition 3.1.3); T_iter / dt_ILC waypoints"),
      boolean("learning.enabled", true, "run the online learner (false: plain DCM control (2.14))"),
      choice("learning.learner", {"vrp-oilc", "previous-iteration"},
             "Algorithm 1, or the failed design (3.16)-(3.19) of Section 3.1.5"),
      choice("learning.mode", error_signal_names(), "learn from v_d - v_m (3.2) or from v_d - v_c (3.13)"),
      real("learning.kf_ss", d::kForgettingFactor, -limits::kConfiguredForgettingFactor,
           limits::kConfiguredForgettingFactor, "",
           "forgetting factor k_f in single support (thesis: 0 < k_f <= 1)"),
      real("learning.kf_ds", d::kForgettingFactor, -limits::kConfiguredForgettingFactor,
           limits::kConfiguredForgettingFactor, "",
           "forgetting factor k_f in double support (Section 4.1.1 uses 0.5)"),
      real("learning.kl_sagittal", d::kLearningGain, -limits::kConfiguredLearningGain,
           limits::kConfiguredLearningGain, "", "learning gain k_l,sa (sagittal)"),
      real("learning.kl_lateral", d::kLearningGain, -limits::kConfiguredLearningGain,
           limits::kConfiguredLearningGain, "", "learning gain k_l,la (lateral; Section 4.2 uses 0.5)"),
      integer("learning.q_filter", 0, 0, limits::kMaxQFilter,
              "Q-filter half-width w [waypoints]: k_f scales the binomial average of the 2w+1 "
              "learned offsets around the waypoint (docs/model.md); 0: off; needs w < T_iter / dt_ILC"),
      path("learning.prelearn",
           "pre-learned knowledge database (oilc prelearn build): V_l of iteration 0 by (3.11); not given: "
           "none"),
      integer("learning.prelearn_k", 3, 1, 100000, "k nearest samples of the pre-learning prediction (3.7)"),
      choice("learning.prelearn_distance", {"standardised", "mahalanobis", "thesis"},
             "distance (3.7): diag(Sigma)^-1, Sigma^-1 shrunk toward its diagonal, or Sigma as printed"),
      choice("learning.prelearn_resampling", {"phase", "index", "thesis"},
             "(3.9): SS onto SS and DS onto DS, the index ratio, or (3.9) as printed"),
      choice("learning.terminal", terminal_anchor_names(),
             "learned-DCM anchor: analysis (3.28)-(3.29) or Algorithm 1 line 20 as printed"),
      real("sim.dt", d::kSampleTime, 1e-5, 0.01, "s",
           "control and simulation sampling time dt_s; walking.dt_ilc must be a multiple of it"),
      integer("sim.seed", 1, 0, 2147483647,
              "seed of every random source: measurement and error-signal noise, impulses, CoP offsets"),
      real("model.b", d::kTimeConstant, 0.05, 2.0, "s", "DCM time constant b = sqrt(dz_vrp/g)"),
      real("model.gravity", d::kGravity, 1.0, 20.0, "m/s^2", "gravity g"),
      real("model.mass_error", 0.0, -0.5, 1.0, "",
           "true mass / model mass - 1 (model inaccuracy, Appendix A.1)"),
      real("model.height_error", 0.0, -0.3, 0.3, "m",
           "CoM height estimate error; realised horizontal force scales by (dz+err)/dz"),
      real("model.actuation_lag", 0.0, 0.0, 0.2, "s", "first-order lag of the contact force"),
      integer("model.delay_samples", 0, 0, 100,
              "pure delay of the realised contact force, in control samples of sim.dt"),
      real("model.kxi", d::kDcmGain, 0.1, 100.0, "1/s", "DCM controller gain k_xi (2.14)"),
      real("robot.mass", d::kMass, 1.0, 1000.0, "kg", "robot mass m (Section 4.1: TORO's total mass)"),
      real("disturbance.force_lateral", 0.0, -2000.0, 2000.0, "N",
           "constant external force along world y (Figure 3.2: 30 N)"),
      real("disturbance.force_sagittal", 0.0, -2000.0, 2000.0, "N", "constant external force along world x"),
      real("disturbance.force_start", 0.0, 0.0, 1e5, "s", "time the constant force starts"),
      real("disturbance.cop_offset_lateral", 0.0, -0.1, 0.1, "m",
           "repetitive outward CoP shift under the stance foot in SS"),
      real("disturbance.cop_offset_sagittal", 0.0, -0.1, 0.1, "m",
           "repetitive forward CoP shift under the stance foot in SS"),
      real("disturbance.cop_offset_std", 0.0, 0.0, 0.1, "m",
           "std of a random lateral CoP shift drawn anew at every footstep (each SS phase), held over "
           "that SS phase and added to disturbance.cop_offset_lateral; its own random stream of sim.seed "
           "(docs/noise.md)"),
      real("disturbance.touchdown_impulse", 0.0, -100.0, 100.0, "N s",
           "mean lateral impulse at each touchdown (outward of the landing foot)"),
      real("disturbance.touchdown_impulse_std", 0.0, 0.0, 100.0, "N s",
           "standard deviation of the touchdown impulse (non-repetitive part)"),
      real("disturbance.error_noise", 0.0, 0.0, 1.0, "m",
           "std of a white noise added to the learner's error signal at every waypoint update, per axis"),
      choice("measurement", measurement_names(),
             "VRP measurement: total-force VRP, FT sensors (2.16), DCM model (2.17)"),
      real("measurement.noise_position", 1e-4, 0.0, 0.1, "m",
           "dcm-model: standard deviation of the CoM position noise (white, drawn every control sample, "
           "before the low-pass filters; docs/noise.md)"),
      real("measurement.noise_velocity", 0.01, 0.0, 1.0, "m/s",
           "dcm-model: standard deviation of the CoM velocity noise (as the position noise)"),
      real("measurement.lowpass_cutoff", defaults::kLowpassCutoff, 0.1, 1000.0, "Hz",
           "dcm-model: cutoff of the first-order filters on velocity and DCM rate (Chapter 5)"),
  };
  return specs;
}

namespace {
// Whether two texts of one key give the same setting: the same text, or the same finite number
// (0.90 and 9e-1, 2 and 2.0).
bool same_setting(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char *end_a = nullptr, *end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  return !a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0' && std::isfinite(x) && x == y;
}
}  // namespace

void refuse_alias_conflicts(const std::vector<std::pair<std::string, std::string>>& assignments,
                            const std::vector<ParameterSpec>& specs, const std::string& source) {
  std::map<std::string, const std::pair<std::string, std::string>*> first;  // key -> its first assignment
  for (const auto& a : assignments) {
    const auto [it, fresh] = first.emplace(canonical_key(a.first, specs), &a);
    if (fresh || same_setting(it->second->second, a.second)) continue;
    const auto& [other, value] = *it->second;
    throw InputError(a.first, "`" + a.first + "` and `" + other + "` both name the key `" + it->first +
                                  "` in " + source + ", with different values (" + a.second + " and " +
                                  value + "): give `" + it->first +
                                  "` once (old key names: docs/configuration.md)");
  }
}

double parse_real(const std::string& key, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (!text.empty() && end != begin && *end == '\0' && errno == ERANGE &&
      std::abs(v) < std::numeric_limits<double>::min()) {
    // Underflow: finite, but below the normal doubles (1e-310 is subnormal), not "not finite".
    throw InputError(key, "'" + text +
                              "' is smaller in magnitude than the smallest normal number (2.2e-308): "
                              "give 0 or a larger value");
  }
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    throw InputError(key, "expected a finite real number, got '" + text + "'");
  }
  return v;
}

long parse_integer(const std::string& key, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE) {
    throw InputError(key, "expected an integer, got '" + text + "'");
  }
  return v;
}

const ParameterSpec& simulation_parameter(const std::string& key) {
  const std::string named = canonical_key(key, simulation_parameters());
  for (const ParameterSpec& s : simulation_parameters()) {
    if (s.key == named) return s;
  }
  throw InputError(key, "unknown configuration key");
}

ParameterSet::ParameterSet(const std::vector<ParameterSpec>& specs) : specs_(specs), notes_(&std::cerr) {
  for (const auto& s : specs_) values_[s.key] = s.default_value;
}

namespace {

// The edit distance of two keys: insertions, deletions, substitutions and swaps of two
// neighbouring characters (walking.t_sd is one edit from walking.t_ds), each one edit.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] =
          std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::string nearest_key(const std::string& key, const std::vector<ParameterSpec>& specs) {
  // A key is near when the typed key, with its section, begins exactly one key
  // ("learning.kl_lat"), or, when it begins none, when a few edits reach it (a third of its
  // length at most) and no other key is as near. A key that begins several ("ilc.kf") gets no
  // guess.
  // The nearest by edit distance only when no other key is as near. An old name of a key
  // (key_aliases()) stands for that key: `walk.tss` is near `walk.t_ss`, so `walking.t_ss`.
  std::vector<std::pair<std::string, std::string>> names;  // (name, the key it names)
  for (const auto& s : specs) names.emplace_back(s.key, s.key);
  for (const KeyAlias& a : key_aliases()) {
    if (canonical_key(a.alias, specs) == a.key) names.emplace_back(a.alias, a.key);
  }
  std::string best;
  size_t best_distance = std::numeric_limits<size_t>::max();
  std::set<std::string> ties, extensions;  // the keys named by the nearest names, by the extensions
  for (const auto& [name, named] : names) {
    const size_t d = edit_distance(key, name);
    if (d == 0) return named;
    if (d < best_distance) {
      best_distance = d, best = named, ties = {named};
    } else if (d == best_distance) {
      ties.insert(named);
    }
    if (key.find('.') != std::string::npos && name.size() > key.size() &&
        name.compare(0, key.size(), key) == 0)
      extensions.insert(named);
  }
  if (extensions.size() == 1) return *extensions.begin();
  if (extensions.size() > 1) return "";
  if (ties.size() == 1 && best_distance <= std::max<size_t>(2, key.size() / 3)) return best;
  return "";
}

const ParameterSpec& ParameterSet::spec(const std::string& key) const {
  const std::string named = canonical_key(key, specs_);
  for (const auto& s : specs_) {
    if (s.key == named) return s;
  }
  const std::string near = nearest_key(key, specs_);
  throw InputError(key, "unknown key" + (near.empty() ? std::string() : "; did you mean `" + near + "`?") +
                            " (`oilc keys` lists simulate's keys, `oilc keys --gains` a gains file's; "
                            "docs/configuration.md)");
}

const std::string& ParameterSet::resolve(const std::string& typed) const {
  const std::string& key = spec(typed).key;
  if (key != typed && noted_.insert(typed).second && notes_ != nullptr) {
    *notes_ << alias_note(typed, key) << "\n";
  }
  return key;
}

void ParameterSet::set(const std::string& key, const std::string& value) {
  const ParameterSpec& s = spec(resolve(key));
  switch (s.type) {
    case Type::kReal: {
      const double v = parse_real(key, value);
      if (v < s.min || v > s.max) {
        throw InputError(key, "must lie in " + s.allowed() + ", got " + value);
      }
      break;
    }
    case Type::kInteger: {
      const long v = parse_integer(key, value);
      if (v < s.min || v > s.max) {
        throw InputError(key, "must be an integer in " + s.allowed() + ", got " + value);
      }
      break;
    }
    case Type::kInterval: {
      const auto comma = value.find(',');
      if (comma == std::string::npos) {
        throw InputError(key, "expected two numbers [lo, hi] (lo,hi with --set), got '" + value + "'");
      }
      const double lo = parse_real(key, value.substr(0, comma)),
                   hi = parse_real(key, value.substr(comma + 1));
      if (!(lo <= hi) || lo < s.min || hi > s.max ||
          (s.whole && (lo != std::round(lo) || hi != std::round(hi)))) {
        throw InputError(key, "must be " + s.allowed() + ", got [" + value + "]");
      }
      break;
    }
    case Type::kPath:  // not given means none; a given path must name something
      if (value.empty()) throw InputError(key, "needs a file name (leave the key out for none)");
      break;
    case Type::kText:
      if (value.empty()) throw InputError(key, "needs a name");
      break;
    case Type::kBoolean:
      if (value != "true" && value != "false") {
        throw InputError(key, "must be true or false, got '" + value + "'");
      }
      break;
    case Type::kChoice: {
      bool ok = false;
      for (const auto& c : s.choices) ok = ok || c == value;
      if (!ok) throw InputError(key, "must be one of " + s.allowed() + ", got '" + value + "'");
      break;
    }
  }
  values_[s.key] = value;
}

void ParameterSet::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set", "expected KEY=VALUE, got '" + assignment + "'");
  }
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void ParameterSet::read_yaml(const std::string& text, const std::string& path, const std::string& option,
                             bool empty_ok) {
  const YAML::Node root = parse_yaml_document(text, path, option);
  if (root.IsNull()) {
    if (!empty_ok) throw InputError(option, "'" + path + "' is empty; it must hold a map of keys");
    return;  // no keys: every default
  }
  if (!root.IsMap()) throw InputError(option, "'" + path + "' must hold a map of keys");
  YamlAssignments assignments;
  std::set<std::string> quoted;
  flatten_yaml_keys(root, "", assignments, path, option, &quoted);
  refuse_quoted_numbers(
      assignments, quoted, [this](const std::string& key) -> const ParameterSpec& { return spec(key); },
      path);
  refuse_alias_conflicts(assignments, specs_, path);
  for (const auto& [key, value] : assignments) {
    // `walking: {t_ss: {a: 1}}` gives walking.t_ss.a: a map where walking.t_ss wants a value.
    for (auto dot = key.rfind('.'); dot != std::string::npos && dot > 0; dot = key.rfind('.', dot - 1)) {
      const std::string head = key.substr(0, dot);
      if (values_.count(canonical_key(head, specs_)) && !values_.count(canonical_key(key, specs_))) {
        throw InputError(head, "expected a value, got a map (" + key + ") in " + path);
      }
    }
    set(key, value);
  }
}

double ParameterSet::real(const std::string& key) const { return parse_real(key, text(key)); }
long ParameterSet::integer(const std::string& key) const { return parse_integer(key, text(key)); }
bool ParameterSet::boolean(const std::string& key) const { return text(key) == "true"; }
bool ParameterSet::is_default(const std::string& key) const {
  const ParameterSpec& s = spec(key);
  if (s.type == Type::kReal || s.type == Type::kInteger) return real(key) == parse_real(key, s.default_value);
  return text(key) == s.default_value;
}
std::optional<std::pair<double, double>> ParameterSet::interval(const std::string& key) const {
  const std::string& v = text(key);
  if (spec(key).type != ParameterSpec::Type::kInterval) throw InputError(key, "is not an interval");
  if (v.empty()) return std::nullopt;
  const auto comma = v.find(',');
  return std::make_pair(parse_real(key, v.substr(0, comma)), parse_real(key, v.substr(comma + 1)));
}
const std::string& ParameterSet::text(const std::string& key) const { return values_.at(spec(key).key); }

}  // namespace oilc
