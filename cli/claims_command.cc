#include <iostream>

#include "cli/commands.h"
#include "reports/claims.h"

namespace oilc::cli {

Action add_claims(CLI::App& app) {
  auto format = std::make_shared<std::string>("text");
  app.add_option("--format", *format, "text, markdown or json")
      ->check(CLI::IsMember({"text", "markdown", "json"}))->capture_default_str();
  return [format]() {
    const auto claims = evaluate_claims();
    if (*format == "json") std::cout << claims_json(claims).dump(2) << "\n";
    else if (*format == "markdown") print_claims_markdown(std::cout, claims);
    else print_claims_text(std::cout, claims);
    return 0;
  };
}

}  // namespace oilc::cli
