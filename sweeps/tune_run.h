#pragma once
// `oilc tune` and `oilc.tune` as one library call: the options as the user gave them (a
// TuneRequest), checked in one order (the options of the other objective, the choices, the
// ranges, the output file, the cost), then the NLopt search (objective rho) or the Pareto front.
// The front ends only parse their arguments into the request and print or convert the run.
#include <functional>
#include <map>
#include <ostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/pareto.h"
#include "model/option_table.h"
#include "model/parameters.h"

namespace oilc {

/// Every option of the command beside the plant options: tuning_option_table(),
/// pareto_option_table(), and t_iter and output (each row's key is the Python keyword).
const std::vector<ParameterSpec>& tune_option_table();

struct TuneRequest {
  FrontEnd front_end = FrontEnd::kCommandLine; /**< how a refusal names the options */
  std::string label = "oilc tune";             /**< of the cost estimate's lines */
  /// The gains file's keys, the plant options already written over them (set_plant_keys), and
  /// the map key -> option of those: an error on such a key names the option.
  ParameterSet gains{gain_file_parameters()};
  std::map<std::string, std::string> renamed;
  std::string t_iter; /**< the durations as a list ("1.8,2.4"); empty: the file's */
  std::string tune = kTunedGainChoices[0];
  std::string axis = kTunedAxisChoices[0];
  std::pair<double, double> kl_range{TuningSpec{}.kl_lo, TuningSpec{}.kl_hi};
  std::pair<double, double> kf_ds_range{TuningSpec{}.kf_ds_lo, TuningSpec{}.kf_ds_hi};
  int max_evaluations = TuningSpec{}.max_evaluations;
  std::string objective = kTuneObjectiveChoices[0];
  std::string convergence = kConvergenceChoices[0];
  double noise_sigma = ParetoSpec{}.noise_sigma;
  int points = ParetoSpec{}.points;
  int refine = ParetoSpec{}.refine;
  std::string output;     /**< pareto: the CSV of every gain evaluated; empty: none */
  std::string gains_path; /**< the gains file read, if any: the output must not replace it */
  /// The keys of the options the user gave: one of the other objective is refused by name.
  std::set<std::string> given;
  bool force = false;               /**< run work beyond the cost limits */
  std::ostream* estimate = nullptr; /**< where the cost estimate is printed; nullptr: nowhere */
  std::function<void(const std::string& stage, long done, long total)> progress; /**< TuningSpec's */
};

struct TuneRun {
  bool pareto = false; /**< objective pareto: `front` and `front_result`; else `tuning`, `result` */
  TuningSpec tuning;
  TuningResult result;
  ParetoSpec front;
  ParetoResult front_result;
};

/// InputError naming the option as request.front_end spells it, ResourceLimitError naming the
/// option that sets the cost (points; max_evaluations, or t_iter with several durations).
/// Writes no file: the caller writes `output` (write_pareto_csv) from the run.
TuneRun run_tune(const TuneRequest& request);

}  // namespace oilc
