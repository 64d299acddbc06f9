// Stationary statistics of the learning loop under the disturbances per footstep and the sensor
// noise (analysis/noise.h, docs/noise.md): a random CoP offset, noise on the measurement before
// the DCM-model filters, the held disturbances in continuous time against the finely sampled
// loop, and the physical RMS against the sampling. White noise on the error signal: noise_test.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "analysis/noise.h"
#include "model/errors.h"
#include "model/simulator.h"
#include "tests/noise_test_support.h"
#include "tests/sanitized_build.h"

namespace oilc {
namespace {

using namespace noise_testing;

// A random CoP offset per footstep: both routes agree with the offset's state c in the step
// map, the variance is proportional to its std^2, and independent sources add.
TEST(Noise, CopOffsetRoutesAgreeScaleAndAdd) {
  struct Case {
    double kf, kf_ds, kl, mass, height;
    double sample_time;
    ErrorSignal mode;
  };
  const Case cases[] = {{1.0, 1.0, 0.5, 0.0, 0.0, 0.0, ErrorSignal::kMeasured},
                        {1.0, 0.5, 0.8, 0.1, 0.0, 0.0, ErrorSignal::kMeasured},
                        {0.8, 0.8, 1.0, 0.0, 0.05, 0.01, ErrorSignal::kCommanded},
                        {1.0, 0.5, 1.2, 0.1, 0.0, 0.01, ErrorSignal::kMeasured}};
  for (const Case& c : cases) {
    IterationModel m = model(24, 2.4, c.kf, c.kl, c.mode);
    m.kf_ds = c.kf_ds;
    m.plant.mass_error = c.mass;
    m.plant.height_error = c.height;
    m.plant.sample_time = c.sample_time;
    NoiseOptions o;
    o.sigma = 0.0;
    o.cop_offset_std = 5e-3;
    o.method = NoiseMethod::kDense;
    const NoiseStatistics d = noise_statistics(m, o);
    o.method = NoiseMethod::kIterative;
    const NoiseStatistics it = noise_statistics(m, o);
    EXPECT_GT(d.rms_offset, 1e-4);
    EXPECT_LT(rel(it.rms_offset, d.rms_offset), 1e-9);
    EXPECT_LT(rel(it.rms_commanded_error, d.rms_commanded_error), 1e-9);
    EXPECT_LT(rel(it.rms_measured_error, d.rms_measured_error), 1e-9);
    EXPECT_LT(d.periodicity_residual, 1e-9);
    for (int j = 0; j < 24; ++j) {
      EXPECT_LT(rel(it.rms_measured_per_waypoint[j], d.rms_measured_per_waypoint[j]), 1e-8);
    }
    // Variance proportional to cop_offset_std^2.
    o.method = NoiseMethod::kDense;
    o.cop_offset_std = 15e-3;
    const NoiseStatistics triple = noise_statistics(m, o);
    EXPECT_LT(rel(triple.rms_offset, 3.0 * d.rms_offset), 1e-9);
    EXPECT_LT(rel(triple.rms_measured_error, 3.0 * d.rms_measured_error), 1e-9);
    // Independent sources add in variance, per waypoint.
    NoiseOptions white;
    white.sigma = 2e-3;
    white.touchdown_impulse_std = 0.2;
    const NoiseStatistics w = noise_statistics(m, white);
    NoiseOptions both = white;
    both.cop_offset_std = 5e-3;
    const NoiseStatistics sum = noise_statistics(m, both);
    for (int j = 0; j < 24; ++j) {
      const double add =
          std::pow(w.rms_measured_per_waypoint[j], 2) + std::pow(d.rms_measured_per_waypoint[j], 2);
      EXPECT_LT(rel(std::pow(sum.rms_measured_per_waypoint[j], 2), add), 1e-9);
    }
    EXPECT_LT(rel(sum.rms_offset * sum.rms_offset, w.rms_offset * w.rms_offset + d.rms_offset * d.rms_offset),
              1e-9);
  }
  // Where a CoP shift is not a VRP disturbance the option is refused, naming the flag.
  IterationModel lag = model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured);
  lag.plant.actuation_lag = 0.01;
  NoiseOptions o;
  o.cop_offset_std = 1e-3;
  try {
    noise_statistics(lag, o);
    ADD_FAILURE() << "a CoP offset with an actuation lag was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cop-offset-std"), std::string::npos) << e.what();
  }
  o.cop_offset_std = -1e-3;
  EXPECT_THROW(noise_statistics(model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured), o), InputError);
  SimulationConfig cfg;
  cfg.disturbances.cop_offset_std = -1e-3;
  try {
    simulate(cfg);
    ADD_FAILURE() << "a negative disturbance.cop_offset_std was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("disturbance.cop_offset_std"), std::string::npos) << e.what();
  }
}

