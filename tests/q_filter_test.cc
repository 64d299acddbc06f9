// The learner's Q-filter (learning.q_filter, docs/lifted-model.md): its taps and frequency response,
// that it is invisible where it must be, the builder against the closed-loop simulator (iteration
// matrix by identification, fixed points), the mismatch builder against the nominal one, the
// noise analysis against a Monte Carlo of the simulator, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <string>

#include "analysis/fixed_point.h"
#include "analysis/identification.h"
#include "analysis/lifted_model.h"
#include "analysis/mismatch_model.h"
#include "analysis/noise.h"
#include "analysis/spectrum.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "model/learner.h"
#include "model/simulator.h"
#include "tests/allocation_counter.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::constant_spec;
using testing_support::matched_distance;

double max_abs(const Eigen::MatrixXd& A) { return A.cwiseAbs().maxCoeff(); }

TEST(QFilter, TapsAreTheNormalisedBinomialWindowWithResponseCosPow2w) {
  EXPECT_EQ(q_filter_weights(0), std::vector<double>{1.0});
  const std::vector<double> q2 = q_filter_weights(2);
  const std::vector<double> expected{1.0 / 16, 4.0 / 16, 6.0 / 16, 4.0 / 16, 1.0 / 16};
  ASSERT_EQ(q2.size(), expected.size());
  for (size_t i = 0; i < q2.size(); ++i) EXPECT_DOUBLE_EQ(q2[i], expected[i]);
  for (int w : {1, 3, 7, 20}) {
    const std::vector<double> q = q_filter_weights(w);
    ASSERT_EQ(q.size(), static_cast<size_t>(2 * w + 1));
    double sum = 0.0;
    for (double v : q) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-15) << w;
    for (int j = 0; j <= w; ++j) EXPECT_EQ(q[static_cast<size_t>(w + j)], q[static_cast<size_t>(w - j)]);
    // Q(theta) = sum_j q_j e^{-i j theta} = cos^{2w}(theta / 2): real (zero phase), in [0, 1].
    for (double theta : {0.0, 0.3, 1.0, 2.0, M_PI}) {
      std::complex<double> Q = 0.0;
      for (int j = -w; j <= w; ++j) Q += q[static_cast<size_t>(j + w)] * std::polar(1.0, -j * theta);
      EXPECT_NEAR(Q.real(), std::pow(std::cos(theta / 2), 2 * w), 1e-14) << w << " " << theta;
      EXPECT_NEAR(Q.imag(), 0.0, 1e-14);
    }
  }
  EXPECT_THROW(q_filter_weights(-1), InputError);
  EXPECT_THROW(q_filter_weights(100000), InputError);
}

SimulationConfig walking_config(double kf, int q_filter) {
  SimulationConfig c;  // the thesis walk, 240 waypoints, a lateral force
  c.walk.iterations = 6;
  c.gains = {kf, 0.5 * kf, 0.8, 0.5};
  c.q_filter = q_filter;
  c.disturbances.force = {0.0, 5.0};
  c.model_errors.mass_error = 0.1;
  c.dt_s = 2e-3;
  return c;
}

// k_f = 0 multiplies the filtered offsets by zero: the runs are the same to the bit, with the
// filter on or off. With k_f != 0 the filter changes the run (the check above can fail).
TEST(QFilter, WithoutForgettingTheFilterChangesNothingToTheBit) {
  const SimulationResult off = simulate(walking_config(0.0, 0));
  const SimulationResult on = simulate(walking_config(0.0, 5));
  ASSERT_EQ(off.iterations.size(), on.iterations.size());
  for (size_t i = 0; i < off.iterations.size(); ++i) {
    EXPECT_EQ(off.iterations[i].e_m, on.iterations[i].e_m) << i;
    EXPECT_EQ(off.iterations[i].e_c, on.iterations[i].e_c) << i;
  }
  const SimulationResult a = simulate(walking_config(1.0, 0));
  const SimulationResult b = simulate(walking_config(1.0, 5));
  EXPECT_NE(a.iterations.back().e_m, b.iterations.back().e_m);

  // The builder: with k_f = 0 the leading (n+1) block is the unfiltered matrix exactly.
  LiftedSpec s = constant_spec(12, 2.4, 0.0, 0.7);
  const Eigen::MatrixXd A0 = iteration_matrix(s);
  s.q_filter = 3;
  const Eigen::MatrixXd A3 = iteration_matrix(s);
  ASSERT_EQ(A3.rows(), 12 + 1 + 3);
  EXPECT_EQ(max_abs(A3.topLeftCorner(13, 13) - A0), 0.0);
  EXPECT_EQ(max_abs(A3.topRightCorner(13, 3)), 0.0);  // nothing reads the history
}

