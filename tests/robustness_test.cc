// The robust worst case against brute force: a fine grid over the same box must not find a
// larger spectral radius than the search (beyond what the fine grid's own spacing allows) and
// must give the same verdict; the margin scale must separate stable from unstable scaled boxes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/gain_check.h"
#include "analysis/gain_tuning.h"
#include "analysis/robustness.h"
#include "analysis/spectrum.h"
#include "analysis/spectrum_routes.h"
#include "model/errors.h"
#include "sweeps/region.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

IterationModel small_model(double kf, double kl) {
  IterationModel m = constant_gain_model(24, 1.2, kf, kl);
  return m;
}

double rho_at(IterationModel m, const PlantMismatch& p) {
  m.plant = p;
  return spectral_radius_of(m);
}

// Maximum of rho over a grid of `points` per continuous range of positive width (the delay at
// its lower end).
double brute_force(const IterationModel& m, const UncertaintyBox& box, int points) {
  auto count = [points](std::pair<double, double> r) { return r.first == r.second ? 1 : points; };
  auto at = [](std::pair<double, double> r, int q, int size) {
    return size == 1 ? r.first : r.first + (r.second - r.first) * q / (size - 1);
  };
  const int ni = count(box.mass_error), nj = count(box.height_error), nk = count(box.actuation_lag);
  double worst = 0.0;
  for (int i = 0; i < ni; ++i) {
    for (int j = 0; j < nj; ++j) {
      for (int k = 0; k < nk; ++k) {
        PlantMismatch p = m.plant;
        p.mass_error = at(box.mass_error, i, ni);
        p.height_error = at(box.height_error, j, nj);
        p.actuation_lag = at(box.actuation_lag, k, nk);
        p.delay_samples = box.delay_samples.first;
        worst = std::max(worst, rho_at(m, p));
      }
    }
  }
  return worst;
}

bool inside(const UncertaintyBox& b, const PlantMismatch& p) {
  return p.mass_error >= b.mass_error.first && p.mass_error <= b.mass_error.second &&
         p.height_error >= b.height_error.first && p.height_error <= b.height_error.second &&
         p.actuation_lag >= b.actuation_lag.first && p.actuation_lag <= b.actuation_lag.second &&
         p.delay_samples >= b.delay_samples.first && p.delay_samples <= b.delay_samples.second;
}

TEST(Robustness, TheWorstCaseIsAttainedInTheBoxAndNoFineGridPointExceedsIt) {
  UncertaintyBox box;
  box.mass_error = {-0.2, 0.3};
  box.height_error = {-0.1, 0.1};
  box.actuation_lag = {0.0, 0.04};
  for (auto [kf, kl] : {std::pair{1.0, 1.0}, std::pair{0.9, 0.5}, std::pair{1.0, 1.6}}) {
    const IterationModel m = small_model(kf, kl);
    const WorstCase w = worst_case(m, box, RobustOptions{});
    EXPECT_TRUE(inside(box, w.point));
    EXPECT_NEAR(rho_at(m, w.point), w.spectral_radius, 1e-12);  // the reported point attains it
    const double fine = brute_force(m, box, 11);
    // The search (5 per range + BOBYQA) may not miss what an 11-point grid finds.
    EXPECT_GE(w.spectral_radius, fine - 1e-9) << "kf " << kf << " kl " << kl;
  }
}

