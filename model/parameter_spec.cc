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
