// The report's Q-filter and frequency sections (reports/q_filter_report.h,
// reports/frequency_report.h): their numbers are what the commands' library routes give for the
// same settings, by a second route where one exists, and the smoothing time is the physical figure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "analysis/fixed_point.h"
#include "analysis/frequency.h"
#include "analysis/noise.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "analysis/transient_metrics.h"
#include "model/defaults.h"
#include "model/errors.h"
#include "reports/frequency_report.h"
#include "reports/q_filter_report.h"
#include "reports/spectrum_output.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

TEST(QFilterReport, WidthsComeFromTheSmoothingTime) {
  EXPECT_EQ(q_filter_width_for(0.0, 0.01), 0);
  EXPECT_EQ(q_filter_width_for(0.01, 0.01), 2);
  EXPECT_EQ(q_filter_width_for(0.02, 0.01), 8);
  EXPECT_EQ(q_filter_width_for(0.02, 0.005), 32);  // dt_ILC halved: w times 4
  EXPECT_EQ(q_filter_width_for(0.06, 0.02), 18);
  EXPECT_THROW(q_filter_width_for(0.015, 0.01), InputError);  // w = 4.5
  EXPECT_THROW(q_filter_width_for(-0.01, 0.01), InputError);
  EXPECT_THROW(q_filter_width_for(0.01, 0.0), InputError);
}

// Each column against the entry point of the command that prints it (oilc robust: robust_analysis;
// oilc eig: analyse_spectrum; oilc noise: noise_statistics), the settings built here from the
// docs' commands rather than taken from the study, and the noise by its other Lyapunov route.
TEST(QFilterReport, RowsAreWhatRobustEigAndNoiseGiveForTheSameSettings) {
  OILC_RELEASE_ONLY("every row of the report recomputed");
  const QFilterStudy s = q_filter_study();
  const std::vector<QFilterRow> rows = q_filter_rows(s);
  ASSERT_EQ(rows.size(), s.smoothing_ms.size());
  EXPECT_EQ(rows.front().q_filter, 0);
  for (const QFilterRow& r : rows) {
    // --waypoints 120 --t-iter 2.4 --kf 1 --kf-ds 0.5 --kl 0.5 --q-filter W
    IterationModel m = constant_gain_model(120, 2.4, 1.0, 0.5);
    m.kf_ds = 0.5;
    m.q_filter = r.q_filter;
    EXPECT_NEAR(0.02 * std::sqrt(r.q_filter / 2.0) * 1e3, r.smoothing_ms, 1e-9);
    UncertaintyBox box;
    box.mass_error = {-0.1, 0.3};
    box.actuation_lag = {0.0, 0.06};
    // oilc robust's full analysis (margin scale, sensitivities) costs seconds per width: on one
    // filtered row; every row is checked against brute force below.
    if (r.q_filter == 8) {
      EXPECT_DOUBLE_EQ(r.worst_spectral_radius, robust_analysis(m, box).worst.spectral_radius);
    }
    // The worst plant is a plant of the box, its rho recomputed directly is the worst, and no
    // corner of the box is worse.
    IterationModel at = m;
    at.plant = r.worst_plant;
    EXPECT_NEAR(spectral_radius_of(at), r.worst_spectral_radius, 1e-12);
    for (double mass : {-0.1, 0.3}) {
      for (double lag : {0.0, 0.06}) {
        IterationModel corner = m;
        corner.plant.mass_error = mass;
        corner.plant.actuation_lag = lag;
        EXPECT_LE(spectral_radius_of(corner), r.worst_spectral_radius + 1e-12) << mass << " " << lag;
      }
    }
    EXPECT_GE(r.worst_plant.mass_error, -0.1);
    EXPECT_LE(r.worst_plant.mass_error, 0.3);
    EXPECT_GE(r.worst_plant.actuation_lag, 0.0);
    EXPECT_LE(r.worst_plant.actuation_lag, 0.06);

    SpectrumOptions no_norms;
    no_norms.norms = false;
    EXPECT_NEAR(r.nominal_spectral_radius, analyse_spectrum(m, no_norms).spectral_radius, 1e-12);
    IterationModel k = constant_gain_model(120, 2.4, 1.0, 1.0);
    k.q_filter = r.q_filter;
    EXPECT_NEAR(r.nominal_spectral_radius_section41, analyse_spectrum(k, no_norms).spectral_radius, 1e-12);

    EXPECT_GE(r.worst_spectral_radius, r.nominal_spectral_radius);
    // --sigma 0.002 --force-lateral 10 --mass-error 0.1 --sample-time 0.001, as oilc noise takes it
    // (Smith doubling on the dense iteration map), and on one filtered row by the other Lyapunov
    // route, the step recursion (seconds per width).
    m.plant.mass_error = 0.1;
    m.plant.sample_time = 0.001;
    NoiseOptions o;
    o.sigma = 0.002;
    o.disturbance = disturbance_of_force(10.0, m.b, defaults::kMass);
    const NoiseStatistics dense = noise_statistics(m, o);
    EXPECT_EQ(r.repetitive_residual, dense.repetitive_residual) << r.q_filter;
    EXPECT_EQ(r.stochastic_rms, dense.rms_measured_error) << r.q_filter;
    EXPECT_EQ(r.rms_offset, dense.rms_offset) << r.q_filter;
    if (r.q_filter == 2) {
      o.method = NoiseMethod::kIterative;
      const NoiseStatistics it = noise_statistics(m, o);
      EXPECT_NEAR(r.repetitive_residual, it.repetitive_residual, 1e-9 * it.repetitive_residual);
      EXPECT_NEAR(r.stochastic_rms, it.rms_measured_error, 1e-6 * it.rms_measured_error);
      EXPECT_NEAR(r.rms_offset, it.rms_offset, 1e-6 * it.rms_offset);
    }
  }
  // What the filter buys: every smoothing makes the worst plant converge faster than none.
  for (size_t i = 1; i < rows.size(); ++i)
    EXPECT_LT(rows[i].worst_spectral_radius, rows[0].worst_spectral_radius);
  // What it costs at k_f = k_l = 1: the alternating profile is no longer learned away.
  EXPECT_LT(rows[0].nominal_spectral_radius_section41, 1e-3);
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_GT(rows[i].nominal_spectral_radius_section41, 0.99);
}

