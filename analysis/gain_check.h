#pragma once
// The gain check a robot repository runs in its CI: its walking timing, model and learning
// gains as it keeps them (a YAML file), the matching iteration matrix, and a verdict.
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/learning_axes.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "model/parameters.h"

namespace oilc {

/// The keys of a gains file, with thesis defaults and ranges (docs/configuration.md, "Keys of a gains file").
const std::vector<ParameterSpec>& gain_file_parameters();

/// The iteration model of a gains file: n = 2 (T_SS + T_DS) / dt_ILC (must be whole),
/// ds_share = T_DS / (T_SS + T_DS). InputError naming the key otherwise.
IterationModel gain_file_model(const ParameterSet& p);

struct GainVerdict {
  IterationModel model;
  SpectrumReport spectrum; /**< at the nominal plant */
  double margin = 0.0;
  UncertaintyBox box;
  std::optional<WorstCase> robust; /**< over the box, when the file has one */
  bool pass = false;               /**< rho <= 1 - margin and not marginal (the worst case with a box) */
  /// The nominal rho lies within its numerical uncertainty of 1 (docs/lifted-model.md): the
  /// arithmetic cannot tell stable from unstable, and the check fails whatever the margin.
  bool marginal = false;
  bool rule_says_stable = false; /**< |k_f - k_l| < 1 for every k_f and k_l in the file */
  /// The nominal rho of each independent axis (the worst cases per axis are in robust->axes);
  /// empty when turning couples the axes.
  std::vector<AxisRadius> axes;
  /// The axis whose rho (the larger of nominal and worst case) decides the verdict: "sagittal",
  /// "lateral", "both" (alike axes); empty when the axes are coupled.
  std::string deciding_axis;
};

struct CheckOptions {
  double margin = 0.0; /**< pass only if rho <= 1 - margin, [0, 1] (--margin) */
  /// The nominal spectrum's ||A||_2 and transient peak (they build the matrix; the verdict does
  /// not need them: --no-norms), and the powers the peak search may take (--max-power).
  bool norms = true;
  int max_power = kDefaultMaxPower;
  RobustOptions robust;
  /// The spectral route (auto in `oilc check`; the verdict must not depend on it).
  SpectrumMethod method = SpectrumMethod::kAuto;
};

/// The plant settings a command may write over a gains file's keys (the plant flags of `oilc
/// check` and `oilc tune`, the Python keywords): the setting's name as in ModelSettings (the
/// keyword; the flag is it with '-' for '_') and the gains-file key it overrides.
const std::vector<std::pair<std::string, std::string>>& gain_file_plant_keys();

/// One plant setting given over a gains file: its key, its value as text, and its name as the
/// user typed it (for messages).
struct PlantKeyValue {
  std::string key, text, name;
};
/// Writes each value over its key of `p` (checked against the key's range; an InputError names
/// the value's name) and returns key -> name of the keys set. The lowpass cutoff is refused,
/// naming it, unless the measurement then is dcm-model.
std::map<std::string, std::string> set_plant_keys(ParameterSet& p, const std::vector<PlantKeyValue>& values);

/// Without an uncertainty block the verdict is the nominal rho's; with one, the worst case
/// over the box must also be <= 1 - margin.
GainVerdict check_gains(const ParameterSet& p, const CheckOptions& options = {});

/// The `uncertainty:` block of a gains file, empty when the file has none; a range the block
/// does not give holds that error at `nominal`'s value. `with_file_model`: the box goes with
/// the file's own model, so a delay range needs the file's control.sample_time (InputError
/// naming uncertainty.delay_samples); false when the model comes from elsewhere (region --robust).
std::optional<UncertaintyBox> gain_file_uncertainty(const ParameterSet& p, const PlantMismatch& nominal,
                                                    bool with_file_model = true);

}  // namespace oilc
