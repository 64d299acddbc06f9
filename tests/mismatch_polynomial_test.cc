// The fast route of the mismatch model: the split polynomial lambda^n P - Q against the
// determinant of the numeric step map (the structure), its roots against the step map's dense
// eigenvalues, and its spectral radius against the dense route on a benchmark set.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <random>

#include "analysis/mismatch_polynomial.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::matched_distance;

struct Plant {
  double mass, height, lag;
  int delay;
  MeasurementKind kind;
  double dt;
  ErrorSignal mode;
};

const Plant kPlants[] = {
    {0.0, 0.0, 0.02, 0, MeasurementKind::kIdeal, 0.0, ErrorSignal::kMeasured},
    {0.15, -0.05, 0.0, 0, MeasurementKind::kIdeal, 0.0, ErrorSignal::kMeasured},
    {-0.1, 0.03, 0.01, 0, MeasurementKind::kForceSensor, 0.0, ErrorSignal::kCommanded},
    {0.0, 0.0, 0.0, 0, MeasurementKind::kDcmModel, 0.0, ErrorSignal::kMeasured},
    {0.1, 0.02, 0.02, 2, MeasurementKind::kIdeal, 0.001, ErrorSignal::kMeasured},
    {0.0, 0.0, 0.015, 1, MeasurementKind::kDcmModel, 0.001, ErrorSignal::kMeasured},
    {0.05, 0.0, 0.0, 5, MeasurementKind::kForceSensor, 0.0005, ErrorSignal::kCommanded},
};

PlantMismatch mismatch(const Plant& c) {
  PlantMismatch p;
  p.mass_error = c.mass;
  p.height_error = c.height;
  p.actuation_lag = c.lag;
  p.delay_samples = c.delay;
  p.measurement = c.kind;
  p.sample_time = c.dt;
  return p;
}

LiftedSpec spec(int n, double t_iter, double kf, double kl, ErrorSignal mode) {
  LiftedSpec s;
  s.n = n;
  s.T = t_iter / n;
  s.mode = mode;
  s.gains = {{kf, kl}};
  return s;
}