// The section runs at dt_ILC = 0.02 s; its 20 ms row is the thesis's dt_ILC = 0.01 s with w = 8
// at the same plant: within the tolerance of the invariance test of tests/q_filter_test.cc.
TEST(QFilterReport, TheTwentyMillisecondRowHoldsAtTheThesisDtIlc) {
  const QFilterStudy s = q_filter_study();
  QFilterStudy one = s;
  one.smoothing_ms = {20.0};
  const QFilterRow r = q_filter_rows(one).front();
  ASSERT_EQ(r.q_filter, 2);
  IterationModel fine = s.base;
  fine.n = 240;
  fine.q_filter = q_filter_width_for(0.02, fine.waypoint_duration());
  ASSERT_EQ(fine.q_filter, 8);
  fine.plant = r.worst_plant;
  const double rho_fine = spectral_radius_of(fine);
  std::printf("worst plant (mass %.3f, lag %.4f s): rho %.6f at n 120 w 2, %.6f at n 240 w 8\n",
              r.worst_plant.mass_error, r.worst_plant.actuation_lag, r.worst_spectral_radius, rho_fine);
  EXPECT_LT(std::abs(rho_fine - r.worst_spectral_radius), 0.01 * (1.0 - r.worst_spectral_radius));
  IterationModel nominal = s.base;
  nominal.n = 240;
  nominal.q_filter = 8;
  EXPECT_LT(std::abs(spectral_radius_of(nominal) - r.nominal_spectral_radius),
            0.01 * (1.0 - r.nominal_spectral_radius));
}

// The frequency section's files are what `oilc frequency --output` writes for the same model:
// the magnitudes are |H| of the library's transfer at each angle, and the sidecar's maximum and
// rho are the library's.
TEST(FrequencyReport, FilesHoldTheLibrarysTransferAndCertificate) {
  char tmpl[] = "/tmp/oilc_frequency_report_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string folder = tmpl;
  const std::vector<std::string> files = write_frequency_report_data(folder);
  const auto cases = frequency_report_cases();
  ASSERT_EQ(files.size(), 2 * cases.size());
  for (const auto& [stem, m] : cases) {
    const LoopTransfer h = loop_transfer(m);
    std::ifstream in(folder + "/" + stem + ".csv");
    ASSERT_TRUE(in) << stem;
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "theta,frequency_hz,magnitude,phase,re,im");
    int rows = 0;
    double peak = 0.0;
    while (std::getline(in, line)) {
      double theta, f, mag, phase, re, im;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &theta, &f, &mag, &phase, &re, &im), 6);
      EXPECT_NEAR(f, theta / (2 * M_PI * m.waypoint_duration()), 1e-9 * (1 + f));
      const Complex H = h(std::polar(1.0, theta));
      EXPECT_NEAR(mag, std::abs(H), 1e-12) << stem;
      EXPECT_NEAR(std::hypot(re, im), mag, 1e-12);
      peak = std::max(peak, mag);
      ++rows;
    }
    EXPECT_EQ(rows, kFrequencyReportPoints);
    const LoopGainMaximum mx = max_loop_gain(h);
    EXPECT_GE(mx.gain + 1e-12, peak) << stem;  // the refined maximum is at least every sample
    std::ifstream side(folder + "/" + stem + ".csv.json");
    std::stringstream text;
    text << side.rdbuf();
    const nlohmann::json j = nlohmann::json::parse(text.str());
    EXPECT_NEAR(j["max_gain"].get<double>(), mx.gain, 1e-15);
    EXPECT_NEAR(j["spectral_radius"].get<double>(), spectral_radius_of(m), 1e-12);
    // The certificate is sufficient: where it holds, rho < 1.
    if (j["certified"].get<bool>()) {
      EXPECT_LT(j["spectral_radius"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(std::system(("rm -rf " + folder).c_str()), 0);
}

// oilc eig --json with --q-filter gives the transient metrics (numbers, not null), those of
// analysis/transient_metrics.h for the filtered model, and they differ from the unfiltered ones.
TEST(EigJson, GivesTheTransientMetricsWithTheQFilter) {
  IterationModel m = constant_gain_model(120, 2.4, 1.0, 0.5);
  m.kf_ds = 0.5;
  m.q_filter = 2;
  const SpectrumReport r = analyse_spectrum(m);
  const nlohmann::json j = eig_json(m, r, eigen_extras(m, r, true));
  ASSERT_TRUE(j["transient_metrics"].is_object()) << j["transient_metrics"].dump();
  ASSERT_TRUE(j["transient_metrics_on_learned_reference"].is_object());
  const TransientMetrics t = transient_metrics(m);
  EXPECT_DOUBLE_EQ(j["transient_metrics"]["offset_amplification"].get<double>(), t.offset_amplification);
  EXPECT_DOUBLE_EQ(j["transient_metrics"]["dcm_response"].get<double>(), t.dcm_response);
  m.q_filter = 0;
  EXPECT_NE(transient_metrics(m).offset_amplification, t.offset_amplification);
}

}  // namespace
}  // namespace oilc
