// The matrix-free Arnoldi route against the dense route: the operator is the iteration matrix
// (column by column, to rounding), and its spectral radius is the dense one on per-phase gains,
// per-axis gains with turning, the printed terminal, both error signals, with mismatch; the
// marginal case k_l = 0 gets the dense route's verdict; non-convergence is an error.
#include <gtest/gtest.h>

#include <cstdio>

#include "analysis/arnoldi.h"
#include "analysis/spectrum.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"

namespace oilc {
namespace {

struct Case {
  const char* name;
  IterationModel m;
  /// An actuation lag clusters the moduli of the dominant eigenvalues (to about 1e-5): there
  /// the route may refuse (NumericalError), but never answer wrongly.
  bool clustered = false;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  auto add = [&](const char* name, auto edit) {
    IterationModel m = constant_gain_model(120, 1.2, 1.0, 1.0);
    m.kf_ds = 0.5;  // per-phase k_f: no polynomial route
    edit(m);
    out.push_back({name, m, m.plant.actuation_lag > 0.0});
  };
  add("varying kf, measured", [](IterationModel&) {});
  add("varying kf, commanded, kl 1.4", [](IterationModel& m) {
    m.mode = ErrorSignal::kCommanded;
    m.kl_lateral = m.kl_sagittal = 1.4;
  });
  add("printed terminal", [](IterationModel& m) { m.terminal = TerminalAnchor::kPrinted; });
  add("T_iter 0.9, n 90, kf 0.9 / 0.6, kl 0.7", [](IterationModel& m) {
    m.n = 90;
    m.t_iter = 0.9;
    m.kf_ss = 0.9;
    m.kf_ds = 0.6;
    m.kl_lateral = m.kl_sagittal = 0.7;
  });
  add("planar, turning 10 deg, kl_sa 1, kl_la 0.5", [](IterationModel& m) {
    m.kl_lateral = 0.5;
    m.turn_angle = 10.0 * M_PI / 180.0;
  });
  add("planar, constant kf, turning -25 deg, kl_sa 0.4, kl_la 1.2", [](IterationModel& m) {
    m.kf_ds = 1.0;
    m.kl_sagittal = 0.4;
    m.kl_lateral = 1.2;
    m.turn_angle = -25.0 * M_PI / 180.0;
  });
  add("mismatch: mass 0.1, lag 10 ms, continuous", [](IterationModel& m) {
    m.plant.mass_error = 0.1;
    m.plant.actuation_lag = 0.01;
  });
  add("mismatch: sampled 1 ms, delay 2, height 0.03, commanded", [](IterationModel& m) {
    m.mode = ErrorSignal::kCommanded;
    m.plant.sample_time = 0.001;
    m.plant.delay_samples = 2;
    m.plant.height_error = 0.03;
  });
  add("mismatch: dcm-model measurement 8 Hz", [](IterationModel& m) {
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = 8.0;
  });
  add("mismatch planar: turning 15 deg, lag 5 ms, force sensor", [](IterationModel& m) {
    m.kl_lateral = 0.5;
    m.turn_angle = 15.0 * M_PI / 180.0;
    m.plant.actuation_lag = 0.005;
    m.plant.measurement = MeasurementKind::kForceSensor;
  });
  return out;
}

TEST(Arnoldi, TheOperatorIsTheIterationMatrix) {
  for (const Case& c : cases()) {
    IterationModel m = c.m;
    m.n = std::min(m.n, 30);  // column by column: keep it small
    m.t_iter = 0.3;
    const Eigen::MatrixXd A = build_iteration_matrix(m);
    const IterationOperator op(m);
    ASSERT_EQ(op.rows(), A.rows()) << c.name;
    Eigen::MatrixXd B(A.rows(), A.cols());
    for (Eigen::Index j = 0; j < A.cols(); ++j) B.col(j) = op.apply(Eigen::VectorXd::Unit(A.cols(), j));
    EXPECT_LT((A - B).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, A.cwiseAbs().maxCoeff())) << c.name;
  }
}

TEST(Arnoldi, SpectralRadiusAgreesWithTheDenseRoute) {
  int answered = 0;
  for (const Case& c : cases()) {
    SpectrumOptions o;
    o.norms = false;
    o.method = SpectrumMethod::kDense;
    const SpectrumReport dense = analyse_spectrum(c.m, o);
    ArnoldiSpectrum a;
    try {
      a = arnoldi_spectrum(c.m);
    } catch (const NumericalError& e) {
      EXPECT_TRUE(c.clustered) << c.name << ": " << e.what();
      // auto never hands the refusal on: it takes the dense route
      o.method = SpectrumMethod::kAuto;
      EXPECT_EQ(spectral_radius_of(c.m), dense.spectral_radius) << c.name;
      EXPECT_THROW(spectral_radius_of(c.m, SpectrumMethod::kArnoldi), NumericalError) << c.name;
      continue;
    }
    ++answered;
    // |delta rho| within both routes' stated uncertainties, and at most 1e-10.
    const double diff = std::abs(a.spectral_radius - dense.spectral_radius);
    EXPECT_LE(diff, a.rho_uncertainty + dense.rho_uncertainty) << c.name;
    EXPECT_LE(diff, 1e-10) << c.name;
    EXPECT_GT(a.rho_uncertainty, 0.0) << c.name;
    EXPECT_LT(a.rho_uncertainty, 1e-9) << c.name;
    // Every Arnoldi eigenvalue is a dense one.
    for (const Complex& z : a.eigenvalues) {
      double nearest = 1e300;
      for (const Complex& d : dense.eigenvalues) nearest = std::min(nearest, std::abs(z - d));
      EXPECT_LT(nearest, 1e-8) << c.name << " " << z;
    }
    // and the route through analyse_spectrum says which it took
    o.method = SpectrumMethod::kArnoldi;
    const SpectrumReport r = analyse_spectrum(c.m, o);
    EXPECT_EQ(r.method.rfind("arnoldi", 0), 0u) << r.method;
    EXPECT_EQ(r.spectral_radius, a.spectral_radius);
    EXPECT_EQ(spectral_radius_of(c.m, SpectrumMethod::kArnoldi), a.spectral_radius);
  }
  EXPECT_GE(answered, 7);  // every case without a lag, and some with
}

TEST(Arnoldi, AutoTakesItForLargeDimensionsOnly) {
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.0);
  m.kf_ds = 0.5;
  SpectrumOptions o;
  o.norms = false;
  EXPECT_EQ(analyse_spectrum(m, o).method, "dense");  // 241 < kArnoldiMinDimension
  m.n = 1200;                                         // dt_ILC = 2 ms
  const SpectrumReport r = analyse_spectrum(m, o);
  EXPECT_EQ(r.method.rfind("arnoldi", 0), 0u) << r.method;
  EXPECT_NE(r.reason.find("matrix-free"), std::string::npos) << r.reason;
  // Constant gains keep the polynomial route at any size.
  m.kf_ds = 1.0;
  EXPECT_EQ(analyse_spectrum(m, o).method.rfind("poly", 0), 0u);
  // and at n = 1200 with constant gains the polynomial route is the independent check of the
  // operator at a size where dense would take seconds: the same k_f everywhere, through the
  // Arnoldi route
  const double poly = spectral_radius_of(m, SpectrumMethod::kPolynomial);
  const ArnoldiSpectrum a = arnoldi_spectrum(m);
  EXPECT_LE(std::abs(a.spectral_radius - poly), 1e-10);
}

