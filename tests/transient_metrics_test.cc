// Physical transient metrics (analysis/transient_metrics.h): invariant under dt_ILC refinement
// (||A||_2 is not), the offset amplification against powers of the nominal builder's matrix,
// and the first-order shift of rho from |k_f - k_l| against the polynomial route.
#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "analysis/lifted_model.h"
#include "analysis/spectrum_routes.h"
#include "analysis/transient_metrics.h"
#include "model/errors.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

struct Gains {
  double kf, kf_ds, kl;
  ErrorSignal mode;
};
const Gains kCases[] = {{0.8, 0.8, 1.0, ErrorSignal::kMeasured},
                        {1.0, 1.0, 0.5, ErrorSignal::kMeasured},
                        {1.0, 0.5, 1.0, ErrorSignal::kMeasured},
                        {1.0, 1.0, 1.4, ErrorSignal::kCommanded},
                        {0.9, 0.9, 0.3, ErrorSignal::kCommanded}};

IterationModel model(int n, const Gains& g) {
  IterationModel m = constant_gain_model(n, 2.4, g.kf, g.kl);
  m.kf_ds = g.kf_ds;
  m.mode = g.mode;
  return m;
}

TEST(TransientMetrics, InvariantUnderDtIlcRefinement) {
  OILC_RELEASE_ONLY("the metrics at two dt_ILC for every case");
  for (const Gains& g : kCases) {
    for (bool learned : {false, true}) {
      if (learned && g.mode == ErrorSignal::kCommanded) continue;  // test time: the measured cases suffice
      TransientMetricOptions o;
      o.start_on_learned_reference = learned;
      const TransientMetrics a = transient_metrics(model(240, g), o);  // dt_ILC = 0.01 s
      const TransientMetrics b = transient_metrics(model(480, g), o);  // dt_ILC = 0.005 s
      EXPECT_LT(rel(b.offset_amplification, a.offset_amplification), 0.01) << g.kf << " " << g.kl;
      EXPECT_LT(rel(b.dcm_response, a.dcm_response), 0.01) << g.kf << " " << g.kl;
      ASSERT_TRUE(a.iterations_to_10x.has_value());
      ASSERT_TRUE(b.iterations_to_10x.has_value());
      EXPECT_EQ(*a.iterations_to_10x, *b.iterations_to_10x) << g.kf << " " << g.kl;
    }
  }
}

// Closed forms for constant gains. A profile that appears with the DCM on the original
// reference: u^1 = q u^0 - k_l zeta (x - r) with x = 0 and |r| <= max |u^0| (the weights of the
// learned DCM sum to about 1), so the amplification is |q| + k_l zeta. With the DCM on the
// learned reference the coupling starts at zero and the profile shrinks by |q| per iteration.
TEST(TransientMetrics, ClosedFormsForConstantGains) {
  for (const Gains& g : kCases) {
    if (g.kf != g.kf_ds) continue;
    const double q = std::abs(g.kf - g.kl), zeta = 1.0 + 4.0 * 0.3112;
    const TransientMetrics sudden = transient_metrics(model(240, g));
    EXPECT_NEAR(sudden.offset_amplification, q + g.kl * zeta, 5e-3 * (q + g.kl * zeta))
        << g.kf << " " << g.kl;
    EXPECT_EQ(sudden.offset_peak_iteration, 1);
    TransientMetricOptions o;
    o.start_on_learned_reference = true;
    const TransientMetrics learned = transient_metrics(model(240, g), o);
    EXPECT_NEAR(learned.offset_amplification, q, 5e-3 * q) << g.kf << " " << g.kl;
    // The DCM starts at the learned DCM of the profile, at most max |u^0|, and never exceeds it.
    EXPECT_NEAR(learned.dcm_response, 1.0, 1e-3);
    // 10x by |q|^i: the first i with |q|^i <= 0.1, give or take the coupling.
    const int by_q = static_cast<int>(std::ceil(std::log(0.1) / std::log(q) - 1e-9));
    ASSERT_TRUE(learned.iterations_to_10x.has_value());
    EXPECT_LE(std::abs(*learned.iterations_to_10x - by_q), 1) << g.kf << " " << g.kl;
  }
}

// ||A||_2 of the mixed state is not a physical figure: it grows when dt_ILC is refined.
TEST(TransientMetrics, SpectralNormIsNotInvariant) {
  const Gains g{1.0, 1.0, 1.0, ErrorSignal::kMeasured};
  auto norm2 = [&](int n) {
    const Eigen::MatrixXd A = iteration_matrix(lifted_spec(model(n, g)));
    return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
  };
  EXPECT_GT(norm2(240) / norm2(120), 1.2);
  const TransientMetrics a = transient_metrics(model(120, g)), b = transient_metrics(model(240, g));
  EXPECT_LT(rel(b.offset_amplification, a.offset_amplification), 0.02);
}