TEST(QFilter, TheLearnerAllocatesNothingPerSampleWithTheFilter) {
  WalkParameters walk;
  walk.iterations = 4;
  LearnerSettings settings;
  settings.waypoints = 240;
  settings.q_filter = 6;
  const StepPlan plan(walk);
  VrpOilcLearner learner(settings, plan.waypoint_samples(0.01, 240L * 6 + 10));
  const PlanSample d = plan.evaluate(1.0);
  ErrorSample err;
  err.measured = {0.001, 0.002};
  learner.update(0, d, err);
  const long before = allocation_count();
  for (long tick = 1; tick < 240L * 10 * 4; ++tick) learner.update(tick, d, err);
  EXPECT_EQ(allocation_count(), before);
}

// The lifted builder with the filter against the matrix identified from the closed-loop
// simulator, column by column (history columns included), as the unfiltered builder is tested
// (fixed_point_test): the difference is the sampled controller's O(dt_s) and halves with dt_s.
TEST(QFilter, TheBuildersMatrixIsTheSimulatorIdentifiedOne) {
  for (int q : {1, 3}) {
    for (double kf_ds : {0.9, 0.5}) {
      StandingExperiment e;
      e.n = 8;
      e.kf_ss = 0.9;
      e.kf_ds = kf_ds;
      e.kl = 0.7;
      e.q_filter = q;
      LiftedSpec s = constant_spec(8, 2.4, 0.9, 0.7);
      s.gains = standing_gains(e);
      s.q_filter = q;
      const Eigen::MatrixXd A = iteration_matrix(s);
      ASSERT_EQ(A.rows(), 8 + 1 + q);
      double previous = 0.0;
      for (double dt : {1e-3, 5e-4}) {
        e.dt_s = dt;
        const Eigen::MatrixXd I = identified_iteration_matrix(e);
        ASSERT_EQ(I.rows(), A.rows());
        const double err = (I - A).norm();
        EXPECT_LT(err, 3.0 * dt * A.norm()) << "q " << q << " kf_ds " << kf_ds << " dt " << dt;
        if (previous > 0.0) {
          EXPECT_NEAR(previous / err, 2.0, 0.2) << "q " << q;
        }
        previous = err;
        // The filter is visible: the unfiltered builder is far from the identified matrix.
        LiftedSpec plain = s;
        plain.q_filter = 0;
        EXPECT_GT((I.topLeftCorner(9, 9) - iteration_matrix(plain)).norm(), 20 * err) << q;
      }
    }
  }
}