// The maximum over the lag is inside the box, between its grid points: with the dcm-model
// measurement (5 Hz filters) rho rises and falls with the lag (n = 24, T_iter = 1.2 s, k_f = 1,
// k_l = 0.3: a peak near 63 ms). The grid of the search alone misses it by 2e-4; the refinement
// must find it, as a scan of the lag (81 points, then golden-section search on the best bracket)
// at both ends of the mass range does.
TEST(Robustness, TheRefinementFindsAMaximumBetweenTheGridPoints) {
  IterationModel m = small_model(1.0, 0.3);
  m.plant.measurement = MeasurementKind::kDcmModel;
  UncertaintyBox box;
  box.actuation_lag = {0.03, 0.07};
  box.mass_error = {-0.05, 0.05};
  double scanned = 0.0;
  for (double mass : {-0.05, 0.05}) {
    auto at = [&](double lag) {
      PlantMismatch p = m.plant;
      p.mass_error = mass;
      p.actuation_lag = lag;
      return rho_at(m, p);
    };
    int best = 0;
    double best_rho = 0.0;
    for (int i = 0; i <= 80; ++i) {
      const double r = at(0.03 + 0.04 * i / 80);
      if (r > best_rho) {
        best_rho = r;
        best = i;
      }
    }
    double a = 0.03 + 0.04 * std::max(best - 1, 0) / 80, b = 0.03 + 0.04 * std::min(best + 1, 80) / 80;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = at(x1), f2 = at(x2);
    for (int it = 0; it < 40; ++it) {
      if (f1 < f2) {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + g * (b - a);
        f2 = at(x2);
      } else {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - g * (b - a);
        f1 = at(x1);
      }
    }
    scanned = std::max({scanned, best_rho, f1, f2});
  }
  RobustOptions grid_only;
  grid_only.refine_starts = 0;
  const double grid = worst_case(m, box, grid_only).spectral_radius;
  ASSERT_LT(grid, scanned - 1e-5);  // the case needs the refinement
  const WorstCase w = worst_case(m, box, RobustOptions{});
  std::printf("worst rho: grid alone %.9f, scan %.9f, search %.9f at a lag of %.2f ms\n", grid, scanned,
              w.spectral_radius, 1e3 * w.point.actuation_lag);
  EXPECT_TRUE(inside(box, w.point));
  EXPECT_NEAR(rho_at(m, w.point), w.spectral_radius, 1e-12);
  EXPECT_GE(w.spectral_radius, scanned - 1e-8);
  EXPECT_GT(w.point.actuation_lag, 0.035);
  EXPECT_LT(w.point.actuation_lag, 0.065);
}

TEST(Robustness, TheBoxVerdictAgreesWithBruteForceOnBothSidesOfTheBoundary) {
  // Gains whose nominal loop converges but which a long enough lag destabilises.
  const IterationModel m = small_model(1.0, 1.6);
  ASSERT_LT(rho_at(m, m.plant), 1.0);
  for (double lag : {0.02, 0.05}) {
    UncertaintyBox box;
    box.actuation_lag = {0.0, lag};
    box.mass_error = {-0.1, 0.1};
    const WorstCase w = worst_case(m, box, RobustOptions{});
    const double fine = brute_force(m, box, 21);
    EXPECT_EQ(w.spectral_radius < 1.0, fine < 1.0) << "lag " << lag;
    EXPECT_GE(w.spectral_radius, fine - 1e-9) << "lag " << lag;
    EXPECT_EQ(w.spectral_radius < 1.0, lag == 0.02);  // one box on each side of the boundary
  }
}

TEST(Robustness, TheMarginScaleSeparatesStableFromUnstableScaledBoxes) {
  const IterationModel m = small_model(1.0, 1.0);
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.1};
  box.actuation_lag = {0.0, 0.01};
  RobustOptions o;
  o.scale_tolerance = 1e-4;
  const RobustReport r = robust_analysis(m, box, o);
  ASSERT_TRUE(r.margin_scale_defined);
  ASSERT_FALSE(r.margin_scale_capped);
  ASSERT_GT(r.margin_scale, 0.0);
  const double below = brute_force(m, scaled_box(m.plant, box, r.margin_scale * 0.99), 9);
  const double above = brute_force(m, scaled_box(m.plant, box, r.margin_scale * 1.02), 9);
  EXPECT_LT(below, 1.0);
  EXPECT_GT(above, 1.0);
}

TEST(Robustness, ScaledBoxesAreNestedAboutTheNominalPlantAndClippedToTheKeyRanges) {
  PlantMismatch nominal;
  nominal.mass_error = 0.05;
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.actuation_lag = {0.0, 0.02};
  box.delay_samples = {0, 3};
  const UncertaintyBox one = scaled_box(nominal, box, 1.0);
  EXPECT_DOUBLE_EQ(one.mass_error.first, -0.1);
  EXPECT_DOUBLE_EQ(one.mass_error.second, 0.2);
  EXPECT_EQ(one.delay_samples, box.delay_samples);
  const UncertaintyBox zero = scaled_box(nominal, box, 0.0);
  EXPECT_DOUBLE_EQ(zero.mass_error.first, 0.05);
  EXPECT_DOUBLE_EQ(zero.mass_error.second, 0.05);
  EXPECT_EQ(zero.delay_samples, std::make_pair(0, 0));
  const UncertaintyBox half = scaled_box(nominal, box, 0.5);
  EXPECT_DOUBLE_EQ(half.mass_error.first, -0.025);
  EXPECT_EQ(half.delay_samples, std::make_pair(0, 2));  // rounded outward
  const UncertaintyBox huge = scaled_box(nominal, box, 100.0);
  EXPECT_DOUBLE_EQ(huge.mass_error.first, -0.5);  // model.mass_error allows [-0.5, 1]
  EXPECT_DOUBLE_EQ(huge.mass_error.second, 1.0);
}

