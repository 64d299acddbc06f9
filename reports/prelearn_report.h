#pragma once
// Output of `oilc prelearn` and the report's pre-learning part: the Figure 4.6 analog (fast
// walking with and without the pre-learned knowledge of Section 3.1.3) and its claim
// (docs/prelearning.md).
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "model/parameters.h"
#include "model/prelearn.h"
#include "model/simulator.h"
#include "reports/verdict.h"
#include "sweeps/prelearn_build.h"

namespace oilc {

nlohmann::json prelearn_prediction_json(const PrelearnDatabase& db, const PrelearnQuery& q,
                                        const PrelearnPrediction& r);
void print_prelearn_prediction(std::ostream& out, const PrelearnDatabase& db, const PrelearnQuery& q,
                               const PrelearnPrediction& r);
nlohmann::json prelearn_validation_json(const PrelearnDatabase& db, const PrelearnQuery& q,
                                        const std::vector<PrelearnValidationRow>& rows);
void print_prelearn_validation(std::ostream& out, const PrelearnDatabase& db, const PrelearnQuery& q,
                               const std::vector<PrelearnValidationRow>& rows);

/// The conditions of the Figure 4.6 analog, the same for the database and the test walk: the
/// thesis's sample gains (k_l,sa = 1, k_l,la = 0.5, k_f = 1 / 0.5) and repetitive model errors
/// and disturbances: a 30 N lateral push, CoP offsets under the stance foot in SS (10 mm outward,
/// 10 mm forward), a 3 N s mean touchdown impulse and a 5 % mass error.
ParameterSet prelearn_figure_conditions();
/// The test walk of Section 4.1.2 under `conditions`: T_SS 0.7 s, T_DS 0.2 s, 0.15 m steps,
/// k_l,sa = k_l,la = 0.4, k_f = 1 in SS and 0.5 in DS, `iterations` iterations.
ParameterSet prelearn_fast_walk(const ParameterSet& conditions, int iterations);

struct PrelearnRun {
  std::string label;
  std::vector<IterationErrors> iterations;
};

struct PrelearnFigure {
  PrelearnDatabase database;
  PrelearnQuery query; /**< the fast walk's theta* and the default prediction */
  PrelearnPrediction prediction;
  std::vector<PrelearnRun> runs; /**< without, with (default), with (the thesis's literal forms) */
};

/// Builds the Table A.2 database under prelearn_figure_conditions() and walks the fast walk
/// without and with pre-learning (a second or two in Release).
PrelearnFigure compute_prelearn_figure(int iterations = 10);

/// "Pre-learning lowers the iteration-0 error and converges faster" (Section 4.1.2, Figure 4.6),
/// verdict computed from the figure's numbers by the criterion it states.
Claim prelearn_claim(const PrelearnFigure& f);
Claim prelearn_claim();

/// The lifted model beside the simulation (docs/prelearning.md): the fast walk under the 30 N
/// lateral push alone (the lifted model's constant disturbance), with a database learned under
/// it. From the state at the start of iteration 0, s_0 = (x_0, u_0 = Delta V(theta*) or 0), the
/// iteration map gives s_1 = A s_0 + c, and each iteration's predicted error is the mean over its
/// waypoints of |v_m - v_d| (lateral); the simulation's is e_m,lateral (3.14).
struct PrelearnLiftedComparison {
  double simulated_without[2] = {0, 0}, lifted_without[2] = {0, 0}; /**< iterations 0, 1 [m] */
  double simulated_with[2] = {0, 0}, lifted_with[2] = {0, 0};       /**< iterations 0, 1 [m] */
};
PrelearnLiftedComparison compare_prelearn_with_lifted_model();

/// Writes prelearn_fig4_6.csv (run, iteration, e_m, e_m_sagittal, e_m_lateral, e_true [m]),
/// prelearn_delta_v.csv (the prediction and its neighbours), prelearn_lifted.csv (the lifted
/// model beside the simulation, [m]) and prelearn_database.json into
/// `folder`; returns the file names.
std::vector<std::string> write_prelearn_data(const std::string& folder);

}  // namespace oilc