TEST(QFilter, ThePlanarBuilderWithTurningIsTheSimulatorIdentifiedOne) {
  PlanarExperiment e;
  e.base.n = 6;
  e.base.t_iter = 1.2;
  e.base.kf_ss = e.base.kf_ds = 0.9;
  e.base.q_filter = 2;
  e.kl_sagittal = 1.0;
  e.kl_lateral = 0.5;
  e.turn_angle = 10.0 * M_PI / 180.0;
  PlanarLiftedSpec s;
  s.n = 6;
  s.T = 0.2;
  s.turn_angle = e.turn_angle;
  s.kf = {0.9};
  s.kl_sagittal = {1.0};
  s.kl_lateral = {0.5};
  s.q_filter = 2;
  const Eigen::MatrixXd A = planar_iteration_matrix(s);
  ASSERT_EQ(A.rows(), 2 * (6 + 1 + 2));
  e.base.dt_s = 1e-3;
  const double coarse = (identified_planar_iteration_matrix(e) - A).norm();
  e.base.dt_s = 5e-4;
  const double fine = (identified_planar_iteration_matrix(e) - A).norm();
  EXPECT_NEAR(coarse / fine, 2.0, 0.2);
  EXPECT_LT(fine, 0.01 * A.norm());
}

// Where the learning settles under a constant lateral force: the filtered lifted model (dense
// (I - A)^{-1} c), the sparse periodic system with the filter and the simulation agree, and the
// fixed point moved by the filter by much more than they disagree.
TEST(QFilter, TheFixedPointMovesAsTheLiftedModelPredicts) {
  IterationModel m = constant_gain_model(24, 2.4, 1.0, 0.8);
  m.kf_ds = 0.5;  // k_f < 1 in DS: a residual the filter acts on
  m.q_filter = 3;
  const FixedPointComparison with = compare_fixed_points(m, 10.0, 60.0);
  m.q_filter = 0;
  const FixedPointComparison without = compare_fixed_points(m, 10.0, 60.0, false);
  ASSERT_TRUE(with.simulated && with.simulated->converged) << with.simulation_note;
  ASSERT_TRUE(with.sparse);
  EXPECT_NEAR(with.sparse->measured, with.lifted.measured, 1e-12);
  EXPECT_NEAR(with.sparse->commanded, with.lifted.commanded, 1e-12);
  const double sim_err = std::abs(with.simulated->first_waypoint.measured - with.lifted.measured);
  const double moved = std::abs(with.lifted.measured - without.lifted.measured);
  std::printf("fixed point v_m - v_d at waypoint 0: q 0 %.6e m, q 3 %.6e m (simulated %.6e m)\n",
              without.lifted.measured, with.lifted.measured, with.simulated->first_waypoint.measured);
  EXPECT_LT(sim_err, 2e-6);
  EXPECT_GT(moved, 20 * sim_err);
  // Every waypoint of the simulated iteration against the lifted one.
  LiftedSpec s = lifted_spec([&] {
    IterationModel f = m;
    f.q_filter = 3;
    return f;
  }());
  const FixedPoint lp = lifted_fixed_point(s, with.d);
  for (int k = 0; k < m.n; ++k) {
    EXPECT_NEAR(with.simulated->per_waypoint[static_cast<size_t>(k)].measured, lp.per_waypoint[k].measured,
                2e-6)
        << k;
  }
}

// The mismatch propagator's filter against the nominal propagator's: a plant equal to the model
// adds only the CoM's mode e^{-T_iter / b} to the nominal spectrum.
TEST(QFilter, TheMismatchBuilderWithANominalPlantIsTheNominalBuilderPlusTheComMode) {
  for (int q : {1, 4}) {
    LiftedSpec s = constant_spec(12, 2.4, 0.9, 1.1);
    s.q_filter = q;
    std::vector<Complex> nominal = dense_eigenvalues(iteration_matrix(s));
    nominal.push_back(std::exp(-2.4 / s.b));
    const std::vector<Complex> mismatched = dense_eigenvalues(mismatch_iteration_matrix(s, PlantMismatch{}));
    EXPECT_LT(matched_distance(nominal, mismatched), 1e-9) << q;
  }
}

