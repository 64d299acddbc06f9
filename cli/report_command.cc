#include <iostream>

#include "cli/commands.h"
#include "humanoid/humanoid_simulation.h"
#include "reports/report_data.h"

namespace oilc::cli {

Action add_report(CLI::App& app) {
  auto folder = std::make_shared<std::string>("reports/out");
  auto no_humanoid = std::make_shared<bool>(false);
  app.add_option("--output", *folder, "folder for the data (reports/make_report.py draws from it)")
      ->capture_default_str();
  app.add_flag("--no-humanoid", *no_humanoid,
               "leave out the humanoid section (Section 4.1 on Atlas in DART: several minutes)");
  return [folder, no_humanoid]() {
    const Plant humanoid = humanoid::default_humanoid_plant();
    write_report_data(*folder, std::cerr, *no_humanoid ? nullptr : &humanoid);
    return 0;
  };
}

}  // namespace oilc::cli