// A delay counts whole samples: the scaled box holds the smallest whole-sample range that
// contains the exactly scaled one, nominal + s (end - nominal) rounded outward at both ends (a
// box must never leave out a delay the scaled uncertainty allows), and the boxes stay nested.
TEST(Robustness, ScaledDelayRangesAreTheSmallestWholeRangesHoldingTheScaledOne) {
  PlantMismatch nominal;
  nominal.sample_time = 0.001;
  nominal.delay_samples = 2;
  UncertaintyBox box;
  box.delay_samples = {0, 5};
  std::pair<int, int> previous{2, 2};
  for (int i = 0; i <= 20; ++i) {
    const double s = 0.1 * i;
    const UncertaintyBox b = scaled_box(nominal, box, s);
    const double lo = 2.0 + s * (0.0 - 2.0), hi = 2.0 + s * (5.0 - 2.0);
    EXPECT_EQ(b.delay_samples.first, std::max(0, static_cast<int>(std::floor(lo)))) << "scale " << s;
    EXPECT_EQ(b.delay_samples.second, static_cast<int>(std::ceil(hi))) << "scale " << s;
    EXPECT_LE(b.delay_samples.first, previous.first) << "scale " << s;
    EXPECT_GE(b.delay_samples.second, previous.second) << "scale " << s;
    previous = b.delay_samples;
  }
}

TEST(Robustness, SensitivitiesMatchASecondDifferenceStep) {
  IterationModel m = small_model(1.0, 0.8);
  m.plant.actuation_lag = 0.01;
  m.plant.sample_time = 0.001;
  UncertaintyBox box;
  box.actuation_lag = {0.0, 0.02};
  const RobustReport r = robust_analysis(m, box);
  ASSERT_EQ(r.sensitivities.size(), 4u);
  const double h = 2e-4;
  PlantMismatch a = m.plant, b = m.plant;
  a.actuation_lag -= h;
  b.actuation_lag += h;
  const double slope = (rho_at(m, b) - rho_at(m, a)) / (2 * h);
  EXPECT_EQ(r.sensitivities[2].error, "actuation_lag");
  EXPECT_NEAR(r.sensitivities[2].value, slope, 0.02 * std::abs(slope) + 1e-9);
  PlantMismatch d = m.plant;
  d.delay_samples = 1;
  EXPECT_TRUE(r.sensitivities[3].available);
  EXPECT_NEAR(r.sensitivities[3].value, rho_at(m, d) - r.nominal_spectral_radius, 1e-12);
}

TEST(Robustness, ADelayRangeOnAContinuousModelIsRefusedByName) {
  const IterationModel m = small_model(1.0, 1.0);
  UncertaintyBox box;
  box.delay_samples = {0, 2};
  try {
    worst_case(m, box, RobustOptions{});
    FAIL() << "a delay without --sample-time was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "delay-samples");
  }
}