// The plant's polynomials against determinants by LU (another route than the Hessenberg reduction
// and La Budde's recurrence): D(lambda) = det(lambda I - Phi), D - N_i = det(lambda I - Phi -
// Gamma_i C), at points on and off the unit circle, for every plant of the table (continuous and
// sampled, delays whose shift registers give zero subdiagonals), and for a matrix with a zero in
// the middle of its subdiagonal and repeated eigenvalues.
TEST(MismatchPolynomial, ThePlantPolynomialsAreTheDeterminantsOfThePlantBlock) {
  auto value = [](const std::vector<long double>& c, std::complex<double> z) {
    std::complex<double> v(0.0);
    for (size_t k = c.size(); k-- > 0;) v = v * z + static_cast<double>(c[k]);
    return v;
  };
  auto det = [](const Eigen::MatrixXd& X, std::complex<double> z) {
    const Eigen::MatrixXcd M =
        z * Eigen::MatrixXcd::Identity(X.rows(), X.cols()) - X.cast<std::complex<double>>();
    return M.partialPivLu().determinant();
  };
  const std::complex<double> points[] = {{1.0, 0.0}, {0.3, 0.9}, {-0.7, 0.2}, {1.3, -0.4}, {0.05, 0.02}};
  const WaypointInterval w = waypoint_interval(0.01, 0.3112, 4.0);
  int checked = 0;
  for (const Plant& c : kPlants) {
    const PlantBlock b = plant_block(mismatch(c), w, c.mode);
    const PlantPolynomials pp = plant_polynomials(b);
    ASSERT_EQ(pp.D.size(), static_cast<size_t>(b.size()) + 1);
    EXPECT_EQ(pp.D.back(), 1.0L);
    for (std::complex<double> z : points) {
      const std::complex<double> d = det(b.Phi, z);
      EXPECT_LE(std::abs(value(pp.D, z) - d), 1e-11 * std::max(1.0, std::abs(d))) << z;
      for (int i = 0; i < 3; ++i) {
        const std::complex<double> di = det(b.Phi + b.Gamma.col(i) * b.C, z);
        EXPECT_LE(std::abs(value(pp.D, z) - value(pp.N[i], z) - di), 1e-11 * std::max(1.0, std::abs(di)))
            << z << " column " << i;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 5 * static_cast<int>(std::size(kPlants)));
  // A block with a zero subdiagonal entry and the double eigenvalue 0.5: D = (l - 0.5)^2 (l^2 + 1)
  // (l + 0.2), known in closed form.
  PlantBlock b = plant_block(mismatch(kPlants[0]), w, ErrorSignal::kMeasured);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(5, 5);
  Phi << 0.5, 1.0, 0.3, 0.0, 0.7, 0.0, 0.5, 2.0, 0.0, 0.1, 0.0, 0.0, 0.0, -1.0, 0.4, 0.0, 0.0, 1.0, 0.0, 0.2,
      0.0, 0.0, 0.0, 0.0, -0.2;
  b.Phi = Phi;
  b.Gamma = Eigen::MatrixXd::Ones(5, 3);
  b.C = Eigen::RowVectorXd::Unit(5, 1);
  const PlantPolynomials pp = plant_polynomials(b);
  for (std::complex<double> z : points) {
    const std::complex<double> expected = (z - 0.5) * (z - 0.5) * (z * z + 1.0) * (z + 0.2);
    EXPECT_LE(std::abs(value(pp.D, z) - expected), 1e-13 * std::max(1.0, std::abs(expected))) << z;
  }
}

TEST(MismatchPolynomial, EqualsTheDeterminantOfTheNumericStepMap) {
  for (const Plant& c : kPlants) {
    for (int n : {1, 3, 12}) {
      const LiftedSpec s = spec(n, 1.2, 0.9, 1.1, c.mode);
      const PlantMismatch p = mismatch(c);
      const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
      const SplitPolynomial poly = mismatch_polynomial(plant_block(p, w, s.mode), w, n, 0.9, 1.1);
      const Eigen::MatrixXd M = mismatch_step_map(s, p);
      EXPECT_EQ(poly.degree(), M.rows() + 1);  // one more root: 1/gamma from the factor
      for (Complex l : {Complex(0.7, 0.3), Complex(-0.4, 0.9), Complex(1.05, -0.2), Complex(0.2, 0.0)}) {
        const Eigen::MatrixXcd L = l * Eigen::MatrixXcd::Identity(M.rows(), M.cols()) - M.cast<Complex>();
        const Complex det = L.determinant();
        EXPECT_LT(std::abs(mismatch_characteristic_value(poly, w, l) - det), 1e-10 * std::abs(det))
            << "n " << n << " lag " << c.lag << " delay " << c.delay << " at " << l;
      }
    }
  }
}

TEST(MismatchPolynomial, ItsRootsAreTheEigenvaluesOfTheStepMap) {
  for (const Plant& c : kPlants) {
    for (int n : {2, 24}) {
      const LiftedSpec s = spec(n, 2.4, 1.0, 0.8, c.mode);
      const PlantMismatch p = mismatch(c);
      const WaypointInterval w = waypoint_interval(s.T, s.b, s.kxi);
      const std::vector<Complex> roots =
          mismatch_polynomial_roots(mismatch_polynomial(plant_block(p, w, s.mode), w, n, 1.0, 0.8));
      const std::vector<Complex> dense = dense_eigenvalues(mismatch_step_map(s, p));
      ASSERT_EQ(roots.size(), dense.size());
      // Repeated zero eigenvalues (states the plant overwrites) are defective in the dense
      // solver: compare with a tolerance that allows their eps^(1/k) scatter.
      EXPECT_LT(matched_distance(roots, dense), 1e-5) << "n " << n << " delay " << c.delay;
    }
  }
}

TEST(MismatchPolynomial, TheFastRouteAgreesWithTheDenseRouteOnABenchmarkSet) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> kf(0.3, 1.0), kl(0.05, 2.0), u(0.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 40; ++i) {
    const Plant& c = kPlants[static_cast<size_t>(i) % (sizeof(kPlants) / sizeof(kPlants[0]))];
    IterationModel m = constant_gain_model(240, 2.4, kf(rng), kl(rng));
    m.mode = c.mode;
    m.plant = mismatch(c);
    m.plant.mass_error = c.mass * (0.5 + u(rng));
    m.plant.actuation_lag = c.lag * (0.5 + u(rng));
    const double fast = spectral_radius_of(m, SpectrumMethod::kPolynomial);
    const double dense = spectral_radius_of(m, SpectrumMethod::kDense);
    EXPECT_LT(std::abs(fast - dense), 1e-10) << i;
    ++compared;
  }
  EXPECT_EQ(compared, 40);
}

TEST(MismatchPolynomial, AutoRoutesConstantGainsToThePolynomialAndPerPhaseGainsToDense) {
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.0);
  m.plant.actuation_lag = 0.02;
  EXPECT_EQ(analyse_spectrum(m, {SpectrumMethod::kAuto, false}).method, "poly (mismatch, aberth)");
  m.kf_ds = 0.5;
  EXPECT_NE(analyse_spectrum(m, {SpectrumMethod::kAuto, false}).method.find("dense"), std::string::npos);
  EXPECT_THROW(spectral_radius_of(m, SpectrumMethod::kPolynomial), InputError);
}

}  // namespace
}  // namespace oilc
