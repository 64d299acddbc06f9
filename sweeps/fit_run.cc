#include "sweeps/fit_run.h"

#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/choice_names.h"
#include "model/errors.h"

namespace oilc {

const std::vector<ParameterSpec>& fit_option_table() {
  using namespace parameter_specs;
  static const std::vector<ParameterSpec> table = {
      choice("stage", kFitStageChoices,
             "dcm (b and d), plant (kappa, lag, delay, d with the model's b) or both"),
      path("uncertainty_out", "write the plant fit as an uncertainty: block for a gains file (YAML)"),
      real("sigmas", kDefaultUncertaintySigmas, 0.0, kMaxUncertaintySigmas, "",
           "width of that block in standard deviations"),
  };
  return table;
}

FitRun run_fit(const FitRequest& q) {
  const FrontEnd fe = q.front_end;
  choice_index(option_name(fe, "stage"), q.stage, kFitStageChoices);
  const bool dcm_stage = q.stage != "plant", plant_stage = q.stage != "dcm";
  const std::string out = option_name(fe, "uncertainty_out");
  // The width of the uncertainty block: refused when out of range, and when there is no block.
  require_option_value(option_row(fit_option_table(), "sigmas"), q.sigmas);
  if (q.sigmas_given && q.uncertainty_out.empty())
    throw InputError(option_name(fe, "sigmas"), "sets the width of the " + out + " block; give " + out);
  if (!q.uncertainty_out.empty()) {
    if (!plant_stage) {
      throw InputError(out, "needs the plant stage (" + option_setting(fe, "stage", "plant") + " or " +
                                option_value(fe, "both") + ")");
    }
    resolve_output_path(q.uncertainty_out, out);  // refuse before the work
    refuse_output_over_input({q.uncertainty_out}, {q.log}, out);
  }
  const DcmLog log = read_dcm_log(q.log);
  FitRun run;
  if (dcm_stage) run.dcm = fit_dcm_model(log, q.b_initial, q.plant.from, q.plant.to);
  if (plant_stage) run.plant = fit_plant_model(log, q.plant);
  if (!q.uncertainty_out.empty()) run.box = uncertainty_from_fit(*run.plant, q.sigmas);
  return run;
}

}  // namespace oilc
