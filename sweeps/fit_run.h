#pragma once
// `oilc fit` and `oilc.fit` as one library call: the options as the user gave them (a
// FitRequest, its rows in fit_option_table()), checked in one order (the width of the
// uncertainty block, the block's stage and file), then the log read and the stages fitted. The
// front ends only parse their arguments into the request and print or convert the run; the
// block is written by write_fit_uncertainty (reports/fit_output.h).
#include <optional>
#include <string>
#include <vector>

#include "analysis/log_fit.h"
#include "model/defaults.h"
#include "model/option_table.h"

namespace oilc {

/// The options of `oilc fit` that run_fit checks, the keywords of `oilc.fit` alike: stage,
/// uncertainty_out and sigmas (its range). The fits check their own (--b, --max-delay, the
/// window).
const std::vector<ParameterSpec>& fit_option_table();

struct FitRequest {
  FrontEnd front_end = FrontEnd::kCommandLine; /**< how a refusal names the options */
  std::string log;                             /**< the CSV's path */
  std::string stage = kDefaultFitStage;
  double b_initial = defaults::kTimeConstant; /**< the DCM stage's first guess [s] */
  PlantFitOptions plant;                      /**< b, the window, max_delay (both stages' window) */
  std::string uncertainty_out;                /**< the uncertainty block's file; empty: none */
  double sigmas = kDefaultUncertaintySigmas;  /**< its width [standard deviations] */
  bool sigmas_given = false;                  /**< refused without uncertainty_out */
};

struct FitRun {
  std::optional<DcmFit> dcm;         /**< the DCM stage, when it ran */
  std::optional<PlantFit> plant;     /**< the plant stage, when it ran */
  std::optional<UncertaintyBox> box; /**< with uncertainty_out: the block to write */
};

/// InputError naming the option as request.front_end spells it (the log's errors name --log),
/// before the log is read; NumericalError as the fits. Writes no file.
FitRun run_fit(const FitRequest& request);

}  // namespace oilc
