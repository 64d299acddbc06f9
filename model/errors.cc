#include "model/errors.h"

#include <cmath>
#include <sstream>

namespace oilc {
namespace {
std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
std::string with_unit(const std::string& unit) { return unit.empty() ? "" : " " + unit; }
}  // namespace

void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) {
    throw InputError(name, "must be a finite number, got " + fmt(value));
  }
}

void require_positive(const std::string& name, double value, const std::string& unit) {
  require_finite(name, value);
  if (!(value > 0.0)) {
    throw InputError(name, "must be > 0" + with_unit(unit) + ", got " + fmt(value));
  }
}

void require_in_range(const std::string& name, double value, double lo, double hi,
                      const std::string& unit) {
  require_finite(name, value);
  if (value < lo || value > hi) {
    throw InputError(name, "must lie in [" + fmt(lo) + ", " + fmt(hi) + "]" + with_unit(unit) +
                               ", got " + fmt(value));
  }
}

void require_int_in_range(const std::string& name, long value, long lo, long hi) {
  if (value < lo || value > hi) {
    throw InputError(name, "must be an integer in [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "], got " + std::to_string(value));
  }
}

}  // namespace oilc