// rho over the delay is not monotone (k_f 1, k_l 0.6, measured, sampled at 1 ms: it peaks near 9, 19
// and 29 samples): the full search tries every delay value of a box of at most 101 and finds the
// largest rho of them all, here computed by another route, the dense eigenvalues of each delay's
// iteration matrix; the quick search tries --delay-points of them and says so.
TEST(Robustness, TheFullSearchTriesEveryDelayValueOfTheBox) {
  OILC_RELEASE_ONLY("dense spectra at 31 delay values");
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 0.6);
  m.plant.sample_time = 0.001;
  UncertaintyBox box;
  box.delay_samples = {0, 30};
  std::vector<double> dense(31);
  double worst = 0.0;
  int at = -1;
  for (int d = 0; d <= 30; ++d) {
    IterationModel md = m;
    md.plant.delay_samples = d;
    dense[static_cast<size_t>(d)] = spectral_radius(dense_eigenvalues(build_iteration_matrix(md)));
    if (dense[static_cast<size_t>(d)] > worst) {
      worst = dense[static_cast<size_t>(d)];
      at = d;
    }
  }
  // The peaks: local maxima of rho over the delay at 9, 19 and 29 samples.
  for (int d : {9, 19, 29}) {
    EXPECT_GT(dense[static_cast<size_t>(d)], dense[static_cast<size_t>(d - 1)]) << d;
    EXPECT_GT(dense[static_cast<size_t>(d)], dense[static_cast<size_t>(d + 1)]) << d;
  }
  const WorstCase full = worst_case(m, box, RobustOptions{});
  EXPECT_TRUE(full.all_delays);
  EXPECT_EQ(full.delays_searched, 31);
  EXPECT_EQ(full.point.delay_samples, at);
  EXPECT_NEAR(full.spectral_radius, worst, 1e-10 * worst);
  EXPECT_EQ(at % 10, 9);  // between the four values an evenly spread search tries (0, 10, 20, 30)
  const WorstCase quick = worst_case(m, box, RobustOptions{}, true);
  EXPECT_FALSE(quick.all_delays);
  EXPECT_EQ(quick.delays_searched, 4);
  EXPECT_LT(quick.spectral_radius, worst - 1e-3);  // what the four values miss
  EXPECT_EQ(quick.point.delay_samples % 10, 0);
  // region --robust maps the quick search per cell, and says that it did not try every delay.
  RegionSpec s;
  s.base = m;
  s.kf = "1";
  s.kl = "0.6";
  s.progress = false;
  s.box = box;
  const RegionMap map = compute_region(s, false);
  EXPECT_DOUBLE_EQ(map.rho.front(), quick.spectral_radius);
  EXPECT_EQ(map.delays_searched, 4);
  EXPECT_FALSE(map.all_delays);
  // A box of no more values than --delay-points: every one, quick or not.
  box.delay_samples = {3, 5};
  const WorstCase small = worst_case(m, box, RobustOptions{}, true);
  EXPECT_TRUE(small.all_delays);
  EXPECT_EQ(small.delays_searched, 3);
  // check's worst case is the same full search: the gains file of this model and box.
  ParameterSet p(gain_file_parameters());
  for (const auto& [key, value] :
       std::vector<std::pair<std::string, std::string>>{{"learning.kf_ss", "1"},
                                                        {"learning.kf_ds", "1"},
                                                        {"learning.kl_sagittal", "0.6"},
                                                        {"learning.kl_lateral", "0.6"},
                                                        {"learning.mode", "measured"},
                                                        {"control.sample_time", "0.001"},
                                                        {"uncertainty.delay_samples", "0,30"}})
    p.set(key, value);
  const GainVerdict v = check_gains(p);
  ASSERT_TRUE(v.robust.has_value());
  EXPECT_TRUE(v.robust->all_delays);
  EXPECT_EQ(v.robust->delays_searched, 31);
  EXPECT_EQ(v.robust->point.delay_samples, at);
  EXPECT_NEAR(v.robust->spectral_radius, worst, 1e-10 * worst);
  // The full search's bound: every value of a box of 101 (the key's whole range, 0 to 100), the
  // --delay-points of a larger one (which the key's range does not allow today), ends included.
  box.delay_samples = {0, 100};
  EXPECT_EQ(searched_delays(box, RobustOptions{}, false).size(), 101u);
  box.delay_samples = {0, 101};
  EXPECT_EQ(searched_delays(box, RobustOptions{}, false), (std::vector<int>{0, 34, 67, 101}));
}

TEST(Robustness, ThePlanarSpectrumOfAMismatchedPlaneIsTheUnionOfItsAxes) {
  // The decoupled route (two one-axis problems) against the planar matrix itself.
  IterationModel m = constant_gain_model(24, 1.2, 1.0, 0.5);
  m.kl_sagittal = 1.0;
  m.kf_ds = 0.5;
  m.plant.actuation_lag = 0.02;
  m.plant.mass_error = 0.1;
  const double split = spectral_radius_of(m);
  const double planar = spectral_radius(dense_eigenvalues(build_iteration_matrix(m)));
  EXPECT_NEAR(split, planar, 1e-10);
}

TEST(Robustness, ARobustTuneDoesAtLeastAsWellOverTheBoxAsTheNominalTune) {
  TuningSpec s;
  s.base = small_model(1.0, 1.0);
  s.dt_ilc = 0.05;
  s.t_iters = {1.2};
  s.max_evaluations = 60;
  const TuningResult nominal = tune_gains(s);
  UncertaintyBox box;
  box.actuation_lag = {0.0, 0.03};
  box.mass_error = {-0.1, 0.2};
  s.box = box;
  const TuningResult robust = tune_gains(s);
  // Both judged by the full search over the box at their chosen k_l.
  auto over_box = [&](double kl) {
    IterationModel m = s.base;
    m.kl_lateral = m.kl_sagittal = kl;
    return worst_case(m, *s.box, s.robust).spectral_radius;
  };
  EXPECT_NEAR(robust.worst_rho, over_box(robust.kl), 1e-12);
  // No k_l of the range does better over the box: a 25-point scan of [0.05, 2.5] and an 11-point
  // scan at 0.005 spacing around its best.
  double best = over_box(s.kl_lo), best_kl = s.kl_lo;
  for (int i = 1; i < 25; ++i) {
    const double kl = s.kl_lo + (s.kl_hi - s.kl_lo) * i / 24, r = over_box(kl);
    if (r < best) {
      best = r;
      best_kl = kl;
    }
  }
  for (int i = -5; i <= 5; ++i) best = std::min(best, over_box(best_kl + 0.005 * i));
  EXPECT_LE(robust.worst_rho, best + 1e-6);
  // and the nominal tune's gain (the deadbeat k_l near 1) is clearly worse on the box.
  EXPECT_GT(over_box(nominal.kl), robust.worst_rho + 0.01);
}

