// The per-axis answers of check, robust and tune against independent routes: the plane's dense
// spectrum against the one-axis radii, each axis's worst case against a dense radius at its
// plant, and tuned gains pasted into a gains file against the check of that file.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>
#include <sstream>
#include <string>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/learning_axes.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"

namespace oilc {
namespace {

// The spectral radius from the eigenvalues of the built matrix (Eigen's dense solver), the
// route that shares nothing with the polynomials of spectral_radius_of.
double dense_radius(const IterationModel& m) {
  const Eigen::MatrixXd a = build_iteration_matrix(m);
  return a.eigenvalues().cwiseAbs().maxCoeff();
}

IterationModel per_axis_model(double kf, double kl_sagittal, double kl_lateral) {
  IterationModel m = constant_gain_model(24, 1.2, kf, kl_lateral);
  m.kl_sagittal = kl_sagittal;
  return m;
}

TEST(LearningAxes, ThePlaneIsTheUnionOfItsAxesOnRandomPlants) {
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<double> gain(0.05, 1.9), kf(0.5, 1.0), mass(-0.2, 0.3), lag(0.0, 0.03);
  for (int trial = 0; trial < 60; ++trial) {
    IterationModel m = per_axis_model(kf(rng), gain(rng), gain(rng));
    if (trial % 2 == 1) {  // the mismatch polynomial's route (or dense) for half of them
      m.plant.mass_error = mass(rng);
      const double l = lag(rng);
      m.plant.actuation_lag = l < 0.005 ? 0.0 : l;
    }
    switch (trial % 6) {  // the other routes and loops: per-phase k_f, the Q-filter, a sampled delay
      case 2:
        m.kf_ds = kf(rng);
        break;
      case 3:
        m.q_filter = 2;
        break;
      case 5:
        m.plant.sample_time = 0.001;
        m.plant.delay_samples = 3;
        m.mode = ErrorSignal::kCommanded;
        break;
      default:
        break;
    }
    const std::vector<AxisRadius> axes = axis_radii(m);
    ASSERT_EQ(axes.size(), 2u);
    EXPECT_EQ(axes[0].axis, "sagittal");
    EXPECT_EQ(axes[0].kl, m.kl_sagittal);
    EXPECT_EQ(axes[1].axis, "lateral");
    double plane = 0.0;
    for (const AxisRadius& a : axes) {
      const double dense = dense_radius(axis_model(m, a.axis));
      EXPECT_NEAR(a.spectral_radius, dense, 1e-9 * std::max(1.0, dense))
          << "trial " << trial << " " << a.axis;
      plane = std::max(plane, a.spectral_radius);
    }
    const double dense_plane = dense_radius(m);
    EXPECT_NEAR(plane, dense_plane, 1e-9 * std::max(1.0, dense_plane)) << "trial " << trial;
  }
}

TEST(LearningAxes, AlikeAxesAreOneLoopAndTurningCouplesThem) {
  IterationModel m = per_axis_model(1.0, 0.5, 0.5);
  m.planar = true;
  const std::vector<LearningAxis> alike = learning_axes(m);
  ASSERT_EQ(alike.size(), 1u);
  EXPECT_EQ(alike[0].name, "both");
  EXPECT_FALSE(alike[0].model.planar);
  EXPECT_NEAR(spectral_radius_of(alike[0].model), dense_radius(m), 1e-10);

  m.kl_sagittal = 1.0;
  m.turn_angle = 0.1;
  EXPECT_FALSE(axes_uncoupled(m));
  EXPECT_TRUE(learning_axes(m).empty());
  EXPECT_TRUE(axis_radii(m).empty());
  EXPECT_THROW(axis_model(m, "lateral"), std::logic_error);
}

UncertaintyBox lag_and_mass_box() {
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.height_error = {-0.02, 0.02};
  box.actuation_lag = {0.0, 0.02};
  return box;
}

TEST(LearningAxes, EachAxisWorstCaseIsThatAxisRadiusAtItsPlant) {
  IterationModel m = per_axis_model(1.0, 1.0, 0.5);
  m.kf_ds = 0.7;  // varying forgetting: the sagittal and the lateral worst plants differ
  const UncertaintyBox box = lag_and_mass_box();
  const WorstCase w = worst_case(m, box, RobustOptions{});
  ASSERT_EQ(w.axes.size(), 2u);
  double largest = 0.0;
  std::string largest_axis;
  for (const AxisWorstCase& a : w.axes) {
    IterationModel at = axis_model(m, a.axis);
    at.plant = a.point;
    EXPECT_NEAR(a.spectral_radius, dense_radius(at), 1e-9) << a.axis;
    if (a.spectral_radius > largest) {
      largest = a.spectral_radius;
      largest_axis = a.axis;
    }
  }
  EXPECT_EQ(w.spectral_radius, largest);
  EXPECT_EQ(w.deciding_axis, largest_axis);
  // The split search loses nothing of the plane: no corner of the box, evaluated densely on the
  // coupled-free plane, is worse than the worst case found.
  for (double mass : {box.mass_error.first, box.mass_error.second}) {
    for (double height : {box.height_error.first, box.height_error.second}) {
      for (double lag : {box.actuation_lag.first, box.actuation_lag.second}) {
        IterationModel corner = m;
        corner.plant.mass_error = mass;
        corner.plant.height_error = height;
        corner.plant.actuation_lag = lag;
        EXPECT_LE(dense_radius(corner), w.spectral_radius + 1e-9) << mass << " " << height << " " << lag;
      }
    }
  }
}

ParameterSet small_gains_file() {
  ParameterSet p(gain_file_parameters());
  p.set("walking.t_ss", "0.25");
  p.set("walking.t_ds", "0.05");
  p.set("walking.dt_ilc", "0.025");  // 24 waypoints
  p.set("learning.kf_ss", "1.0");
  p.set("learning.kf_ds", "0.5");
  p.set("learning.kl_sagittal", "1.0");
  p.set("learning.kl_lateral", "0.3");
  p.set("learning.mode", "commanded");
  return p;
}

TEST(LearningAxes, CheckNamesTheAxisThatDecides) {
  ParameterSet p = small_gains_file();
  const GainVerdict v = check_gains(p);
  ASSERT_EQ(v.axes.size(), 2u);
  // k_l = 0.3 against k_f of 1 and 0.5 contracts by about 0.7 per iteration, k_l = 1 by 0.5.
  const double sagittal = dense_radius(axis_model(v.model, "sagittal"));
  const double lateral = dense_radius(axis_model(v.model, "lateral"));
  EXPECT_NEAR(v.axes[0].spectral_radius, sagittal, 1e-9);
  EXPECT_NEAR(v.axes[1].spectral_radius, lateral, 1e-9);
  EXPECT_EQ(v.deciding_axis, lateral > sagittal ? "lateral" : "sagittal");
  EXPECT_NEAR(v.spectrum.spectral_radius, std::max(sagittal, lateral), 1e-9);

  // With a box the decision is the larger of nominal and worst case, per axis.
  p.set("uncertainty.mass_error", "-0.1,0.2");
  p.set("uncertainty.actuation_lag", "0,0.02");
  const GainVerdict robust = check_gains(p);
  ASSERT_TRUE(robust.robust.has_value());
  ASSERT_EQ(robust.robust->axes.size(), 2u);
  double decisive = 0.0;
  std::string axis;
  for (size_t i = 0; i < 2; ++i) {
    const double r = std::max(robust.axes[i].spectral_radius, robust.robust->axes[i].spectral_radius);
    if (r > decisive) {
      decisive = r;
      axis = robust.axes[i].axis;
    }
  }
  EXPECT_EQ(robust.deciding_axis, axis);
}

// The gains file with `key` set to the printed value of a tuned gain.
ParameterSet pasted(ParameterSet p, const std::string& key, double value) {
  std::ostringstream os;
  os.precision(kPastedDigits);
  os << value;
  p.set(key, os.str());
  return p;
}

// The tune of the lateral k_l of a gains file at its own timing.
TuningSpec lateral_tuning(const ParameterSet& file, int evaluations) {
  TuningSpec s;
  s.base = gain_file_model(file);
  s.dt_ilc = file.real("walking.dt_ilc");
  s.t_iters = {s.base.t_iter};
  s.axes = TunedAxes::kLateral;
  s.max_evaluations = evaluations;
  return s;
}

TEST(LearningAxes, OneTunedAxisPastedIntoTheFileReproducesTheTuneAndKeepsTheOtherAxis) {
  const ParameterSet file = small_gains_file();
  const TuningSpec s = lateral_tuning(file, 80);
  const TuningResult r = tune_gains(s);
  EXPECT_EQ(objective_axis(s), "lateral");
  // The optimum of the lateral axis alone: no gain of a scan, by the dense route, beats it (to
  // the rounding of the printed gain).
  for (double kl = 0.05; kl < 2.0; kl += 0.01) {
    IterationModel m = axis_model(s.base, "lateral");
    m.kl_lateral = m.kl_sagittal = kl;
    EXPECT_GE(dense_radius(m), r.worst_rho - 1e-6) << "k_l " << kl;
  }

  const GainVerdict v = check_gains(pasted(file, "learning.kl_lateral", r.kl));
  ASSERT_EQ(v.axes.size(), 2u);
  EXPECT_EQ(v.model.kl_lateral, r.kl);  // the result is the printed number
  EXPECT_EQ(v.model.kl_sagittal, 1.0);  // the other axis keeps the file's gain
  EXPECT_NEAR(v.axes[1].spectral_radius, r.worst_rho, 1e-12);
  ASSERT_EQ(r.axes.size(), 2u);
  EXPECT_NEAR(v.axes[0].spectral_radius, r.axes[0].spectral_radius, 1e-12);
  // What check compares with 1 - margin is the result's all-axes rho, by the dense route.
  EXPECT_NEAR(v.spectrum.spectral_radius, r.all_axes_rho, 1e-9);
  EXPECT_EQ(v.deciding_axis, r.deciding_axis);
}

TEST(LearningAxes, TunedOneAxisWithTheOtherMarginalOrTurningOrAnUntunedLongGain) {
  // The other axis marginal (k_f = 1, k_l = 0: rho = 1 exactly): the lateral search converges.
  ParameterSet file = small_gains_file();
  file.set("learning.kf_ds", "1");
  file.set("learning.kl_sagittal", "0");
  TuningSpec s = lateral_tuning(file, 40);
  TuningResult r = tune_gains(s);
  EXPECT_LT(r.worst_rho, 0.5);
  EXPECT_TRUE(r.converges);
  EXPECT_FALSE(r.marginal);
  EXPECT_EQ(r.deciding_axis, "sagittal");
  EXPECT_NEAR(r.all_axes_rho, 1.0, 1e-9);

  // A k_f in DS of more digits than printed stays as the file has it when it is not tuned.
  file = small_gains_file();
  file.set("learning.kf_ds", "0.1234564999");
  s.base = gain_file_model(file);
  r = tune_gains(s);
  EXPECT_EQ(r.kf_ds, 0.1234564999);

  // Turning couples the axes: the objective is the plane's, by the dense route at the result.
  file = small_gains_file();
  file.set("walking.turn_angle", "5");
  s.base = gain_file_model(file);
  EXPECT_EQ(objective_axis(s), "");
  r = tune_gains(s);
  EXPECT_TRUE(r.axes.empty());
  IterationModel plane = s.base;
  plane.kl_lateral = r.kl;
  EXPECT_NEAR(r.worst_rho, dense_radius(plane), 1e-9);
}

TEST(LearningAxes, TuningTheForgettingFactorKeepsEachAxisGain) {
  TuningSpec s;
  s.base = gain_file_model(small_gains_file());
  s.tune_kl = false;
  s.tune_kf_ds = true;
  const IterationModel m = tuning_model(s, s.base.t_iter, 0.9, 0.6);
  EXPECT_EQ(m.kl_sagittal, 1.0);
  EXPECT_EQ(m.kl_lateral, 0.3);
  EXPECT_EQ(m.kf_ds, 0.6);
  EXPECT_EQ(objective_axis(s), "");  // k_f in DS moves both axes
  s.axes = TunedAxes::kSagittal;
  EXPECT_THROW(validate(s, false), InputError);  // --axis needs a tuned k_l
}

}  // namespace
}  // namespace oilc
