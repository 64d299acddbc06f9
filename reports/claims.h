#pragma once
// The thesis's claims of Sections 3.2, 3.3 and 4.1, each measured by the toolkit: the numbers,
// the criterion they are judged by, the verdict that follows, and the command that reproduces
// them. `oilc claims` prints the table; the report and docs/thesis-claims.md show it.
//
// Every verdict is computed (reports/verdict.h): a claim's function measures named values, and
// `judge` applies the claim's Criterion to them.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "reports/verdict.h"

namespace oilc {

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
