#pragma once
// The thesis's claims of Sections 3.2, 3.3 and 4.1, each measured by the toolkit: the number,
// the verdict, and the command that reproduces it. `oilc claims` prints the table; the report
// and docs/thesis-claims.md show it.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace oilc {

struct Claim {
  std::string id;
  std::string source;     /**< thesis section / figure / equation */
  std::string statement;  /**< what the thesis says */
  std::string measured;   /**< what the toolkit measured, with numbers */
  std::string verdict;    /**< "holds", "approximately", "fails" */
  std::string command;    /**< an oilc command that shows it */
  std::string criterion = {};  /**< how the verdict follows from the measured values (where stated) */
};

/// Computes every claim (a few seconds: spectra, boundaries, short simulations).
std::vector<Claim> evaluate_claims();

nlohmann::json claims_json(const std::vector<Claim>& claims);
void print_claims_markdown(std::ostream& out, const std::vector<Claim>& claims);
void print_claims_text(std::ostream& out, const std::vector<Claim>& claims);

}  // namespace oilc