// The simulator with disturbance.cop_offset_std (a fresh offset per SS phase) against the
// Lyapunov prediction with the offset's state: four gains, both error signals, one with a mass
// error and one with the error-signal noise beside it.
TEST(Noise, MonteCarloOfRandomCopOffsetsAgreesWithTheLyapunovPrediction) {
  struct Case {
    double kf, kl;
    ErrorSignal mode;
    double mass_error, sigma;
  };
  const Case cases[] = {{1.0, 0.5, ErrorSignal::kMeasured, 0.1, 0.0},
                        {0.8, 1.0, ErrorSignal::kMeasured, 0.0, 0.0},
                        {1.0, 1.4, ErrorSignal::kCommanded, 0.0, 0.0},
                        {0.9, 0.3, ErrorSignal::kCommanded, 0.1, 1e-3}};
  const double cop_std = 4e-3;
  for (const Case& c : cases) {
    SimulationConfig cfg;
    cfg.signal = c.mode;
    cfg.gains = {c.kf, c.kf, c.kl, c.kl};
    cfg.model_errors.mass_error = c.mass_error;
    cfg.disturbances.cop_offset_std = cop_std;
    cfg.disturbances.cop_offset_lateral = 0.01;  // the repetitive part moves the mean only
    cfg.disturbances.error_noise = c.sigma;
    IterationModel m = monte_carlo_model(c.kf, c.kl, c.mode);
    m.plant.mass_error = c.mass_error;
    NoiseOptions o;
    o.sigma = c.sigma;
    o.cop_offset_std = cop_std;
    char label[160];
    std::snprintf(label, sizeof label, "CoP kf %.1f kl %.1f mass %.1f sigma %.0e %s", c.kf, c.kl,
                  c.mass_error, c.sigma, c.mode == ErrorSignal::kMeasured ? "measured" : "commanded");
    expect_monte_carlo_agrees(cfg, noise_statistics(m, o), label);
  }
}

