// The measured learning rate (analysis/learning_rate.h) against synthetic decays and against the
// spectral radius of the lifted model, for runs of the point mass.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/learning_rate.h"
#include "analysis/spectrum_routes.h"
#include "model/simulator.h"

namespace oilc {
namespace {

// delta_i = first rate^i v for a fixed unit shape v of 240 waypoints, plus a floor: independent
// random vectors of norm `floor` times a log-normal scatter.
std::vector<Eigen::VectorXd> decay(double first, double rate, int count, double floor = 0.0,
                                   std::mt19937_64* rng = nullptr) {
  Eigen::VectorXd v(240);
  for (int j = 0; j < 240; ++j) v[j] = std::sin(2 * M_PI * j / 240.0) + 0.3;
  v.normalize();
  std::normal_distribution<double> z;
  std::lognormal_distribution<double> scatter(0.0, 0.5);
  std::vector<Eigen::VectorXd> d;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd e = first * std::pow(rate, i) * v;
    if (floor > 0.0) {
      Eigen::VectorXd noise(240);
      for (int j = 0; j < 240; ++j) noise[j] = z(*rng);
      e += floor * scatter(*rng) * noise.normalized();
    }
    d.push_back(e);
  }
  return d;
}

TEST(LearningRate, AGeometricDecayGivesItsRate) {
  for (double r : {0.1, 0.35, 0.6, 0.9, 0.99, 1.02}) {
    const AxisRate a = axis_rate(decay(0.03, r, 11));
    ASSERT_TRUE(a.rate) << r;
    EXPECT_NEAR(*a.rate, r, 1e-12 * r);
    EXPECT_TRUE(a.settled);
    EXPECT_EQ(a.floor, 0.0);
  }
}

TEST(LearningRate, ANoiseFloorEndsTheWindowAndTheRateComesFromAbove) {
  std::mt19937_64 rng(3);
  for (double r : {0.3, 0.5, 0.7}) {
    for (int trial = 0; trial < 20; ++trial) {
      const double floor = 2e-5;  // 1/2000 of the first difference
      const std::vector<Eigen::VectorXd> d = decay(0.04, r, 14, floor, &rng);
      const AxisRate a = axis_rate(d);
      ASSERT_TRUE(a.rate) << r;
      // Above kAboveFloor floors the floor (scatter e^{2 sigma} = 2.7 at most, mostly) moves a
      // difference by (2.7 / 5)^2 / 2 = 15 % at worst, a ratio's share of which is 5 %.
      EXPECT_NEAR(*a.rate, r, 0.05 * r) << r << " trial " << trial;
      if (0.04 * std::pow(r, 13) < floor) {  // the run reaches its floor
        EXPECT_GT(a.floor, 0.0) << r << " trial " << trial;
        EXPECT_GT(a.norms[static_cast<size_t>(a.last)], kAboveFloor * a.floor);
      }
    }
  }
}

// A floor of one shape: an event at the same few waypoints every iteration, of random size and sign
// (a contact that comes a sample earlier or later). Consecutive differences of the floor are then
// parallel, and only their irregular sizes tell the floor from a decay.
TEST(LearningRate, AFloorOfOneShapeIsAFloor) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z;
  Eigen::VectorXd event = Eigen::VectorXd::Zero(240);
  event.segment(100, 3) << 1.0, -2.0, 1.0;
  event.normalize();
  int floors = 0, trials = 0;
  for (double r : {0.3, 0.5}) {
    for (int trial = 0; trial < 50; ++trial, ++trials) {
      std::vector<Eigen::VectorXd> d = decay(0.04, r, 12);
      for (auto& e : d) e += 2e-4 * z(rng) * event;  // 1/200 of the first difference
      const AxisRate a = axis_rate(d);
      ASSERT_TRUE(a.rate) << r << " trial " << trial;
      EXPECT_NEAR(*a.rate, r, 0.05 * r) << r << " trial " << trial << " floor " << a.floor;
      floors += a.floor > 0.0;
      EXPECT_GT(a.norms[static_cast<size_t>(a.last)], kAboveFloor * a.floor);
    }
  }
  // Every run reaches the floor; it is missed only where the draws of the tail happen to shrink
  // steadily, like a decay.
  EXPECT_GE(floors, 0.95 * trials);
}

TEST(LearningRate, ALearningAtItsFloorWithinAnIterationIsNotResolved) {
  // Deadbeat learning: the first difference, then nothing but the floor.
  std::mt19937_64 rng(5);
  const std::vector<Eigen::VectorXd> d = decay(0.03, 1e-4, 10, 2e-5, &rng);
  const AxisRate a = axis_rate(d);
  EXPECT_FALSE(a.rate);
  EXPECT_GT(a.floor, 0.0);
  EXPECT_NEAR(a.upper_bound, d[1].norm() / d[0].norm(), 1e-15);
}

// The point mass is the lifted model's plant (docs/model.md): its learned offsets must shrink at
// the rate of the iteration map's dominant eigenvalue.
TEST(LearningRate, OnThePointMassItIsTheSpectralRadiusOfTheLiftedModel) {
  for (double kl : {0.3, 0.5}) {
    SimulationConfig c;
    c.walk.iterations = 14;
    c.gains = {1.0, 1.0, kl, kl};
    c.disturbances.force = {0.0, 30.0};
    SimulationOptions o;
    o.record_waypoints = true;
    const MeasuredRate m = measure_learning_rate(simulate(c, o));
    IterationModel model = constant_gain_model(240, 2.4, 1.0, kl);
    const double rho = spectral_radius_of(model);
    ASSERT_TRUE(m.lateral.rate);
    // The ratios approach rho from below over a cluster of eigenvalues near it (docs/validation.md).
    EXPECT_NEAR(*m.lateral.rate, rho, 0.02 * rho) << "k_l = " << kl;
    EXPECT_LE(*m.lateral.rate, rho * (1.0 + 1e-3));
  }
}

// The closing step and the standing after the last iteration record waypoints too; they are not
// learning iterations, and their zero differences must not read as a floor.
TEST(LearningRate, StandingAfterTheWalkIsNoIteration) {
  SimulationConfig c;
  c.walk.iterations = 8;
  c.walk.stand_hold = 20.0;  // [s]: eight more iterations' worth of waypoints
  c.gains = {1.0, 1.0, 0.5, 0.5};
  c.disturbances.force = {0.0, 30.0};
  SimulationOptions o;
  o.record_waypoints = true;
  const MeasuredRate m = measure_learning_rate(simulate(c, o));
  EXPECT_EQ(m.iterations, 8);
  EXPECT_EQ(m.lateral.norms.size(), 7u);
  ASSERT_TRUE(m.lateral.rate);
  const double rho = spectral_radius_of(constant_gain_model(240, 2.4, 1.0, 0.5));
  EXPECT_NEAR(*m.lateral.rate, rho, 0.02 * rho);
}

}  // namespace
}  // namespace oilc
