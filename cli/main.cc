// oilc: analysis and verification of VRP-OILC (online iterative learning of the VRP for
// DCM-based biped walking). Exit status: 0 success, 1 a check that failed (oilc check; oilc
// fixed-point with rho >= 1, which has no converged offsets),
// 2 bad input (the message names the parameter and its range), 3 a numerical failure,
// 130 / 143 SIGINT / SIGTERM (temporary files removed).
#include <iostream>
#include <map>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "io/atomic_file.h"
#include "model/errors.h"
#include "oilc_version.h"

int main(int argc, char** argv) {
  oilc::install_temporary_file_cleanup();  // SIGINT / SIGTERM: no temporary left, exit 130 / 143
  CLI::App app{"oilc " OILC_VERSION
               ": analyse and verify VRP-OILC, the online iterative learning control of the VRP "
               "for DCM-based biped walking"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(OILC_VERSION));
  std::map<CLI::App*, oilc::cli::Action> actions;
  auto reg = [&](const char* name, const char* help, oilc::cli::Action (*add)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, help);
    actions[sub] = add(*sub);
  };
  reg("simulate", "closed-loop simulation of DCM walking with the online learner (point mass or humanoid)",
      oilc::cli::add_simulate);
  reg("keys",
      "list the configuration keys of `simulate` (or of a gains file, --gains) with defaults and ranges",
      oilc::cli::add_keys);
  reg("eig", "eigenvalues, spectral radius, ||A||_2 and transient peak of the iteration matrix",
      oilc::cli::add_eig);
  reg("fixed-point", "converged VRP under a constant lateral force, by every route",
      oilc::cli::add_fixed_point);
  reg("sweep", "spectra over a grid of (n, T_iter or T, k_f, k_l, b, k_xi) to CSV + JSON",
      oilc::cli::add_sweep);
  reg("merge", "rebuild a sharded sweep or region map from its shards", oilc::cli::add_merge);
  reg("locus", "eigenvalue branches and the maximum-eigenvalue locus over k_l, k_f or T_iter",
      oilc::cli::add_locus);
  reg("boundary", "stable gain intervals (ends to 1e-9) or the critical T_iter", oilc::cli::add_boundary);
  reg("region", "(k_f, k_l) stability map against the rule |k_f - k_l| < 1", oilc::cli::add_region);
  reg("check", "gain check for a robot's CI: exit 0 if rho <= 1 - margin, 1 if not, 2 on a bad file",
      oilc::cli::add_check);
  reg("robust", "worst-case rho over a gains file's uncertainty box, margin scale, sensitivities",
      oilc::cli::add_robust);
  reg("tune", "learning gains with the smallest worst-case rho over the walking timings (NLopt)",
      oilc::cli::add_tune);
  reg("fit", "fit b, the plant errors (force scale, lag, delay) and a VRP disturbance to a log (Ceres)",
      oilc::cli::add_fit);
  reg("claims", "the thesis's claims of Sections 3.2, 3.3 and 4.1 against the toolkit's numbers",
      oilc::cli::add_claims);
  reg("report", "write the data behind the report's figures (see reports/make_report.py)",
      oilc::cli::add_report);
  reg("noise", "stationary RMS of the learned offsets and VRP errors under error-signal noise",
      oilc::cli::add_noise);
  reg("frequency", "the repetitive-control view: Bode / Nyquist data of H, the small-gain certificate",
      oilc::cli::add_frequency);
  reg("prelearn", "pre-learned knowledge database (3.4)-(3.12): build, predict, validate",
      oilc::cli::add_prelearn);
  reg("validate", "the learning rate predicted from a short log against a long walk (point mass or humanoid)",
      oilc::cli::add_validate);
  reg("bench", "speed figures: simulation, polynomial vs dense vs numpy, maps", oilc::cli::add_bench);
  oilc::cli::require_finite_numbers(app);  // no empty, NaN or infinite number reaches a command
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "oilc: " << e.what() << "\n";
    return 2;
  }
  CLI::App* parsed = nullptr;
  for (auto& [sub, action] : actions) {
    if (sub->parsed()) parsed = sub;
  }
  if (parsed == nullptr) return 2;
  try {
    return actions[parsed]();
  } catch (const oilc::InputError& e) {
    std::cerr << "oilc: " << oilc::cli::as_typed(e, parsed).what() << "\n";
    return 2;
  } catch (const oilc::ResourceLimitError& e) {  // the message names the size and the limit
    // Its parameter spelled as the user typed it, like an InputError's ("waypoints" -> --waypoints).
    std::cerr << "oilc: " << oilc::cli::as_typed(oilc::InputError(e.parameter(), e.reason()), parsed).what()
              << "\n";
    return 2;
  } catch (const oilc::NumericalError& e) {
    std::cerr << "oilc: numerical failure: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "oilc: error: " << e.what() << "\n";
    return 3;
  }
}