TEST(Robustness, ARobustRegionIsInsideTheNominalOneAndHoldsTheWorstCasePerCell) {
  RegionSpec s;
  s.base = small_model(1.0, 1.0);
  s.kf = "0.6:1:0.2";
  s.kl = "0.2:2:0.3";
  s.progress = false;
  const RegionMap nominal = compute_region(s, false);
  UncertaintyBox box;
  box.actuation_lag = {0.0, 0.03};
  box.mass_error = {-0.2, 0.2};
  s.box = box;
  const RegionMap robust = compute_region(s, false);
  ASSERT_EQ(robust.rho.size(), nominal.rho.size());
  int shrunk = 0;
  for (size_t c = 0; c < robust.rho.size(); ++c) {
    EXPECT_GE(robust.rho[c], nominal.rho[c] - 1e-12);  // the nominal plant is a grid point of the box
    shrunk += nominal.rho[c] < 1.0 && robust.rho[c] >= 1.0;
  }
  EXPECT_GT(shrunk, 0);  // the box removes cells the nominal map calls stable
  IterationModel m = s.base;
  m.kf_ss = m.kf_ds = 1.0;
  m.kl_lateral = m.kl_sagittal = 2.0;  // the last cell
  EXPECT_DOUBLE_EQ(robust.rho.back(), worst_case(m, *s.box, s.robust, true).spectral_radius);
}

ParameterSet small_gains_file() {
  ParameterSet p(gain_file_parameters());
  p.set("walking.t_ss", "0.25");
  p.set("walking.t_ds", "0.05");
  p.set("walking.dt_ilc", "0.05");
  return p;
}

TEST(Robustness, AZeroWidthRangeIsStillWhereTheRobotMayBe) {
  // A fitted box can be a point; check must evaluate it, not skip it.
  ParameterSet p = small_gains_file();
  p.set("uncertainty.actuation_lag", "0.15,0.15");
  const GainVerdict v = check_gains(p);
  ASSERT_TRUE(v.robust.has_value());
  EXPECT_LT(v.spectrum.spectral_radius, 1.0);
  EXPECT_GT(v.robust->spectral_radius, 1.0);
  EXPECT_FALSE(v.pass);
}

TEST(Robustness, ARangeTheBoxDoesNotGiveHoldsTheNominalError) {
  ParameterSet p = small_gains_file();
  p.set("model.mass_error", "0.8");
  p.set("model.actuation_lag", "0.05");
  p.set("uncertainty.height_error", "-0.01,0.01");
  const IterationModel m = gain_file_model(p);
  const std::optional<UncertaintyBox> box = gain_file_uncertainty(p, m.plant);
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(box->mass_error, std::make_pair(0.8, 0.8));
  EXPECT_EQ(box->actuation_lag, std::make_pair(0.05, 0.05));
  const WorstCase w = worst_case(m, *box, RobustOptions{});
  EXPECT_GE(w.spectral_radius, spectral_radius_of(m) - 1e-12);  // the nominal plant lies in the box
  EXPECT_DOUBLE_EQ(w.point.mass_error, 0.8);
  ParameterSet none = small_gains_file();
  EXPECT_FALSE(gain_file_uncertainty(none, gain_file_model(none).plant).has_value());
}

TEST(Robustness, ALagTheContinuousModelCannotResolveIsRefusedAndTheSearchSnapsIt) {
  IterationModel m = small_model(1.0, 1.0);
  m.plant.actuation_lag = 1e-9;
  EXPECT_THROW(spectral_radius_of(m), InputError);
  m.plant.actuation_lag = 0.0;
  UncertaintyBox box;
  box.actuation_lag = {0.0, 2e-6};  // its grid has 5e-7 and 1e-6
  const WorstCase w = worst_case(m, box, RobustOptions{});
  EXPECT_TRUE(w.point.actuation_lag == 0.0 || w.point.actuation_lag >= kShortestContinuousLag);
}

}  // namespace
}  // namespace oilc