// The dcm-model measurement's white sensor noise before its low-pass filters: both routes, the
// scaling, and the limit of a filter much faster than the control period, where the learner reads
// a white noise of known std and the Lyapunov solution must be that of the error-signal noise.
TEST(Noise, SensorNoiseBeforeTheFiltersRoutesScaleAndFastFilterLimit) {
  struct Case {
    double kf, kf_ds, kl, mass, lag, cutoff;
    ErrorSignal mode;
  };
  const Case cases[] = {{0.9, 0.9, 0.5, 0.0, 0.0, 20.0, ErrorSignal::kMeasured},
                        {1.0, 0.5, 0.4, 0.1, 0.01, 10.0, ErrorSignal::kMeasured},
                        {1.0, 1.0, 0.8, 0.0, 0.0, 5.0, ErrorSignal::kCommanded}};
  for (const Case& c : cases) {
    IterationModel m = model(24, 2.4, c.kf, c.kl, c.mode);
    m.kf_ds = c.kf_ds;
    m.plant.mass_error = c.mass;
    m.plant.actuation_lag = c.lag;
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = c.cutoff;
    m.plant.sample_time = 0.005;
    NoiseOptions o;
    o.sigma = 0.0;
    o.sensor_position_std = 1e-4;
    o.sensor_velocity_std = 1e-2;
    o.method = NoiseMethod::kDense;
    const NoiseStatistics d = noise_statistics(m, o);
    o.method = NoiseMethod::kIterative;
    const NoiseStatistics it = noise_statistics(m, o);
    EXPECT_GT(d.rms_measured_error, 1e-5);
    if (c.mode == ErrorSignal::kMeasured) {
      EXPECT_GT(d.rms_offset, 1e-6);
      EXPECT_LT(rel(it.rms_offset, d.rms_offset), 1e-9);
    } else {
      EXPECT_EQ(d.rms_offset, 0.0);  // commanded learning never reads the sensor
    }
    EXPECT_LT(rel(it.rms_measured_error, d.rms_measured_error), 1e-9);
    EXPECT_LT(d.periodicity_residual, 1e-9);
    // Variances add over the two noises and scale with their std^2.
    o.method = NoiseMethod::kDense;
    o.sensor_velocity_std = 0.0;
    const NoiseStatistics pos = noise_statistics(m, o);
    o.sensor_position_std = 0.0;
    o.sensor_velocity_std = 2e-2;
    const NoiseStatistics vel2 = noise_statistics(m, o);
    const double sum = pos.rms_measured_error * pos.rms_measured_error +
                       0.25 * vel2.rms_measured_error * vel2.rms_measured_error;
    EXPECT_LT(rel(d.rms_measured_error * d.rms_measured_error, sum), 1e-9);
  }
  // Fast filters (g = 1 - e^{-2 pi 1000 Hz 5 ms} = 1 - 2e-14): the measured VRP of sample q is
  // N_q - (b / dt_s)(N_q - N_{q-1}) + the state's part, N = n_x + b n_v, so the learner reads a
  // white noise of std sqrt(((1 - b/dt_s)^2 + (b/dt_s)^2) (sx^2 + b^2 sv^2)) once per update.
  for (auto [kf, kl] : {std::pair{0.9, 0.5}, std::pair{1.0, 1.0}}) {
    IterationModel m = model(24, 2.4, kf, kl, ErrorSignal::kMeasured);
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = 1000.0;
    m.plant.sample_time = 0.005;
    NoiseOptions sensor;
    sensor.sigma = 0.0;
    sensor.sensor_position_std = 1e-4;
    sensor.sensor_velocity_std = 1e-3;
    const double r = m.b / m.plant.sample_time;
    NoiseOptions white;
    white.sigma = std::sqrt(((1.0 - r) * (1.0 - r) + r * r) *
                            (1e-8 + m.b * m.b * sensor.sensor_velocity_std * sensor.sensor_velocity_std));
    const NoiseStatistics a = noise_statistics(m, sensor), w = noise_statistics(m, white);
    EXPECT_LT(rel(a.rms_offset, w.rms_offset), 1e-9) << kl;
    EXPECT_LT(rel(a.rms_commanded_error, w.rms_commanded_error), 1e-9) << kl;
    // The recorded v_m carries the reading's noise itself, independent of the state then.
    EXPECT_LT(rel(a.rms_measured_error * a.rms_measured_error,
                  w.rms_measured_error * w.rms_measured_error + white.sigma * white.sigma),
              1e-9)
        << kl;
  }
  // Refused without the dcm-model measurement or without a sampled plant, naming the flag.
  NoiseOptions o;
  o.sensor_position_std = 1e-4;
  for (bool sampled : {false, true}) {
    IterationModel m = model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured);
    if (sampled)
      m.plant.sample_time = 0.005;  // but the ideal measurement
    else
      m.plant.measurement = MeasurementKind::kDcmModel;
    try {
      noise_statistics(m, o);
      ADD_FAILURE() << "sensor noise accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("noise-position"), std::string::npos) << e.what();
    }
  }
}

