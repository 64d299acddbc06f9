#include "reports/verdict.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace oilc {
namespace {

using Test = Condition::Test;

std::string bound_text(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

const Measurement& find_value(const std::vector<Measurement>& values, const std::string& key) {
  for (const Measurement& m : values) {
    if (m.key == key) return m;
  }
  throw std::invalid_argument("claim criterion: no measured value '" + key + "'");
}

std::string test_text(const Condition& c, const std::string& what) {
  switch (c.test) {
    case Test::kBelow:
      return what + " < " + bound_text(c.bound);
    case Test::kAtMost:
      return what + " <= " + bound_text(c.bound);
    case Test::kAbove:
      return what + " > " + bound_text(c.bound);
    case Test::kAtLeast:
      return what + " >= " + bound_text(c.bound);
    case Test::kMagnitudeBelow:
      return (c.target == 0.0 ? "|" + what + "|" : "|" + what + " - " + bound_text(c.target) + "|") + " < " +
             bound_text(c.bound);
    case Test::kYes:
      return what;
  }
  return what;
}

}  // namespace

bool condition_holds(const Condition& c, const std::vector<Measurement>& values) {
  const double v = find_value(values, c.key).value;
  switch (c.test) {
    case Test::kBelow:
      return v < c.bound;
    case Test::kAtMost:
      return v <= c.bound;
    case Test::kAbove:
      return v > c.bound;
    case Test::kAtLeast:
      return v >= c.bound;
    case Test::kMagnitudeBelow:
      return std::abs(v - c.target) < c.bound;
    case Test::kYes:
      return v == 1.0;
  }
  return false;
}

std::string judge(const Criterion& criterion, const std::vector<Measurement>& values) {
  for (const Rule& r : criterion.rules) {
    if (std::all_of(r.all.begin(), r.all.end(),
                    [&](const Condition& c) { return condition_holds(c, values); })) {
      return r.verdict;
    }
  }
  return criterion.otherwise;
}

std::string describe(const Criterion& criterion, const std::vector<Measurement>& values) {
  std::string out;
  for (const Rule& r : criterion.rules) {
    out += (out.empty() ? "" : "; ") + r.verdict + " if ";
    for (size_t i = 0; i < r.all.size(); ++i) {
      out += (i ? " and " : "") + test_text(r.all[i], find_value(values, r.all[i].key).what);
    }
  }
  return out + "; " + criterion.otherwise + " otherwise";
}

Claim judged_claim(std::string id, std::string source, std::string statement, std::string measured,
                   std::vector<Measurement> values, Criterion criterion, std::string command) {
  Claim c;
  c.id = std::move(id);
  c.source = std::move(source);
  c.statement = std::move(statement);
  c.measured = std::move(measured);
  c.values = std::move(values);
  c.criterion = std::move(criterion);
  c.criterion_text = describe(c.criterion, c.values);
  c.verdict = judge(c.criterion, c.values);
  c.command = std::move(command);
  return c;
}

}  // namespace oilc
