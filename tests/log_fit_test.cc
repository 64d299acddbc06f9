// The log fits of analysis/log_fit.h: logs they must refuse (each defect of a fit that exits 0
// on nonsense), and round trips through the closed-loop simulator with known plant errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "analysis/log_fit.h"
#include "io/input_file.h"
#include "model/errors.h"
#include "model/simulator.h"
#include "reports/simulation_output.h"
#include "tests/test_support.h"

namespace oilc {
namespace {

using testing_support::ScratchDir;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// A short walk with a lateral push, written by the simulator's own CSV writer.
std::string write_simulated_log(const ScratchDir& dir, SimulationConfig c, const std::string& name) {
  SimulationOptions o;
  o.record_trajectory = true;
  const SimulationResult r = simulate(c, o);
  const std::string path = dir / name;
  std::ofstream f(path);
  write_trajectory_csv(f, r);
  return path;
}

SimulationConfig short_push_walk() {
  SimulationConfig c;
  c.walk.iterations = 2;
  c.ilc_enabled = false;
  c.disturbances.force = {0.0, 30.0};
  return c;
}

/// A log of n samples from columns given as functions of the sample index.
std::string write_log(const ScratchDir& dir, const std::string& name, const std::string& header, int n,
                      const std::function<std::string(int)>& row) {
  const std::string path = dir / name;
  std::ofstream f(path);
  f << header << "\n";
  for (int i = 0; i < n; ++i) f << row(i) << "\n";
  return path;
}

std::string csv(std::initializer_list<double> v) {
  std::ostringstream os;
  os.precision(17);
  bool first = true;
  for (double x : v) {
    os << (first ? "" : ",") << x;
    first = false;
  }
  return os.str();
}

/// A row of a moving DCM under a stepping commanded VRP (not a DCM solution: enough to fit).
std::string dcm_row(double t, double scale_t, double xi_y_override = NAN) {
  const double v = std::floor(t / 0.5) * 0.01;  // v_c steps every 0.5 s
  const double xi = v - 0.03 + 0.02 * std::sin(3.0 * t) + 0.01 * std::cos(7.0 * t);
  return csv({t * scale_t, v, 0.5 * v, xi, std::isnan(xi_y_override) ? 0.7 * xi : xi_y_override});
}

TEST(DcmFit, RecoversTheTimeConstantAndThePushWithinItsUncertainty) {
  ScratchDir dir("fit_dcm");
  const SimulationConfig c = short_push_walk();
  const DcmFit fit = fit_dcm_model(read_dcm_log(write_simulated_log(dir, c, "log.csv")), 0.25, 1.0, 1e9);
  const double d = -c.walk.b * c.walk.b * 30.0 / c.mass;
  EXPECT_NEAR(fit.b, c.walk.b, 0.005 * c.walk.b);  // ZOH sampling biases b slightly
  EXPECT_NEAR(fit.d.y(), d, 1e-4);
  EXPECT_GT(fit.b_std, 0.0);
  EXPECT_LT(fit.b_std, 1e-3);
  EXPECT_LT(fit.d_std.maxCoeff(), 1e-4);
}

TEST(DcmFit, AnOverflowingLogIsRefusedNamingTheRow) {
  // Was: RMS inf and exit 0.
  ScratchDir dir("fit_overflow");
  const std::string path = write_log(dir, "log.csv", "t,v_c_x,v_c_y,xi_x,xi_y", 200,
                                     [](int i) { return dcm_row(i * 1e-3, 1.0, 1e300); });
  const std::string m = message_of([&] { fit_dcm_model(read_dcm_log(path), 0.3, -1e300, 1e300); });
  EXPECT_NE(m.find("--log"), std::string::npos) << m;
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("overflows"), std::string::npos) << m;
  EXPECT_THROW(fit_dcm_model(read_dcm_log(path), 0.3, -1e300, 1e300), InputError);
}

TEST(DcmFit, TimesThatDoNotIncreaseOrCannotIdentifyBAreRefused) {
  // Was: the initial guess returned as the answer.
  ScratchDir dir("fit_times");
  const char* header = "t,v_c_x,v_c_y,xi_x,xi_y";
  const std::string zero = write_log(dir, "zero.csv", header, 200, [](int i) {
    return "0" + dcm_row(i * 1e-3, 1.0).substr(dcm_row(i * 1e-3, 1.0).find(','));
  });
  const std::string constant = write_log(dir, "constant.csv", header, 200, [](int i) {
    return "2.5" + dcm_row(i * 1e-3, 1.0).substr(dcm_row(i * 1e-3, 1.0).find(','));
  });
  const std::string tiny =
      write_log(dir, "tiny.csv", header, 2000, [](int i) { return dcm_row(i * 1e-3, 1e-12); });
  const std::string uneven = write_log(dir, "uneven.csv", header, 200, [](int i) {
    const double t = i * 1e-3 + (i > 100 ? 0.01 : 0.0);
    return dcm_row(t, 1.0);
  });
  for (const std::string& path : {zero, constant, tiny, uneven}) {
    const std::string m = message_of([&] { fit_dcm_model(read_dcm_log(path), 0.3, -1e300, 1e300); });
    EXPECT_NE(m.find("--log: '" + path + "'"), std::string::npos) << m;
    EXPECT_THROW(fit_dcm_model(read_dcm_log(path), 0.3, -1e300, 1e300), InputError) << path;
  }
  EXPECT_NE(
      message_of([&] { fit_dcm_model(read_dcm_log(zero), 0.3, -1e300, 1e300); }).find("increase strictly"),
      std::string::npos);
  EXPECT_NE(message_of([&] { fit_dcm_model(read_dcm_log(uneven), 0.3, -1e300, 1e300); }).find("uniformly"),
            std::string::npos);
  EXPECT_NE(message_of([&] { fit_dcm_model(read_dcm_log(tiny), 0.3, -1e300, 1e300); }).find("excite"),
            std::string::npos);
}

TEST(DcmFit, ALogWithoutExcitationIsRefused) {
  // Standing still: xi = v_c, nothing to tell b from d.
  ScratchDir dir("fit_still");
  const std::string path = write_log(dir, "still.csv", "t,v_c_x,v_c_y,xi_x,xi_y", 500, [](int i) {
    return csv({i * 1e-3, 0.1, 0.2, 0.1, 0.2});
  });
  const std::string m = message_of([&] { fit_dcm_model(read_dcm_log(path), 0.3, -1e300, 1e300); });
  EXPECT_NE(m.find("excite"), std::string::npos) << m;
  EXPECT_THROW(fit_dcm_model(read_dcm_log(path), 0.3, -1e300, 1e300), InputError);
}

TEST(DcmFit, AnInitialGuessOutsideTheRangeOfModelBIsRefused) {
  // Was: --b-initial 1e5 returned b = 99704 s.
  ScratchDir dir("fit_binitial");
  const DcmLog log = read_dcm_log(write_simulated_log(dir, short_push_walk(), "log.csv"));
  for (double b : {1e5, 0.0, -0.3, 2.5}) {
    const std::string m = message_of([&] { fit_dcm_model(log, b, -1e300, 1e300); });
    EXPECT_EQ(m.rfind("--b-initial: must lie in [0.05, 2] s", 0), 0u) << m;
  }
}

TEST(DcmFit, ARepeatedColumnIsRefusedNamingIt) {
  // Was: the second xi_y taken silently.
  ScratchDir dir("fit_duplicate");
  const std::string path = write_log(dir, "dup.csv", "t,v_c_x,v_c_y,xi_x,xi_y,xi_y", 20,
                                     [](int i) { return dcm_row(i * 1e-3, 1.0) + ",0"; });
  const std::string m = message_of([&] { read_dcm_log(path); });
  EXPECT_NE(m.find("--log: '" + path + "'"), std::string::npos) << m;
  EXPECT_NE(m.find("column xi_y twice"), std::string::npos) << m;
}

TEST(DcmFit, RefusesLogsItCannotRead) {
  ScratchDir dir("fit_bad");
  const std::string path = write_log(dir, "bad.csv", "t,v_c_x", 1, [](int) { return "0,1"; });
  EXPECT_NE(message_of([&] { read_dcm_log(path); }).find("has no column v_c_y"), std::string::npos);
  EXPECT_NE(message_of([&] { read_dcm_log(dir / "missing.csv"); }).find("cannot read"), std::string::npos);
  const std::string word =
      write_log(dir, "word.csv", "t,v_c_x,v_c_y,xi_x,xi_y", 1, [](int) { return "0,1,x,0,0"; });
  EXPECT_NE(message_of([&] { read_dcm_log(word); }).find("row 2 column v_c_y"), std::string::npos);
  DcmLog few;
  few.source = "few";
  for (int i = 0; i < 5; ++i) few.samples.push_back(LogSample{i * 1e-3, {0, 0}, {0, 0}});
  EXPECT_THROW(fit_dcm_model(few, 0.3, 0, 1), InputError);
}

// Round trips: the simulator's plant with known errors, its log through the CSV writer and
// reader, the plant fit. Measurement noise is off (the ideal VRP measurement: the log's x and
// xi are the plant's state, printed with 10 significant digits).
struct PlantCase {
  const char* name;
  ModelErrors errors;
};

class PlantRoundTrip : public ::testing::TestWithParam<PlantCase> {};

TEST_P(PlantRoundTrip, RecoversThePlantErrorsWithinTheReportedUncertainty) {
  const PlantCase& pc = GetParam();
  ScratchDir dir("fit_plant");
  SimulationConfig c;
  c.walk.iterations = 3;  // the learning walk (ILC on): steps, the start and the stop excite the plant
  c.disturbances.force = {0.0, 30.0};
  c.model_errors = pc.errors;
  const DcmLog log = read_dcm_log(write_simulated_log(dir, c, "walk.csv"));
  ASSERT_TRUE(log.has_com);
  PlantFitOptions o;
  o.b = c.walk.b;
  const PlantFit f = fit_plant_model(log, o);
  const double dz = c.walk.b * c.walk.b * c.walk.gravity;
  const double kappa = (1.0 + pc.errors.height_error / dz) / (1.0 + pc.errors.mass_error);
  const double d = -c.walk.b * c.walk.b * 30.0 / (c.mass * (1.0 + pc.errors.mass_error));
  std::printf(
      "%s: kappa %.12f vs %.12f +- %.2e, lag %.12f vs %.12f +- %.2e s, delay %d vs %d, "
      "d_y %.12f vs %.12f +- %.2e m, d_x %.2e +- %.2e m, rms %.2e m\n",
      pc.name, kappa, f.kappa, f.kappa_std, pc.errors.actuation_lag, f.actuation_lag, f.actuation_lag_std,
      pc.errors.delay_samples, f.delay_samples, d, f.d.y(), f.d_std.y(), f.d.x(), f.d_std.x(), f.rms);
  EXPECT_EQ(f.delay_samples, pc.errors.delay_samples);
  EXPECT_NEAR(f.kappa, kappa, 3.0 * f.kappa_std);
  EXPECT_NEAR(f.kappa, kappa, 1e-4);
  const double a = pc.errors.actuation_lag > 0.0 ? std::exp(-f.dt / pc.errors.actuation_lag) : 0.0;
  EXPECT_NEAR(f.lag_coefficient, a, 3.0 * f.lag_coefficient_std);
  EXPECT_NEAR(f.actuation_lag, pc.errors.actuation_lag, 1e-4);
  EXPECT_NEAR(f.d.y(), d, 3.0 * f.d_std.y());
  EXPECT_NEAR(f.d.y(), d, 1e-5);
  EXPECT_NEAR(f.d.x(), 0.0, 3.0 * f.d_std.x());
  EXPECT_GT(f.kappa_std, 0.0);
  EXPECT_LT(f.kappa_std, 1e-3);
  EXPECT_LT(f.actuation_lag_std, 1e-3);
  // The other delays explain the log worse.
  for (size_t k = 0; k < f.rms_per_delay.size(); ++k) {
    if (static_cast<int>(k) != f.delay_samples) {
      EXPECT_GT(f.rms_per_delay[k], 2.0 * f.rms) << "delay " << k;
    }
  }
  // The uncertainty block holds the truth (as a mass error with height_error 0).
  const UncertaintyBox box = uncertainty_from_fit(f);
  const double mass_equivalent = 1.0 / kappa - 1.0;
  EXPECT_LE(box.mass_error.first, mass_equivalent);
  EXPECT_GE(box.mass_error.second, mass_equivalent);
  EXPECT_LE(box.actuation_lag.first, pc.errors.actuation_lag);
  EXPECT_GE(box.actuation_lag.second, pc.errors.actuation_lag);
  EXPECT_EQ(box.delay_samples.first, pc.errors.delay_samples);
  EXPECT_EQ(box.delay_samples.second, pc.errors.delay_samples);
}

ModelErrors errors(double mass, double height, double lag, int delay) {
  ModelErrors e;
  e.mass_error = mass;
  e.height_error = height;
  e.actuation_lag = lag;
  e.delay_samples = delay;
  return e;
}

INSTANTIATE_TEST_SUITE_P(KnownErrors, PlantRoundTrip,
                         ::testing::Values(PlantCase{"nominal", errors(0.0, 0.0, 0.0, 0)},
                                           PlantCase{"lag_and_mass", errors(0.1, 0.0, 0.02, 0)},
                                           PlantCase{"delay_and_height", errors(0.0, 0.05, 0.0, 2)},
                                           PlantCase{"all", errors(0.1, 0.05, 0.02, 2)}),
                         [](const ::testing::TestParamInfo<PlantCase>& i) {
                           return std::string(i.param.name);
                         });

TEST(PlantFit, NeedsTheCoMAndBoundedOptions) {
  ScratchDir dir("fit_plant_opts");
  const std::string no_com = write_log(dir, "no_com.csv", "t,v_c_x,v_c_y,xi_x,xi_y", 200,
                                       [](int i) { return dcm_row(i * 1e-3, 1.0); });
  EXPECT_NE(message_of([&] { fit_plant_model(read_dcm_log(no_com), {}); }).find("has no columns x_x, x_y"),
            std::string::npos);
  const DcmLog log = read_dcm_log(write_simulated_log(dir, short_push_walk(), "log.csv"));
  PlantFitOptions o;
  o.b = 1e5;
  EXPECT_EQ(message_of([&] { fit_plant_model(log, o); }).rfind("--b: must lie in [0.05, 2] s", 0), 0u);
  o = {};
  o.max_delay = 101;
  EXPECT_EQ(
      message_of([&] { fit_plant_model(log, o); }).rfind("--max-delay: must be an integer in [1, 100]", 0),
      0u);
  o.max_delay = 0;  // the best delay must lie below the largest one tried
  EXPECT_EQ(
      message_of([&] { fit_plant_model(log, o); }).rfind("--max-delay: must be an integer in [1, 100]", 0),
      0u);
}

TEST(PlantFit, ABestDelayOnTheBoundOfTheSearchIsRefusedNamingTheOptionToWiden) {
  // Was: a plant with a delay of 20 samples fitted with the default --max-delay 10 gave delay 10,
  // kappa 1.0235 +- 0.0007 and a lag of 10.5 ms (the truth: 1 and 0), exit 0, and an
  // uncertainty box without the true plant; the residual falls all the way to the bound.
  ScratchDir dir("fit_delay_bound");
  SimulationConfig c = short_push_walk();
  c.walk.single_support = 0.25;
  c.walk.double_support = 0.05;
  c.ilc_enabled = true;  // oilc simulate's default, as in the reproduction
  c.model_errors.delay_samples = 20;
  const DcmLog log = read_dcm_log(write_simulated_log(dir, c, "log.csv"));
  PlantFitOptions o;
  o.b = c.walk.b;
  try {
    fit_plant_model(log, o);
    ADD_FAILURE() << "a fit on the bound of the delay search was returned";
  } catch (const InputError& e) {
    EXPECT_EQ(e.parameter(), "--max-delay") << e.what();
    EXPECT_NE(std::string(e.what()).find("widen --max-delay"), std::string::npos) << e.what();
  }
  o.max_delay = 30;  // wide enough: the minimum is inside the search, at the truth
  const PlantFit f = fit_plant_model(log, o);
  EXPECT_EQ(f.delay_samples, 20);
  EXPECT_NEAR(f.kappa, 1.0, 1e-6);
  EXPECT_LT(f.actuation_lag, 1e-3);
  ASSERT_EQ(f.rms_per_delay.size(), 31u);
  EXPECT_GT(f.rms_per_delay[21], f.rms_per_delay[20]);  // the cost rises again beyond it
  o.max_delay = 20;  // the truth on the bound: refused too (nothing says it lies no further)
  EXPECT_THROW(fit_plant_model(log, o), InputError);
}

TEST(PlantFit, ALogWithoutExcitationIsRefused) {
  ScratchDir dir("fit_plant_still");
  const std::string path = write_log(dir, "still.csv", "t,v_c_x,v_c_y,xi_x,xi_y,x_x,x_y", 500, [](int i) {
    return csv({i * 1e-3, 0.1, 0.2, 0.1, 0.2, 0.1, 0.2});
  });
  const std::string m = message_of([&] { fit_plant_model(read_dcm_log(path), {}); });
  EXPECT_NE(m.find("excite"), std::string::npos) << m;
  EXPECT_THROW(fit_plant_model(read_dcm_log(path), {}), InputError);
}

}  // namespace
}  // namespace oilc
