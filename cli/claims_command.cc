#include <iostream>

#include "cli/commands.h"
#include "humanoid/humanoid_simulation.h"
#include "model/errors.h"
#include "reports/claims.h"
#include "reports/humanoid_report.h"

namespace oilc::cli {

Action add_claims(CLI::App& app) {
  auto format = std::make_shared<std::string>("text");
  auto json = std::make_shared<bool>(false);
  app.add_option("--format", *format, "text, markdown or json")
      ->check(CLI::IsMember({"text", "markdown", "json"}))
      ->capture_default_str();
  app.add_flag("--json", *json,
               "the same as --format json: per claim its measured values, criterion and verdict");
  auto plant = std::make_shared<std::string>("point-mass");
  app.add_option(
         "--plant", *plant,
         "point-mass (the thesis's claims on the toolkit's models), or humanoid: Section 4.1's claims on "
         "Atlas in DART (several minutes)")
      ->capture_default_str();
  return [format, json, plant, &app]() {
    // --json is --format json: with another --format the two contradict each other.
    if (*json && app.count("--format") > 0 && *format != "json") {
      throw InputError("--format",
                       "'" + *format + "' contradicts --json (the same as --format json); give one");
    }
    const auto claims =
        parse_plant("--plant", *plant) == PlantKind::kHumanoid
            ? humanoid_claims(run_humanoid_experiments(humanoid::default_humanoid_plant(), &std::cerr))
            : evaluate_claims();
    if (*json || *format == "json")
      std::cout << claims_json(claims).dump(2) << "\n";
    else if (*format == "markdown")
      print_claims_markdown(std::cout, claims);
    else
      print_claims_text(std::cout, claims);
    return 0;
  };
}

}  // namespace oilc::cli