// The simulator's measurement.noise_position / noise_velocity (dcm-model, per control sample,
// before the filters) against the prediction: measured-error learning at two gains and filter
// cutoffs, and commanded-error learning (where the sensor reaches v_m only) with the
// error-signal noise beside it.
TEST(Noise, MonteCarloOfSensorNoiseThroughTheFiltersAgreesWithTheLyapunovPrediction) {
  struct Case {
    double kf, kl, cutoff, mass_error, sigma;
    ErrorSignal mode;
  };
  const Case cases[] = {{0.9, 0.5, 20.0, 0.0, 0.0, ErrorSignal::kMeasured},
                        {1.0, 1.0, 20.0, 0.1, 0.0, ErrorSignal::kMeasured},
                        {0.9, 0.5, 5.0, 0.0, 1e-3, ErrorSignal::kCommanded}};
  for (const Case& c : cases) {
    SimulationConfig cfg;
    cfg.signal = c.mode;
    cfg.gains = {c.kf, c.kf, c.kl, c.kl};
    cfg.model_errors.mass_error = c.mass_error;
    cfg.measurement.kind = MeasurementKind::kDcmModel;
    cfg.measurement.lowpass_cutoff = c.cutoff;
    cfg.measurement.noise_position = 1e-4;
    cfg.measurement.noise_velocity = 1e-2;
    cfg.disturbances.error_noise = c.sigma;
    IterationModel m = monte_carlo_model(c.kf, c.kl, c.mode);
    m.plant.mass_error = c.mass_error;
    m.plant.measurement = MeasurementKind::kDcmModel;
    m.plant.lowpass_cutoff = c.cutoff;
    NoiseOptions o;
    o.sigma = c.sigma;
    o.sensor_position_std = 1e-4;
    o.sensor_velocity_std = 1e-2;
    char label[160];
    std::snprintf(label, sizeof label, "sensor kf %.1f kl %.1f cutoff %.0f Hz mass %.1f sigma %.0e %s", c.kf,
                  c.kl, c.cutoff, c.mass_error, c.sigma,
                  c.mode == ErrorSignal::kMeasured ? "measured" : "commanded");
    expect_monte_carlo_agrees(cfg, noise_statistics(m, o), label);
  }
}

// The held disturbances (a touchdown pulse over one interval, the CoP offset over an SS phase) in
// continuous time against the sampled loop at fine dt_s: the sampled statistics converge to the
// continuous ones at first order in dt_s, so that the Richardson extrapolation 2 s(dt/2) - s(dt)
// of the loops at 0.5 and 0.25 ms must meet the continuous value far closer than either loop
// (measured: within 1.3e-5 relative, the loops themselves 2e-5 to 1.7e-3 away). In continuous time
// the learner reads such a disturbance through the feed-through d_d at the instant after an
// interval it acted over, not at the instant it starts (the left limit there is free of it); the
// sampled loop has no feed-through, its reading is the sample before the instant.
TEST(Noise, HeldDisturbancesAgreeBetweenContinuousAndFinelySampledLoops) {
  double worst_loop = 0.0, worst_extrapolated = 0.0;
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    for (auto [kf, kl] : {std::pair{1.0, 0.7}, std::pair{0.8, 1.2}}) {
      for (int source = 0; source < 2; ++source) {
        NoiseOptions o;
        o.sigma = 0.0;
        (source == 0 ? o.touchdown_impulse_std : o.cop_offset_std) = source == 0 ? 1.0 : 5e-3;
        IterationModel m = model(24, 2.4, kf, kl, mode);
        m.plant.mass_error = 0.1;
        const NoiseStatistics c = noise_statistics(m, o);
        m.plant.sample_time = 0.0005;
        const NoiseStatistics s = noise_statistics(m, o);
        m.plant.sample_time = 0.00025;
        const NoiseStatistics h = noise_statistics(m, o);
        const std::string what = std::string(source == 0 ? "impulse" : "CoP") + " kl " + std::to_string(kl) +
                                 (mode == ErrorSignal::kMeasured ? " measured" : " commanded");
        const double cs[3] = {c.rms_offset, c.rms_commanded_error, c.rms_measured_error};
        const double ss[3] = {s.rms_offset, s.rms_commanded_error, s.rms_measured_error};
        const double hs[3] = {h.rms_offset, h.rms_commanded_error, h.rms_measured_error};
        for (int q = 0; q < 3; ++q) {
          EXPECT_GT(cs[q], 1e-5) << what << " " << q;
          EXPECT_LT(rel(hs[q], cs[q]), 2e-3) << what << " " << q;
          EXPECT_LT(rel(2.0 * hs[q] - ss[q], cs[q]), 5e-5) << what << " " << q;
          worst_loop = std::max(worst_loop, rel(hs[q], cs[q]));
          worst_extrapolated = std::max(worst_extrapolated, rel(2.0 * hs[q] - ss[q], cs[q]));
        }
      }
    }
  }
  std::printf(
      "largest relative distance to the continuous statistics: the 0.25 ms loop %.2e, "
      "the extrapolation %.2e\n",
      worst_loop, worst_extrapolated);
}

