#include "model/errors.h"

#include <sys/stat.h>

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

void require_in_range(const std::string& name, double value, double lo, double hi, const std::string& unit) {
  require_finite(name, value);
  if (value < lo || value > hi) {
    throw InputError(
        name, "must lie in [" + fmt(lo) + ", " + fmt(hi) + "]" + with_unit(unit) + ", got " + fmt(value));
  }
}

void require_int_in_range(const std::string& name, long value, long lo, long hi) {
  if (value < lo || value > hi) {
    throw InputError(name, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                               "], got " + std::to_string(value));
  }
}

void require_regular_input(const std::string& path, const std::string& option) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return;
  const std::string kind = S_ISDIR(st.st_mode)    ? "a directory"
                           : S_ISFIFO(st.st_mode) ? "a FIFO"
                           : S_ISCHR(st.st_mode)  ? "a character device"
                           : S_ISBLK(st.st_mode)  ? "a block device"
                           : S_ISSOCK(st.st_mode) ? "a socket"
                                                  : "not a regular file";
  throw InputError(option, "'" + path + "' is " + kind + ", not a regular file");
}

long require_whole_multiple(const std::string& name, double numerator, double denominator,
                            const std::string& what) {
  require_finite(name, numerator);
  require_positive(name, denominator);
  const double r = numerator / denominator;
  const double k = std::round(r);
  if (!(k >= 1.0) || k > 1e12 || std::abs(r - k) > 1e-6 * std::max(1.0, r)) {
    throw InputError(name, what + " (ratio " + fmt(r) + ")");
  }
  return static_cast<long>(k);
}

}  // namespace oilc