// Second route: the max-norm of the offset block of powers of the nominal builder's A (state
// (x, u), x = 0 at the start: the plant on its reference), which has no CoM states.
TEST(TransientMetrics, OffsetAmplificationIsTheInfinityNormOfPowers) {
  for (const Gains& g : kCases) {
    const IterationModel m = model(60, g);
    const TransientMetrics t = transient_metrics(m);
    const Eigen::MatrixXd A = iteration_matrix(lifted_spec(m));
    Eigen::MatrixXd Ai = A;
    double peak = 0.0;
    int first_below = -1;
    const double q = g.kf - g.kl;
    for (int i = 1; i <= t.iterations_examined; ++i) {
      // |q^i| on the diagonal apart from the coupling (the SS/DS case has two q).
      Eigen::MatrixXd Auu = Ai.bottomRightCorner(60, 60);
      const std::vector<bool> ss = single_support_pattern(60, 2.4, 0.25);
      Eigen::VectorXd qi(60);
      for (int j = 0; j < 60; ++j) qi(j) = std::pow(ss[j] ? q : g.kf_ds - g.kl, i);
      Auu.diagonal() -= qi;
      const double a = (qi.cwiseAbs() + Auu.cwiseAbs().rowwise().sum()).maxCoeff();
      peak = std::max(peak, a);
      if (a > 0.1)
        first_below = -1;
      else if (first_below < 0)
        first_below = i;
      Ai = A * Ai;
    }
    EXPECT_NEAR(t.offset_amplification, peak, 1e-9 * peak);
    ASSERT_TRUE(t.iterations_to_10x.has_value());
    EXPECT_EQ(*t.iterations_to_10x, first_below);
    // One iteration moves each offset by k_f - k_l at least (the diagonal of A_uu, up to the
    // small coupling): the amplification is not below it.
    EXPECT_GT(t.offset_amplification, 0.99 * std::abs(g.kf - g.kl));
  }
}

// rho - |k_f - k_l| is first order in e^{-T_iter/b}: the first-order estimate misses rho by
// O(e^{-2 T_iter/b}), and its dt_ILC-free limit agrees with it.
TEST(TransientMetrics, RhoShiftIsGovernedByExpMinusTIterOverB) {
  for (auto [kf, kl] : {std::pair{0.8, 1.0}, std::pair{1.0, 0.5}, std::pair{1.0, 1.5}, std::pair{1.0, 0.2}}) {
    for (double t_iter : {1.2, 2.4, 3.6}) {
      const int n = 240;
      const double q = std::abs(kf - kl);
      const double rho = spectral_radius_of(constant_gain_model(n, t_iter, kf, kl), SpectrumMethod::kDense);
      const double pred = first_order_spectral_radius(n, t_iter, 0.3112, 4.0, kf, kl);
      const double delta = rho_shift_parameter(t_iter, 0.3112, 4.0, kf, kl);
      EXPECT_LT(std::abs(rho / q - 1.0), 2.0 * delta) << kf << " " << kl << " " << t_iter;
      EXPECT_LT(std::abs(rho - pred), 5.0 * delta * delta * q) << kf << " " << kl << " " << t_iter;
      const double cont = continuum_spectral_radius(t_iter, 0.3112, 4.0, kf, kl);
      EXPECT_LT(std::abs(cont - pred), 0.05 * std::abs(pred - q) + 1e-15) << kf << " " << kl << " " << t_iter;
    }
  }
}

// With the Q-filter the physical figure of the filter is its smoothing time dt_ILC sqrt(w/2):
// halving dt_ILC with w scaled by 4 keeps the metrics, within the 1 % of the unfiltered
// invariance test above (and the same iterations to 10x).
TEST(TransientMetrics, WithTheQFilterInvariantUnderDtIlcRefinementAtFixedSmoothingTime) {
  OILC_RELEASE_ONLY("the metrics at two dt_ILC for every case");
  struct Case {
    Gains g;
    int w240;  // half-width at n = 240; 4 w240 at n = 480
  };
  const Case cases[] = {{{1.0, 0.5, 0.5, ErrorSignal::kMeasured}, 8},  // 20 ms
                        {{1.0, 0.5, 0.5, ErrorSignal::kMeasured}, 2},  // 10 ms
                        {{1.0, 1.0, 0.5, ErrorSignal::kCommanded}, 8},
                        {{0.9, 0.9, 0.3, ErrorSignal::kCommanded}, 8}};
  for (const Case& c : cases) {
    IterationModel coarse = model(240, c.g), fine = model(480, c.g);
    coarse.q_filter = c.w240;
    fine.q_filter = 4 * c.w240;
    const TransientMetrics a = transient_metrics(coarse), b = transient_metrics(fine);
    std::printf("w %d/%d kf %.1f/%.1f kl %.1f: amplification %.5f / %.5f, dcm %.5f / %.5f, 10x %d / %d\n",
                c.w240, 4 * c.w240, c.g.kf, c.g.kf_ds, c.g.kl, a.offset_amplification, b.offset_amplification,
                a.dcm_response, b.dcm_response, a.iterations_to_10x.value_or(-1),
                b.iterations_to_10x.value_or(-1));
    EXPECT_LT(rel(b.offset_amplification, a.offset_amplification), 0.01) << c.w240;
    EXPECT_LT(rel(b.dcm_response, a.dcm_response), 0.01) << c.w240;
    ASSERT_TRUE(a.iterations_to_10x.has_value());
    ASSERT_TRUE(b.iterations_to_10x.has_value());
    EXPECT_EQ(*a.iterations_to_10x, *b.iterations_to_10x) << c.w240;
    // Keeping w in waypoints instead changes the filter's smoothing time, and the figures with it.
    IterationModel kept = fine;
    kept.q_filter = c.w240;
    const TransientMetrics k = transient_metrics(kept);
    EXPECT_GT(std::abs(k.offset_amplification - a.offset_amplification),
              3 * std::abs(b.offset_amplification - a.offset_amplification))
        << c.w240;
  }
}