// The Q-filter (docs/lifted-model.md): the operator carries the history u_{-w}..u_{-1} after the
// offsets, as every builder does, column by column the builders' matrix, for one axis, the plane
// with turning and a mismatched sampled plant.
TEST(Arnoldi, WithTheQFilterTheOperatorIsTheIterationMatrix) {
  for (const Case& c : cases()) {
    for (int w : {1, 3}) {
      IterationModel m = c.m;
      m.n = std::min(m.n, 30);
      m.t_iter = 0.3;
      m.q_filter = w;
      const Eigen::MatrixXd A = build_iteration_matrix(m);
      const IterationOperator op(m);
      ASSERT_EQ(op.rows(), A.rows()) << c.name;
      Eigen::MatrixXd B(A.rows(), A.cols());
      for (Eigen::Index j = 0; j < A.cols(); ++j) B.col(j) = op.apply(Eigen::VectorXd::Unit(A.cols(), j));
      EXPECT_LT((A - B).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, A.cwiseAbs().maxCoeff()))
          << c.name << " w " << w;
    }
  }
}

// The filter clusters the moduli (the multipliers k_f Q(theta) - k_l of the fast and the slow
// profiles reach the same modulus): as with a lag the route may refuse (NumericalError, and auto
// then takes the dense route), but it never answers wrongly.
TEST(Arnoldi, WithTheQFilterSpectralRadiusAgreesWithTheDenseRoute) {
  int answered = 0, tried = 0;
  for (const Case& c : cases()) {
    for (int w : {2, 8}) {
      IterationModel m = c.m;
      m.q_filter = w;
      ++tried;
      SpectrumOptions o;
      o.norms = false;
      o.method = SpectrumMethod::kDense;
      const SpectrumReport dense = analyse_spectrum(m, o);
      ArnoldiSpectrum a;
      try {
        a = arnoldi_spectrum(m);
      } catch (const NumericalError& e) {
        std::printf("%s, w %d: refused (%s)\n", c.name, w, e.what());
        o.method = SpectrumMethod::kAuto;
        EXPECT_EQ(spectral_radius_of(m), dense.spectral_radius) << c.name;
        continue;
      }
      ++answered;
      const double diff = std::abs(a.spectral_radius - dense.spectral_radius);
      std::printf("%s, w %d: rho %.12f, dense %.12f\n", c.name, w, a.spectral_radius, dense.spectral_radius);
      EXPECT_LE(diff, a.rho_uncertainty + dense.rho_uncertainty) << c.name << " w " << w;
      EXPECT_LE(diff, 1e-10) << c.name << " w " << w;
    }
  }
  std::printf("answered %d of %d\n", answered, tried);
  EXPECT_GE(answered, tried / 2);
}