// The CoP offset is a physical disturbance per footstep: its stationary RMS in metres does not
// depend on how finely the learner samples (dt_ILC 10 ms -> 5 ms) or the loop runs (dt_s 1 ms ->
// 0.5 ms), to 1 %.
TEST(Noise, CopOffsetStatisticsDoNotDependOnTheSampling) {
  OILC_RELEASE_ONLY("the noise statistics at two dt_ILC and two modes");
  for (ErrorSignal mode : {ErrorSignal::kMeasured, ErrorSignal::kCommanded}) {
    NoiseOptions o;
    o.sigma = 0.0;
    o.cop_offset_std = 5e-3;
    IterationModel a = model(240, 2.4, 1.0, 0.5, mode), b = model(480, 2.4, 1.0, 0.5, mode);
    a.kf_ds = b.kf_ds = 0.5;
    const NoiseStatistics sa = noise_statistics(a, o), sb = noise_statistics(b, o);
    EXPECT_LT(rel(sa.rms_offset, sb.rms_offset), 1e-2);
    EXPECT_LT(rel(sa.rms_commanded_error, sb.rms_commanded_error), 1e-2);
    EXPECT_LT(rel(sa.rms_measured_error, sb.rms_measured_error), 1e-2);
    IterationModel c = model(120, 2.4, 1.0, 0.5, mode), d = c;
    c.plant.sample_time = 0.001;
    d.plant.sample_time = 0.0005;
    const NoiseStatistics sc = noise_statistics(c, o), sd = noise_statistics(d, o);
    EXPECT_LT(rel(sc.rms_offset, sd.rms_offset), 1e-2);
    EXPECT_LT(rel(sc.rms_commanded_error, sd.rms_commanded_error), 1e-2);
    EXPECT_LT(rel(sc.rms_measured_error, sd.rms_measured_error), 1e-2);
  }
}

// The analysis is one axis's: a sagittal gain that differs is refused by name, not ignored.
TEST(Noise, ADifferentSagittalGainIsRefusedNotIgnored) {
  IterationModel m = model(24, 2.4, 1.0, 0.5, ErrorSignal::kMeasured);
  m.kl_sagittal = 1.0;
  try {
    noise_statistics(m, NoiseOptions{});
    ADD_FAILURE() << "a sagittal gain other than the lateral one was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "kl-sagittal") << e.what();
  }
  m.kl_sagittal = m.kl_lateral;
  EXPECT_NO_THROW(noise_statistics(m, NoiseOptions{}));
}

}  // namespace
}  // namespace oilc