// Second route for the filtered amplification: powers of the nominal builder's iteration matrix
// (state (x, u_0..u_{n-1}, u_{-w}..u_{-1}), no CoM states), started from the offsets with x = 0 and
// the history zero, the identity part (-k_l)^i taken off the diagonal.
TEST(TransientMetrics, WithTheQFilterTheAmplificationIsTheNormOfPowersOfTheBuildersMatrix) {
  for (const Gains& g : kCases) {
    for (int w : {1, 4}) {
      IterationModel m = model(60, g);
      m.q_filter = w;
      const TransientMetrics t = transient_metrics(m);
      const Eigen::MatrixXd A = iteration_matrix(lifted_spec(m));
      ASSERT_EQ(A.rows(), 1 + 60 + w);
      Eigen::MatrixXd Ai = A;
      double peak = 0.0;
      int first_below = -1;
      for (int i = 1; i <= t.iterations_examined; ++i) {
        Eigen::MatrixXd Auu = Ai.block(1, 1, 60, 60);
        const double d = std::pow(-g.kl, i);
        Auu.diagonal().array() -= d;
        const double a = (std::abs(d) + Auu.cwiseAbs().rowwise().sum().array()).maxCoeff();
        peak = std::max(peak, a);
        if (a > 0.1)
          first_below = -1;
        else if (first_below < 0)
          first_below = i;
        Ai = A * Ai;
      }
      EXPECT_NEAR(t.offset_amplification, peak, 1e-9 * peak) << w;
      if (first_below > 0) {
        ASSERT_TRUE(t.iterations_to_10x.has_value());
        EXPECT_EQ(*t.iterations_to_10x, first_below) << w;
      } else {
        EXPECT_FALSE(t.iterations_to_10x.has_value()) << w;
      }
      // The identity part and the coupling bound what the worst sign profile realises: the
      // discrete max-norm gain of the same power is never above the figure.
      EXPECT_GE(t.offset_amplification + 1e-12, A.block(1, 1, 60, 60).cwiseAbs().rowwise().sum().maxCoeff());
    }
  }
}

// Without forgetting (k_f = 0) the filter has nothing to filter: the metrics are the unfiltered
// ones. With k_f = k_l = 1 the unfiltered recursion (k_f - k_l = 0) reduces any profile 10-fold;
// filtered, a sharp profile keeps the error's direct term -k_l = -1 and never is.
TEST(TransientMetrics, WithTheQFilterNothingChangesWithoutForgettingAndSharpProfilesStayAtKl) {
  IterationModel m = constant_gain_model(120, 2.4, 0.0, 0.6);
  const TransientMetrics plain = transient_metrics(m);
  m.q_filter = 4;
  const TransientMetrics filtered = transient_metrics(m);
  EXPECT_NEAR(filtered.offset_amplification, plain.offset_amplification, 1e-12);
  EXPECT_NEAR(filtered.dcm_response, plain.dcm_response, 1e-12);
  EXPECT_EQ(filtered.iterations_to_10x, plain.iterations_to_10x);
  IterationModel one = constant_gain_model(120, 2.4, 1.0, 1.0);
  ASSERT_TRUE(transient_metrics(one).iterations_to_10x.has_value());
  one.q_filter = 4;
  TransientMetricOptions o;
  o.max_iterations = 40;
  const TransientMetrics f = transient_metrics(one, o);
  EXPECT_FALSE(f.iterations_to_10x.has_value());
  EXPECT_GE(f.offset_amplification, 1.0);
}

TEST(TransientMetrics, RefusesTurning) {
  IterationModel m = model(24, kCases[0]);
  m.turn_angle = 0.1;
  EXPECT_THROW(transient_metrics(m), InputError);
}

}  // namespace
}  // namespace oilc
