#include "model/parameter_spec.h"

#include <sstream>
#include <utility>

namespace oilc {
namespace {

using Type = ParameterSpec::Type;

std::string num(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

}  // namespace

namespace parameter_specs {

ParameterSpec real(std::string key, double def, double lo, double hi, std::string unit,
                   std::string description) {
  return {std::move(key), Type::kReal, num(def), lo, hi, {}, std::move(unit), std::move(description)};
}
ParameterSpec integer(std::string key, long def, long lo, long hi, std::string description) {
  return {std::move(key),
          Type::kInteger,
          std::to_string(def),
          static_cast<double>(lo),
          static_cast<double>(hi),
          {},
          "",
          std::move(description)};
}
ParameterSpec boolean(std::string key, bool def, std::string description) {
  return {std::move(key), Type::kBoolean, def ? "true" : "false", 0, 0, {}, "", std::move(description)};
}
ParameterSpec choice(std::string key, std::vector<std::string> choices, std::string description) {
  std::string def = choices.front();
  return {std::move(key), Type::kChoice, def, 0, 0, std::move(choices), "", std::move(description)};
}
ParameterSpec path(std::string key, std::string description) {
  return {std::move(key), Type::kPath, "", 0, 0, {}, "", std::move(description)};
}
ParameterSpec text(std::string key, std::string def, std::string description) {
  return {std::move(key), Type::kText, std::move(def), 0, 0, {}, "", std::move(description)};
}
std::string default_text(double value) { return num(value); }

}  // namespace parameter_specs

using namespace parameter_specs;

const std::vector<KeyAlias>& key_aliases() {
  static const std::vector<KeyAlias> aliases = {
      {"walk.t_ss", "walking.t_ss"},
      {"walk.t_ds", "walking.t_ds"},
      {"walk.step_length", "walking.step_length"},
      {"walk.step_lateral", "walking.step_lateral"},
      {"walk.foot_separation", "walking.foot_separation"},
      {"walk.turn_angle", "walking.turn_angle"},
      {"learning.turn_angle", "walking.turn_angle"},
      {"walk.iterations", "walking.iterations"},
      {"walk.polynomial_order", "walking.polynomial_order"},
      {"walk.start_transfer", "walking.start_transfer"},
      {"walk.stand_hold", "walking.stand_hold"},
      {"ilc.dt", "walking.dt_ilc"},
      {"ilc.enabled", "learning.enabled"},
      {"ilc.learner", "learning.learner"},
      {"ilc.mode", "learning.mode"},
      {"ilc.kf_ss", "learning.kf_ss"},
      {"ilc.kf_ds", "learning.kf_ds"},
      {"ilc.kl_sagittal", "learning.kl_sagittal"},
      {"ilc.kl_lateral", "learning.kl_lateral"},
      {"ilc.q_filter", "learning.q_filter"},
      {"ilc.prelearn", "learning.prelearn"},
      {"ilc.prelearn_k", "learning.prelearn_k"},
      {"ilc.prelearn_distance", "learning.prelearn_distance"},
      {"ilc.prelearn_resampling", "learning.prelearn_resampling"},
      {"ilc.terminal", "learning.terminal"},
      {"controller.kxi", "model.kxi"},
  };
  return aliases;
}

std::string canonical_key(const std::string& typed, const std::vector<ParameterSpec>& specs) {
  const auto in_specs = [&](const std::string& key) {
    for (const ParameterSpec& s : specs) {
      if (s.key == key) return true;
    }
    return false;
  };
  if (in_specs(typed)) return typed;
  for (const KeyAlias& a : key_aliases()) {
    if (typed == a.alias && in_specs(a.key)) return a.key;
  }
  return typed;
}

std::string alias_note(const std::string& typed, const std::string& key) {
  return "oilc: note: `" + typed + "` is the old name of `" + key + "`; it is read as `" + key +
         "` for this release: rename it (docs/configuration.md, \"Old key names\")";
}

std::string ParameterSpec::allowed() const {
  switch (type) {
    case Type::kReal:
    case Type::kInteger:
      return (above_min ? "(" : "[") + num(min) + ", " + num(max) + "]" + (unit.empty() ? "" : " " + unit);
    case Type::kInterval:
      return std::string(whole ? "whole numbers " : "") + "[lo, hi] with " + num(min) +
             " <= lo <= hi <= " + num(max) + (unit.empty() ? "" : " " + unit);
    case Type::kBoolean:
      return "true | false";
    case Type::kPath:
      return "a file path";
    case Type::kText:
      return "a name";
    case Type::kChoice: {
      std::string s;
      for (size_t i = 0; i < choices.size(); ++i) s += (i ? " | " : "") + choices[i];
      return s;
    }
  }
  return "";
}

}  // namespace oilc
