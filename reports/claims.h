#pragma once
// The thesis's claims of Sections 3.2, 3.3 and 4.1, each measured by the toolkit: the numbers,
// the criterion they are judged by, the verdict that follows, and the command that reproduces
// them. `oilc claims` prints the table; the report and docs/thesis-claims.md show it.
//
// Every verdict is computed: a claim's function measures named values, and `judge` applies the
// claim's Criterion to them. Nothing else decides a verdict, so a changed number changes it.
#include <nlohmann/json.hpp>
#include <ostream>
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
  Criterion rule;                  /**< how the verdict follows from `values` */
  std::string criterion;           /**< describe(rule, values) */
  std::string verdict;             /**< judge(rule, values) */
  std::string command;             /**< an oilc command that shows it */
};

/// A claim from its measurement: fills `criterion` and `verdict` from `rule` and `values`.
Claim judged_claim(std::string id, std::string source, std::string statement, std::string measured,
                   std::vector<Measurement> values, Criterion rule, std::string command);

/// One row of the claims table: the claim's id and the function that measures and judges it.
struct ClaimEntry {
  const char* id;
  Claim (*evaluate)();
};

/// Every claim, in the order of the table (the thesis's claims, then the robustness claims).
const std::vector<ClaimEntry>& claims_table();

/// Computes every claim of the table (a few seconds: spectra, boundaries, short simulations).
std::vector<Claim> evaluate_claims();

/// One object per claim: id, source, statement, measured (words), values (key -> number),
/// criterion (words), verdict, command.
nlohmann::json claims_json(const std::vector<Claim>& claims);
void print_claims_markdown(std::ostream& out, const std::vector<Claim>& claims);
void print_claims_text(std::ostream& out, const std::vector<Claim>& claims);

}  // namespace oilc