// A mismatched robot (sampled, so that the lifted model is the simulator's loop): its fixed
// point with the filter, lifted against simulated.
TEST(QFilter, TheMismatchedFixedPointWithTheFilterMatchesTheSimulation) {
  IterationModel m = constant_gain_model(12, 1.2, 1.0, 0.8);
  m.kf_ds = 0.6;
  m.q_filter = 2;
  m.plant.mass_error = 0.15;
  m.plant.actuation_lag = 0.02;
  m.plant.sample_time = 1e-3;
  const FixedPointComparison f = compare_fixed_points(m, 8.0, 60.0);
  ASSERT_TRUE(f.simulated && f.simulated->converged) << f.simulation_note;
  EXPECT_NEAR(f.simulated->first_waypoint.measured, f.lifted.measured, 1e-9);
  EXPECT_NEAR(f.simulated->first_waypoint.commanded, f.lifted.commanded, 1e-9);
}

// The noise analysis goes through the step maps: with the filter, its dense (Smith) and
// iterative routes agree, and a Monte Carlo of the simulator (200 seeds) lands in its 95 %
// interval.
TEST(QFilter, TheNoiseAnalysisPicksUpTheFilterAndMatchesAMonteCarlo) {
  constexpr int kSeeds = 200, kIterations = 14, n = 12;
  const double sigma = 2e-3;
  struct Case {
    double kf, kl, mass_error;
    int q;
  };
  for (const Case& c : {Case{1.0, 1.0, 0.0, 2}, Case{0.9, 0.6, 0.1, 3}}) {
    IterationModel m = constant_gain_model(n, 0.6, c.kf, c.kl);
    m.ds_share = 1.0 / 3.0;
    m.plant.sample_time = 0.005;
    m.plant.mass_error = c.mass_error;
    m.q_filter = c.q;
    NoiseOptions o;
    o.sigma = sigma;
    o.method = NoiseMethod::kDense;
    const NoiseStatistics dense = noise_statistics(m, o);
    o.method = NoiseMethod::kIterative;
    const NoiseStatistics iterative = noise_statistics(m, o);
    EXPECT_NEAR(dense.rms_offset, iterative.rms_offset, 1e-8 * dense.rms_offset);
    EXPECT_NEAR(dense.rms_measured_error, iterative.rms_measured_error, 1e-8 * dense.rms_measured_error);
    IterationModel plain = m;
    plain.q_filter = 0;
    const double unfiltered = noise_statistics(plain, o).rms_offset;
    EXPECT_GT(std::abs(dense.rms_offset - unfiltered), 0.01 * unfiltered);  // the filter is seen

    SimulationConfig cfg;
    cfg.walk.single_support = 0.2;
    cfg.walk.double_support = 0.1;
    cfg.walk.iterations = kIterations + 2;
    cfg.dt_ilc = 0.05;
    cfg.dt_s = 0.005;
    cfg.gains = {c.kf, c.kf, c.kl, c.kl};
    cfg.q_filter = c.q;
    cfg.model_errors.mass_error = c.mass_error;
    cfg.disturbances.error_noise = sigma;
    SimulationOptions so;
    so.record_waypoints = true;
    so.stop_after_iterations = kIterations;
    std::vector<std::vector<double>> u(kSeeds);
    for (int seed = 0; seed < kSeeds; ++seed) {
      cfg.seed = 5000u + static_cast<unsigned>(seed);
      const SimulationResult r = simulate(cfg, so);
      ASSERT_EQ(r.waypoints_per_iteration, n);
      for (const WaypointRow& w : r.waypoints) {
        if (w.index / n == kIterations - 1) u[static_cast<size_t>(seed)].push_back(w.learned.y());
      }
      ASSERT_EQ(u[static_cast<size_t>(seed)].size(), static_cast<size_t>(n));
    }
    std::vector<double> mean(n, 0.0);
    for (const auto& row : u) {
      for (int j = 0; j < n; ++j) mean[static_cast<size_t>(j)] += row[static_cast<size_t>(j)] / kSeeds;
    }
    std::vector<double> stat(kSeeds, 0.0);
    for (int s = 0; s < kSeeds; ++s) {
      for (int j = 0; j < n; ++j) {
        const double dev = u[static_cast<size_t>(s)][static_cast<size_t>(j)] - mean[static_cast<size_t>(j)];
        stat[static_cast<size_t>(s)] += dev * dev / n * kSeeds / (kSeeds - 1.0);
      }
    }
    double avg = 0.0, var = 0.0;
    for (double v : stat) avg += v / kSeeds;
    for (double v : stat) var += (v - avg) * (v - avg) / (kSeeds - 1.0);
    const double half = 1.96 * std::sqrt(var / kSeeds);
    const double p2 = dense.rms_offset * dense.rms_offset;
    std::printf(
        "MC q %d kf %.1f kl %.1f mass %.1f: predicted %.4e m^2 (unfiltered %.4e), Monte Carlo %.4e +- %.2e\n",
        c.q, c.kf, c.kl, c.mass_error, p2, unfiltered * unfiltered, avg, half);
    EXPECT_LT(half, 0.25 * p2);
    EXPECT_GT(p2, avg - half);
    EXPECT_LT(p2, avg + half);
  }
}

