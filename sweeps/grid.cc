#include "sweeps/grid.h"

#include <cmath>
#include <sstream>

#include "model/errors.h"
#include "model/parameters.h"

namespace oilc {
namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(s);
  while (std::getline(is, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}
}  // namespace

ParameterValues parse_values(const std::string& name, const std::string& text, long max_values) {
  ParameterValues p{name, text, {}};
  if (text.find(':') != std::string::npos) {
    const auto parts = split(text, ':');
    if (parts.size() != 3) throw InputError(name, "a range is FROM:TO:STEP, got '" + text + "'");
    const double from = parse_real(name, parts[0]), to = parse_real(name, parts[1]),
                 step = parse_real(name, parts[2]);
    if (step == 0.0 || (to - from) * step < 0.0) {
      throw InputError(name, "the step of '" + text + "' must be non-zero and point from FROM to TO");
    }
    const double count = std::floor((to - from) / step + 1e-9) + 1.0;
    if (count > static_cast<double>(max_values)) {
      throw InputError(name, "'" + text + "' gives more than " + std::to_string(max_values) + " values");
    }
    const long k = static_cast<long>(count);
    p.values.reserve(static_cast<size_t>(k));
    for (long i = 0; i < k; ++i) p.values.push_back(from + static_cast<double>(i) * step);
    // When the step lands on TO (up to rounding), end exactly on TO.
    if (std::abs(p.values.back() - to) <= 1e-9 * std::max(1.0, std::abs(step))) p.values.back() = to;
  } else {
    for (const std::string& item : split(text, ',')) p.values.push_back(parse_real(name, item));
    if (static_cast<long>(p.values.size()) > max_values) throw InputError(name, "too many values");
  }
  if (p.values.empty()) throw InputError(name, "no values in '" + text + "'");
  return p;
}

Grid::Grid(std::vector<ParameterValues> axes) : axes_(std::move(axes)) {
  for (const auto& a : axes_) {
    if (a.values.empty()) throw InputError(a.name, "no values");
    if (static_cast<double>(size_) * static_cast<double>(a.values.size()) > 4e12) {
      throw InputError(a.name, "the grid is too large");
    }
    size_ *= static_cast<long>(a.values.size());
  }
}

std::vector<double> Grid::at(long index) const {
  std::vector<double> v(axes_.size());
  for (size_t k = axes_.size(); k-- > 0;) {
    const long m = static_cast<long>(axes_[k].values.size());
    v[k] = axes_[k].values[static_cast<size_t>(index % m)];
    index /= m;
  }
  return v;
}

ShardRange shard_range(long size, int index, int count) {
  const long begin = static_cast<long>((static_cast<__int128>(size) * index) / count);
  const long end = static_cast<long>((static_cast<__int128>(size) * (index + 1)) / count);
  return {begin, end};
}

void parse_shard(const std::string& text, int& index, int& count) {
  const auto parts = split(text, '/');
  if (parts.size() != 2) throw InputError("--shard", "expected I/N, got '" + text + "'");
  const long i = parse_integer("--shard", parts[0]), n = parse_integer("--shard", parts[1]);
  if (n < 1 || n > 1000000 || i < 0 || i >= n) {
    throw InputError("--shard", "I/N needs 0 <= I < N <= 1000000, got '" + text + "'");
  }
  index = static_cast<int>(i);
  count = static_cast<int>(n);
}

}  // namespace oilc
