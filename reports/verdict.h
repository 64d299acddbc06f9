#pragma once
// The verdict engine of the claims table: a claim measures named values, and a Criterion (rules
// of conditions on those values) decides its verdict. Nothing else decides a verdict, so a
// changed number changes it. The claims themselves: reports/claims.h.
#include <string>
#include <vector>

namespace oilc {

/// One measured number of a claim: its key (in the JSON), what it is (with its unit) and value.
struct Measurement {
  std::string key;
  std::string what;
  double value = 0.0;
};

/// One condition of a criterion: the measured value `key` tested against `bound`.
struct Condition {
  enum class Test {
    kBelow,          /**< value < bound */
    kAtMost,         /**< value <= bound */
    kAbove,          /**< value > bound */
    kAtLeast,        /**< value >= bound */
    kMagnitudeBelow, /**< |value - target| < bound */
    kYes,            /**< value == 1 (a yes/no measurement is 1 for yes, 0 for no); bound unused */
  };
  std::string key;
  Test test = Test::kBelow;
  double bound = 0.0;
  double target = 0.0; /**< kMagnitudeBelow only */
};

/// The verdict `verdict` applies when every condition of `all` holds.
struct Rule {
  std::string verdict;
  std::vector<Condition> all;
};

/// The rules are tried in order: the first whose conditions all hold gives the verdict, and
/// `otherwise` applies when none does.
struct Criterion {
  std::vector<Rule> rules;
  std::string otherwise;
};

/// Whether `c` holds for the values; std::invalid_argument if `c.key` is not among them.
bool condition_holds(const Condition& c, const std::vector<Measurement>& values);
/// The verdict `criterion` gives for `values`.
std::string judge(const Criterion& criterion, const std::vector<Measurement>& values);
/// The criterion in words, each condition named by the measured value's description.
std::string describe(const Criterion& criterion, const std::vector<Measurement>& values);

struct Claim {
  std::string id;
  std::string source;              /**< thesis section / figure / equation */
  std::string statement;           /**< what the thesis says */
  std::string measured;            /**< what the toolkit measured, in words with the numbers */
  std::vector<Measurement> values; /**< the measured numbers the verdict is computed from */
  Criterion criterion;             /**< how the verdict follows from `values` */
  std::string criterion_text;      /**< describe(criterion, values) */
  std::string verdict;             /**< judge(criterion, values) */
  std::string command;             /**< an oilc command that shows it */
};

/// A claim from its measurement: fills `criterion_text` and `verdict` from `criterion` and `values`.
Claim judged_claim(std::string id, std::string source, std::string statement, std::string measured,
                   std::vector<Measurement> values, Criterion criterion, std::string command);

}  // namespace oilc
