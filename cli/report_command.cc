#include <iostream>

#include "cli/commands.h"
#include "reports/report_data.h"

namespace oilc::cli {

Action add_report(CLI::App& app) {
  auto folder = std::make_shared<std::string>("reports/out");
  app.add_option("--output", *folder, "folder for the data (reports/make_report.py draws from it)")
      ->capture_default_str();
  return [folder]() {
    write_report_data(*folder, std::cerr);
    return 0;
  };
}

}  // namespace oilc::cli
