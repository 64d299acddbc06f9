#pragma once
// The pre-learned knowledge database built on the simulator (Section 3.1.3, (3.4)-(3.6)) and its
// leave-one-out validation (docs/prelearning.md). Samples run in parallel (TBB); the database does
// not depend on the thread count or the order the samples finish in.
#include <string>
#include <utility>
#include <vector>

#include "model/parameters.h"
#include "model/prelearn.h"
#include "model/prelearn_config.h"

namespace oilc {

/// Table A.2: sagittal straight walking d_sa in {-10, 15} cm, lateral straight walking d_la in
/// {-8, 8} cm, circle walking Delta alpha in {-10, 10} deg (with 15 cm steps: a toolkit choice,
/// the table gives no step for it), each at T_iter 2.0 s (T_SS 0.8, T_DS 0.2) and 2.4 s (0.9, 0.3).
std::vector<PrelearnSampleSpec> thesis_prelearn_samples();
/// theta = (T_SS, T_DS, d_sa, d_la, Delta alpha) as configuration keys.
std::vector<std::string> thesis_prelearn_axes();
/// The gains of Section 4.1.2 (k_l,sa = 1, k_l,la = 0.5, k_f = 1 in SS and 0.5 in DS) and three
/// walking iterations: set before the user's --config and --set.
void apply_thesis_prelearn_defaults(ParameterSet& p);

/// "a,b,c" as a list of keys (--axes).
std::vector<std::string> split_prelearn_axes(const std::string& text);

struct PrelearnBuildSpec {
  ParameterSet conditions; /**< every key of the walks before a sample's settings */
  std::vector<std::string> axes = thesis_prelearn_axes();
  std::vector<PrelearnSampleSpec> samples = thesis_prelearn_samples();
  int extract_iteration = 1; /**< (3.4) at the start of this iteration (thesis: 1) */
  int threads = 0;           /**< 0: all cores */
  bool progress = false;     /**< progress lines on stderr */
};

/// Walks each sample with the learner on and stores Delta V = R_1^T (V_l,1 - V_d,1) (3.4).
/// InputError naming the key for a bad sample setting or axis.
PrelearnDatabase build_prelearn_database(const PrelearnBuildSpec& spec);

struct PrelearnValidationRow {
  int sample = 0;
  std::string label;
  double rms_error = 0.0;   /**< RMS over the waypoints of |predicted - learned Delta V| [m] */
  double rms_delta_v = 0.0; /**< RMS of |learned Delta V| [m] */
  std::vector<PrelearnNeighbour> neighbours;
};

/// Leave-one-out: each sample predicted from the others at its own theta and timing.
std::vector<PrelearnValidationRow> validate_prelearn_database(const PrelearnDatabase& db, int k,
                                                              PrelearnDistance distance,
                                                              PrelearnResampling resampling);

}  // namespace oilc
