#pragma once
// Sub-commands of the `oilc` front end. Each registers its options on the app and returns the
// action to run after parsing; the actions only call the libraries and print.
#include <CLI/CLI.hpp>
#include <functional>

namespace oilc::cli {

using Action = std::function<int()>;

Action add_simulate(CLI::App& app);
Action add_keys(CLI::App& app);
Action add_eig(CLI::App& app);
Action add_fixed_point(CLI::App& app);
Action add_sweep(CLI::App& app);
Action add_merge(CLI::App& app);
Action add_locus(CLI::App& app);
Action add_boundary(CLI::App& app);
Action add_region(CLI::App& app);
Action add_prelearn(CLI::App& app);  // cli/prelearn_command.cc
Action add_bench(CLI::App& app);
Action add_check(CLI::App& app);
Action add_robust(CLI::App& app);
Action add_claims(CLI::App& app);
Action add_report(CLI::App& app);
Action add_tune(CLI::App& app);
Action add_fit(CLI::App& app);
Action add_noise(CLI::App& app);
Action add_frequency(CLI::App& app);  // cli/frequency_command.cc
Action add_validate(CLI::App& app);   // cli/validate_command.cc

}  // namespace oilc::cli
