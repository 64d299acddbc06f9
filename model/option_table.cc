#include "model/option_table.h"

#include <algorithm>
#include <stdexcept>

#include "model/errors.h"

namespace oilc {

std::string option_name(FrontEnd front_end, const std::string& key) {
  if (front_end == FrontEnd::kPython) return key;
  std::string flag = "--" + key;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

std::string option_value(FrontEnd front_end, const std::string& value) {
  return front_end == FrontEnd::kPython ? "'" + value + "'" : value;
}

std::string option_setting(FrontEnd front_end, const std::string& key, const std::string& value) {
  const char* between = front_end == FrontEnd::kPython ? "=" : " ";
  return option_name(front_end, key) + between + option_value(front_end, value);
}

const ParameterSpec& option_row(const std::vector<ParameterSpec>& table, const std::string& key) {
  for (const ParameterSpec& row : table) {
    if (row.key == key) return row;
  }
  throw std::logic_error("no option '" + key + "' in its table");
}

void require_option_value(const ParameterSpec& row, double value, const std::string& name) {
  const std::string& shown = name.empty() ? row.key : name;
  if (row.type == ParameterSpec::Type::kInteger) {
    require_finite(shown, value);
    const double bounded = std::clamp(value, -1e15, 1e15);  // a long still outside any row's range
    require_int_in_range(shown, static_cast<long>(bounded), static_cast<long>(row.min),
                         static_cast<long>(row.max));
    return;
  }
  if (row.above_min) {  // NaN too: it is not above the lower end
    if (!(value > row.min && value <= row.max)) {
      throw InputError(shown,
                       "must lie in " + row.allowed() + ", got " + parameter_specs::default_text(value));
    }
    return;
  }
  require_in_range(shown, value, row.min, row.max, row.unit);
}

std::string option_help(const ParameterSpec& row) {
  const bool number = row.type == ParameterSpec::Type::kReal || row.type == ParameterSpec::Type::kInteger;
  return number ? row.description + " (" + row.allowed() + ")" : row.description;
}

}  // namespace oilc
