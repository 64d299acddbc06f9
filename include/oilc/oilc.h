#pragma once
// The public header of the oilc library (docs/library.md): the stable robot-side entry points of
// the model and analysis modules. Link oilc::model and oilc::analysis.
//
// Stable entry points:
//   oilc::VrpOilcLearner        the online learner of Algorithm 1 (model/learner.h); update()
//                               allocates nothing, for a real-time loop
//   oilc::StepPlan              the step plan that gives the learner its waypoints (model/step_plan.h)
//   oilc::constant_gain_model   the one-axis iteration model with constant gains
//                               (analysis/iteration_model.h)
//   oilc::spectral_radius_of    rho of the iteration matrix by the fastest route that applies
//   oilc::analyse_spectrum      rho, eigenvalues, ||A||_2, transient peak (analysis/spectrum_routes.h)
//   oilc::InputError            bad input, naming the parameter (model/errors.h)
// Everything else is internal (installed under include/oilc/internal/, not stable between minor
// versions); the higher modules (io, sweeps, reports) are included by their own headers there,
// e.g. "sweeps/sweep.h".
#include "analysis/iteration_model.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/learner.h"
#include "model/step_plan.h"
#include "oilc_version.h"