// Large n with a filter takes the matrix-free route: at dt_ILC = 2 ms (n = 1200, dimension 1251 at
// w = 50) the dense route would need a 1251^2 eigensolve; the answer is the dense one at the
// thesis's dt_ILC with the same smoothing time (10 ms: w = 2 at n = 240), within the tolerance of
// the smoothing-time invariance test of tests/q_filter_test.cc.
TEST(Arnoldi, WithTheQFilterAutoTakesItForLargeDimensions) {
  IterationModel m = constant_gain_model(1200, 2.4, 1.0, 0.5);
  m.kf_ds = 0.5;
  m.plant.mass_error = 0.3;
  m.plant.actuation_lag = 0.06;
  m.q_filter = 50;
  SpectrumOptions o;
  o.norms = false;
  const SpectrumReport r = analyse_spectrum(m, o);
  EXPECT_EQ(r.method.rfind("arnoldi", 0), 0u) << r.method << " / " << r.reason;
  IterationModel coarse = m;
  coarse.n = 240;
  coarse.q_filter = 2;
  const double rho = spectral_radius_of(coarse);
  EXPECT_LT(std::abs(r.spectral_radius - rho), 0.01 * (1.0 - rho)) << r.spectral_radius << " " << rho;
}

TEST(Arnoldi, NoLearningIsMarginalAsOnTheDenseRoute) {
  // k_l = 0, k_f = 1 in SS and 0.5 in DS: u_{k+n} = k_f u_k, rho = 1 exactly.
  IterationModel m = constant_gain_model(120, 1.2, 1.0, 0.0);
  m.kf_ds = 0.5;
  SpectrumOptions o;
  o.norms = false;
  o.method = SpectrumMethod::kArnoldi;
  const SpectrumReport a = analyse_spectrum(m, o);
  o.method = SpectrumMethod::kDense;
  const SpectrumReport d = analyse_spectrum(m, o);
  EXPECT_TRUE(d.marginal);
  EXPECT_TRUE(a.marginal) << a.spectral_radius - 1.0 << " +- " << a.rho_uncertainty;
}

TEST(Arnoldi, NonConvergenceIsAnError) {
  IterationModel m = constant_gain_model(120, 1.2, 1.0, 1.0);
  m.kf_ds = 0.5;
  ArnoldiOptions o;
  o.max_restarts = 1;  // far too few
  o.subspace = 4;
  o.eigenvalues = 2;
  EXPECT_THROW(arnoldi_spectrum(m, o), NumericalError);
  EXPECT_THROW(arnoldi_spectrum(constant_gain_model(3, 1.2, 1.0, 1.0)), InputError);  // dimension 4
}

}  // namespace
}  // namespace oilc

namespace oilc {
namespace {

// Two starts that disagree are refused, not reconciled. n = 120, T_iter = 1.2 s, k_f 1 / 0.5,
// k_l 0.5, a 10 % mass error and a 10 ms lag: the dominant moduli cluster, and of the two runs
// from the route's fixed start vectors one converges to a Ritz value 6.3e-12 below the other
// (and below the dense rho) while its residual claims 4.6e-13: a single run would pass a wrong
// value off as accurate to its residual. The route must refuse (NumericalError naming the
// disagreement), and auto must then give the dense route's radius.
TEST(Arnoldi, TwoStartsThatDisagreeAreRefusedAndAutoTakesTheDenseRoute) {
  IterationModel m = constant_gain_model(120, 1.2, 1.0, 0.5);
  m.kf_ds = 0.5;
  m.plant.mass_error = 0.1;
  m.plant.actuation_lag = 0.01;
  SpectrumOptions o;
  o.norms = false;
  o.method = SpectrumMethod::kDense;
  const SpectrumReport dense = analyse_spectrum(m, o);
  try {
    const ArnoldiSpectrum a = arnoldi_spectrum(m);
    ADD_FAILURE() << "answered " << a.spectral_radius << " +- " << a.rho_uncertainty << " (dense "
                  << dense.spectral_radius << ")";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("disagree"), std::string::npos) << e.what();
  }
  EXPECT_EQ(spectral_radius_of(m), dense.spectral_radius);
  // Other subspaces on the same clustered case: each answer within 1e-10 of the dense route and
  // with the uncertainty of a converged Ritz pair, or a refusal.
  int answered = 0;
  for (const auto& [nev, ncv] : {std::pair{1, 16}, std::pair{3, 16}, std::pair{4, 30}, std::pair{6, 30}}) {
    ArnoldiOptions ao;
    ao.eigenvalues = nev;
    ao.subspace = ncv;
    try {
      const ArnoldiSpectrum a = arnoldi_spectrum(m, ao);
      ++answered;
      EXPECT_LE(std::abs(a.spectral_radius - dense.spectral_radius), 1e-10) << nev << " / " << ncv;
      EXPECT_LT(a.rho_uncertainty, 1e-9) << nev << " / " << ncv;
    } catch (const NumericalError&) {
    }
  }
  std::printf("answered %d of 4 subspaces\n", answered);
}

}  // namespace
}  // namespace oilc