// The filter's physical figure is its smoothing time dt_ILC sqrt(w / 2) (the binomial window's
// standard deviation), not its width in waypoints: halving dt_ILC with w scaled by 4 keeps the
// worst plant's spectral radius, with w kept it does not.
TEST(QFilter, TheSmoothingTimeNotTheWidthInWaypointsIsInvariantUnderRefiningDtIlc) {
  auto rho = [](int n, int w) {
    IterationModel m = constant_gain_model(n, 2.4, 1.0, 0.5);
    m.kf_ds = 0.5;
    m.plant.mass_error = 0.3;
    m.plant.actuation_lag = 0.06;
    m.q_filter = w;
    return spectral_radius_of(m);
  };
  const double coarse = rho(120, 2), fine = rho(240, 8), kept = rho(240, 2);
  std::printf("worst-plant rho: n 120 w 2 %.6f, n 240 w 8 %.6f, n 240 w 2 %.6f\n", coarse, fine, kept);
  EXPECT_LT(std::abs(coarse - fine), 0.01 * (1.0 - coarse));
  EXPECT_GT(std::abs(kept - coarse), 10 * std::abs(coarse - fine));
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(QFilter, RefusesWhatItCannotDoByName) {
  IterationModel m = constant_gain_model(24, 2.4, 1.0, 1.0);
  m.q_filter = 2;
  // No polynomial route: auto goes dense, poly is refused naming the option.
  std::string reason;
  EXPECT_EQ(spectrum_route(m, SpectrumMethod::kAuto, &reason), SpectrumRoute::kDense);
  const std::string poly = message_of([&] { spectrum_route(m, SpectrumMethod::kPolynomial); });
  EXPECT_NE(poly.find("--q-filter"), std::string::npos) << poly;
  // The matrix-free route takes the filter (tests/arnoldi_test.cc checks it at length): here its
  // radius is the dense one.
  EXPECT_NEAR(spectral_radius_of(m, SpectrumMethod::kArnoldi),
              spectral_radius(dense_eigenvalues(build_iteration_matrix(m))), 1e-10);
  // The dense spectrum with the filter is that of the builder's matrix.
  const SpectrumReport r = analyse_spectrum(m);
  EXPECT_NEAR(r.spectral_radius, spectral_radius(dense_eigenvalues(build_iteration_matrix(m))), 1e-12);
  // A half-width that reaches past the list.
  m.q_filter = 24;
  EXPECT_NE(message_of([&] { validate(m); }).find("q-filter"), std::string::npos);
  SimulationConfig cfg;
  cfg.walk.iterations = 2;
  cfg.q_filter = 240;
  EXPECT_NE(message_of([&] { simulate(cfg); }).find("learning.q_filter"), std::string::npos);
  cfg.q_filter = 2;
  cfg.learner = LearnerKind::kPreviousIteration;
  EXPECT_NE(message_of([&] { simulate(cfg); }).find("learning.q_filter"), std::string::npos);
}

}  // namespace
}  // namespace oilc
