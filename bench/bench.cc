#include "bench/bench.h"

#include <spawn.h>
#include <sys/wait.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <memory>
#include <random>
#include <thread>

#include "analysis/arnoldi.h"
#include "analysis/characteristic_polynomial.h"
#include "analysis/gain_tuning.h"
#include "analysis/mismatch_model.h"
#include "analysis/mismatch_polynomial.h"
#include "analysis/pareto.h"
#include "analysis/robustness.h"
#include "analysis/spectrum_routes.h"
#include "humanoid/humanoid_config.h"
#include "humanoid/humanoid_simulation.h"
#include "model/errors.h"
#include "model/simulation_config.h"
#include "model/simulator.h"
#include "sweeps/region.h"
#include "sweeps/threads.h"
#include "sweeps/work_cost.h"

namespace oilc {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

nlohmann::json bench_simulation(std::ostream& out) {
  SimulationConfig c;
  c.walk.iterations = 100;
  c.dt_s = 0.001;
  c.disturbances.force = {0.0, 30.0};
  std::vector<double> rates;
  double simulated = 0.0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    const SimulationResult r = simulate(c);
    const double wall = seconds_since(t0);
    simulated = r.simulated_time;
    rates.push_back(r.simulated_time / wall);
  }
  std::sort(rates.begin(), rates.end());
  out << "simulation: 100 iterations (" << simulated << " s simulated) at dt_s = 1 ms, n = 240, one core\n"
      << "  " << std::fixed << std::setprecision(0) << rates[1] << " x real time (median of 3; best "
      << rates[2] << ")\n";
  out.unsetf(std::ios::fixed);
  return {{"simulated_seconds", simulated},
          {"real_time_factor_median", rates[1]},
          {"real_time_factor_best", rates[2]}};
}

// The humanoid (docs/humanoid.md): Atlas walking at 1 kHz, per contact geometry of the soles.
nlohmann::json bench_humanoid(std::ostream& out, bool quick) {
  nlohmann::json rows = nlohmann::json::array();
  const std::vector<std::string> shapes =
      quick ? std::vector<std::string>{"box"} : std::vector<std::string>{"box", "points", "mesh"};
  out << "humanoid: Atlas in DART at 1 kHz, one walking iteration (T_SS 0.9 s, T_DS 0.3 s) with learning, "
         "one core\n";
  for (const std::string& shape : shapes) {
    ParameterSet p(humanoid::humanoid_parameters());
    p.set("humanoid.sole", shape);
    p.set("walking.iterations", "1");
    p.set("measurement", "force-sensor");
    const humanoid::HumanoidRun run =
        humanoid::simulate_humanoid(to_simulation_config(p), humanoid::to_humanoid_settings(p));
    const double rtf = run.real_time_factor();
    out << "  soles " << std::setw(6) << shape << ": " << std::fixed << std::setprecision(2) << rtf
        << " x real time (" << std::setprecision(0) << 1e6 * run.controller_time_per_sample
        << " us controller + " << 1e6 * run.world_time_per_sample << " us DART per sample)"
        << (run.simulation.fall ? ", fell" : "") << "\n";
    out.unsetf(std::ios::fixed);
    rows.push_back({{"sole", shape},
                    {"simulated_seconds", run.simulation.simulated_time},
                    {"real_time_factor", rtf},
                    {"controller_seconds_per_sample", run.controller_time_per_sample},
                    {"dart_seconds_per_sample", run.world_time_per_sample},
                    {"fell", run.simulation.fall.has_value()}});
  }
  return rows;
}

nlohmann::json bench_routes(std::ostream& out, int configs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> kf(0.3, 1.0), kl(0.1, 1.8);
  std::vector<IterationModel> ms;
  for (int i = 0; i < configs; ++i) {
    const double f = kf(rng), l = kl(rng);  // drawn in this order: argument order is unspecified
    ms.push_back(constant_gain_model(240, 2.4, f, l));
  }
  std::vector<double> rho_dense(ms.size()), rho_poly(ms.size());
  auto t0 = Clock::now();
  for (size_t i = 0; i < ms.size(); ++i) rho_dense[i] = spectral_radius_of(ms[i], SpectrumMethod::kDense);
  const double dense = seconds_since(t0) / configs;
  const int reps = 200;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) {
    for (size_t i = 0; i < ms.size(); ++i)
      rho_poly[i] = spectral_radius_of(ms[i], SpectrumMethod::kPolynomial);
  }
  const double poly = seconds_since(t0) / (configs * reps);
  // The same radii by every root (the route before the radius-only one), in the same run.
  use_radius_only_routes(false);
  std::vector<double> rho_all(ms.size());
  t0 = Clock::now();
  for (int r = 0; r < reps / 4; ++r) {
    for (size_t i = 0; i < ms.size(); ++i)
      rho_all[i] = spectral_radius_of(ms[i], SpectrumMethod::kPolynomial);
  }
  const double all_roots = seconds_since(t0) / (configs * (reps / 4));
  use_radius_only_routes(true);
  long certified = 0, identical = 0;
  const WaypointInterval w = waypoint_interval(2.4 / 240, ms[0].b, ms[0].kxi);
  for (size_t i = 0; i < ms.size(); ++i) {
    certified += radius_only(characteristic_polynomial(w, 240, ms[i].kf_ss, ms[i].kl_lateral)).certified;
    identical += rho_all[i] == rho_poly[i];
  }
  // The whole spectrum by the polynomial route, for the sweep with --eigenvalues.
  t0 = Clock::now();
  SpectrumOptions o;
  o.method = SpectrumMethod::kPolynomial;
  o.norms = false;
  for (int r = 0; r < 20; ++r) {
    for (const auto& m : ms) analyse_spectrum(m, o);
  }
  const double poly_full = seconds_since(t0) / (configs * 20);
  double worst = 0.0;
  for (size_t i = 0; i < ms.size(); ++i) worst = std::max(worst, std::abs(rho_dense[i] - rho_poly[i]));
  out << "spectrum at n = 240 (" << configs << " random k_f, k_l; T_iter = 2.4 s), one core\n"
      << std::setprecision(4) << "  dense (build A + Eigen eigensolver): " << dense * 1e3 << " ms/config, "
      << 1.0 / dense << " configs/s\n"
      << "  polynomial, spectral radius:        " << poly * 1e6 << " us/config, " << 1.0 / poly
      << " configs/s (radius only: " << certified << " of " << configs << " certified by the count)\n"
      << "  polynomial, radius from all roots:  " << all_roots * 1e6 << " us/config (" << all_roots / poly
      << " x the radius-only time; the same double in " << identical << " of " << configs << ")\n"
      << "  polynomial, all 241 eigenvalues:    " << poly_full * 1e6 << " us/config\n"
      << "  speed-up " << dense / poly << " x;  max |rho_dense - rho_poly| = " << worst << "\n";
  return {{"dense_seconds_per_config", dense},
          {"poly_seconds_per_config", poly},
          {"all_roots_seconds_per_config", all_roots},
          {"radius_only_speedup", all_roots / poly},
          {"radius_only_certified", certified},
          {"radius_only_identical", identical},
          {"poly_full_spectrum_seconds_per_config", poly_full},
          {"speedup", dense / poly},
          {"max_abs_rho_difference", worst},
          {"configs", configs}};
}

nlohmann::json bench_figure37(std::ostream& out) {
  // Figure 3.7: all eigenvalues of the 240-waypoint system for 240 values of T_iter.
  SpectrumOptions o;
  o.norms = false;
  double times[2];
  for (int route = 0; route < 2; ++route) {
    o.method = route == 0 ? SpectrumMethod::kPolynomial : SpectrumMethod::kDense;
    const auto t0 = Clock::now();
    for (int i = 1; i <= 240; ++i) analyse_spectrum(constant_gain_model(240, 0.01 * i, 0.8, 1.0), o);
    times[route] = seconds_since(t0);
  }
  out << "Figure 3.7 sweep (240 values of T_iter, all 241 eigenvalues each): polynomial "
      << std::setprecision(3) << times[0] << " s, dense " << times[1] << " s\n";
  return {{"poly_seconds", times[0]}, {"dense_seconds", times[1]}};
}

nlohmann::json bench_map(std::ostream& out, int side) {
  std::vector<double> rho(static_cast<size_t>(side) * side);
  const auto t0 = Clock::now();
  tbb::parallel_for(0, side * side, [&](int c) {
    const double kf = 0.0 + 1.5 * (c / side) / (side - 1);
    const double kl = -1.0 + 3.5 * (c % side) / (side - 1);
    rho[static_cast<size_t>(c)] =
        spectral_radius_of(constant_gain_model(240, 2.4, kf, kl), SpectrumMethod::kPolynomial);
  });
  const double t = seconds_since(t0);
  long stable = 0;
  for (double r : rho) stable += r < 1.0;
  out << side << " x " << side << " (k_f, k_l) spectral-radius map at n = 240, "
      << tbb::this_task_arena::max_concurrency() << " threads: " << std::setprecision(3) << t << " s ("
      << stable << " stable cells)\n";
  return {{"side", side},
          {"seconds", t},
          {"threads", tbb::this_task_arena::max_concurrency()},
          {"stable_cells", stable}};
}

// The worst case over the box of examples/toro_gains_uncertain.yaml (mass [-0.1, 0.2], height
// [-0.05, 0.05] m, lag [0, 0.02] s) per (k_f, k_l) cell, n = 240, T_iter = 2.4 s, as `oilc region
// --robust` maps it, on every 10th (--quick: 25th) line of its default grid (0:1.5:0.01 x -1:2.5:0.01),
// and what that makes of the default grid.
// The uncertainty block of examples/toro_gains_uncertain.yaml.
UncertaintyBox toro_uncertain_box() {
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.height_error = {-0.05, 0.05};
  box.actuation_lag = {0.0, 0.02};
  return box;
}

nlohmann::json bench_robust_region(std::ostream& out, bool quick) {
  RegionSpec spec;
  spec.base = constant_gain_model(240, 2.4, 1.0, 1.0);
  spec.kf = quick ? "0:1.5:0.25" : "0:1.5:0.1";
  spec.kl = quick ? "-1:2.5:0.25" : "-1:2.5:0.1";
  spec.progress = false;
  spec.box = toro_uncertain_box();
  const auto t0 = Clock::now();
  const RegionMap map = compute_region(spec, false);
  const double t = seconds_since(t0);
  long stable = 0;
  for (double r : map.rho) stable += r < 1.0;
  const double per_cell = t / static_cast<double>(map.cells);
  const double full = per_cell * 151.0 * 351.0;
  out << "robust region (worst case over the box of examples/toro_gains_uncertain.yaml, quick grid, n = "
         "240), "
      << map.cells << " cells, " << tbb::this_task_arena::max_concurrency()
      << " threads: " << std::setprecision(3) << t << " s (" << per_cell * 1e3 << " ms per cell, " << stable
      << " stable); the default 151 x 351 grid at "
      << "that rate: " << full << " s\n";
  return {
      {"cells", map.cells}, {"seconds", t}, {"seconds_per_cell", per_cell}, {"default_grid_seconds", full}};
}

nlohmann::json bench_large_n(std::ostream& out) {
  const int n = 100000;
  auto t0 = Clock::now();
  const double r = spectral_radius_of(constant_gain_model(n, 2.4, 0.8, 1.0), SpectrumMethod::kPolynomial);
  const double t = seconds_since(t0);
  // n = 10^6 (dt_ILC = 2.4 us) by the radius-only routes: the four-term polynomial, and the mismatch
  // polynomial of a 20 ms lag in continuous time; each the median of 5.
  const int big = 1000000;
  IterationModel lagged = constant_gain_model(big, 2.4, 1.0, 1.0);
  lagged.plant.actuation_lag = 0.02;
  double t_big[2] = {0.0, 0.0}, r_big[2] = {0.0, 0.0};
  std::string failure[2];
  for (int k = 0; k < 2; ++k) {
    std::vector<double> times;
    for (int rep = 0; rep < 5 && failure[k].empty(); ++rep) {
      t0 = Clock::now();
      try {
        r_big[k] = spectral_radius_of(k == 0 ? constant_gain_model(big, 2.4, 0.8, 1.0) : lagged,
                                      SpectrumMethod::kPolynomial);
      } catch (const NumericalError& e) {
        failure[k] = e.what();
      }
      times.push_back(seconds_since(t0));
    }
    std::sort(times.begin(), times.end());
    t_big[k] = times[times.size() / 2];
  }
  std::string refusal;
  try {
    require_dense_route_fits(n + 1);
  } catch (const ResourceLimitError& e) {
    refusal = e.what();
  }
  out << "n = 100000 by the polynomial route: " << std::setprecision(3) << t * 1e3
      << " ms (rho = " << std::setprecision(10) << r << ")\n  dense route: " << refusal << "\n"
      << "n = 1000000 radius only: four-term " << std::setprecision(3) << t_big[0] * 1e3
      << " ms (rho = " << std::setprecision(10) << r_big[0] << "), mismatch (20 ms lag) "
      << std::setprecision(3) << t_big[1] * 1e3 << " ms ("
      << (failure[1].empty() ? "rho = " + std::to_string(r_big[1]) : "failed: " + failure[1]) << ")\n";
  return {{"n", n},
          {"seconds", t},
          {"spectral_radius", r},
          {"dense_refusal", refusal},
          {"million_four_term_seconds", t_big[0]},
          {"million_four_term_rho", r_big[0]},
          {"million_mismatch_seconds", t_big[1]},
          {"million_mismatch_rho", failure[1].empty() ? nlohmann::json(r_big[1]) : nlohmann::json(nullptr)},
          {"million_mismatch_failure", failure[1]}};
}

}  // namespace

ProgramOutput run_program(const std::vector<std::string>& argv) {
  ProgramOutput r;
  if (argv.empty() || argv[0].empty()) {
    r.error = "no program given";
    return r;
  }
  int fds[2];
  if (::pipe(fds) != 0) {
    r.error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    r.error = "cannot run '" + argv[0] + "': " + std::strerror(rc);
    return r;
  }
  std::array<char, 4096> buf{};
  while (true) {
    const ssize_t k = ::read(fds[0], buf.data(), buf.size());
    if (k > 0) {
      r.output.append(buf.data(), static_cast<size_t>(k));
    } else if (k == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      r.error = std::string("waitpid: ") + std::strerror(errno);
      return r;
    }
  }
  if (WIFEXITED(status)) {
    r.status = WEXITSTATUS(status);
  } else {
    r.error = "'" + argv[0] + "' was killed by signal " + std::to_string(WTERMSIG(status));
  }
  return r;
}

namespace {

nlohmann::json bench_numpy(std::ostream& out, const BenchOptions& o) {
  if (o.numpy_script.empty()) return nullptr;
  const int count = 20;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> kf(0.3, 1.0), kl(0.1, 1.8);
  std::vector<Eigen::MatrixXd> As;
  std::vector<double> ours;
  for (int i = 0; i < count; ++i) {
    const double f = kf(rng), l = kl(rng);  // the same order as the timing loop below
    As.push_back(build_iteration_matrix(constant_gain_model(240, 2.4, f, l)));
  }
  const auto t0 = Clock::now();
  for (const auto& A : As) ours.push_back(spectral_radius(dense_eigenvalues(A)));
  const double eigen_time = seconds_since(t0) / count;
  char path[] = "/tmp/oilc_bench_XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd < 0) return {{"error", "cannot create a temporary file"}};
  ::close(fd);
  {
    std::ofstream f(path, std::ios::binary);
    const int64_t header[2] = {count, As[0].rows()};
    f.write(reinterpret_cast<const char*>(header), sizeof header);
    for (const auto& A : As) {
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = A;
      f.write(reinterpret_cast<const char*>(R.data()),
              static_cast<std::streamsize>(R.size() * sizeof(double)));
    }
  }
  // --python is one program, not a shell command line: it is run with an argument vector.
  const ProgramOutput run = run_program({o.python, o.numpy_script, path});
  std::remove(path);
  const std::string& text = run.output;
  std::string failure;
  if (!run.error.empty()) {
    failure = run.error;
  } else if (run.status != 0) {
    failure =
        "'" + o.python + "' exited with status " + std::to_string(run.status) + ": " + text.substr(0, 200);
  }
  nlohmann::json j;
  if (failure.empty()) {
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      failure = "unreadable output: " + text.substr(0, 200);
    }
  }
  if (!failure.empty()) {
    out << "numpy: not available (" << failure << ")\n";
    return {{"error", failure.substr(0, 500)}};
  }
  double worst = 0.0;
  for (int i = 0; i < count; ++i)
    worst = std::max(worst, std::abs(j["spectral_radii"][i].get<double>() - ours[i]));
  const double np_time = j["seconds_per_matrix"];
  const double poly = [&] {
    const auto t1 = Clock::now();
    for (int r = 0; r < 50; ++r) {
      std::mt19937 g(11);
      for (int i = 0; i < count; ++i) {
        const double a = kf(g), b = kl(g);
        spectral_radius_of(constant_gain_model(240, 2.4, a, b), SpectrumMethod::kPolynomial);
      }
    }
    return seconds_since(t1) / (50 * count);
  }();
  out << "numpy.linalg.eigvals (numpy " << j["numpy"].get<std::string>() << ") on the same " << count
      << " matrices (241 x 241): " << std::setprecision(4) << np_time * 1e3 << " ms/matrix; Eigen "
      << eigen_time * 1e3 << " ms/matrix; polynomial route " << poly * 1e6
      << " us/config; max |rho_numpy - rho_eigen| = " << worst << "\n";
  return {{"numpy_version", j["numpy"]},
          {"numpy_seconds_per_matrix", np_time},
          {"eigen_seconds_per_matrix", eigen_time},
          {"poly_seconds_per_config", poly},
          {"max_abs_rho_difference", worst}};
}

}  // namespace

// The mismatch model: its fast route against dense on random lagged / delayed plants at
// n = 240, and a robust worst case over a 5 x 5 x 5 x 4 box plus refinement.
nlohmann::json bench_mismatch(std::ostream& out, int configs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> kf(0.3, 1.0), kl(0.1, 1.8), u(0.0, 1.0);
  std::vector<IterationModel> ms;
  for (int i = 0; i < configs; ++i) {
    const double f = kf(rng), l = kl(rng);
    IterationModel m = constant_gain_model(240, 2.4, f, l);
    m.plant.actuation_lag = 0.03 * u(rng);
    m.plant.mass_error = 0.4 * u(rng) - 0.2;
    m.plant.height_error = 0.1 * u(rng) - 0.05;
    m.plant.sample_time = 0.001;
    m.plant.delay_samples = static_cast<int>(4 * u(rng));
    ms.push_back(m);
  }
  std::vector<double> rho_dense(ms.size()), rho_poly(ms.size());
  auto t0 = Clock::now();
  for (size_t i = 0; i < ms.size(); ++i) rho_dense[i] = spectral_radius_of(ms[i], SpectrumMethod::kDense);
  const double dense = seconds_since(t0) / configs;
  t0 = Clock::now();
  for (size_t i = 0; i < ms.size(); ++i) rho_poly[i] = spectral_radius_of(ms[i], SpectrumMethod::kPolynomial);
  const double poly = seconds_since(t0) / configs;
  double worst = 0.0;
  for (size_t i = 0; i < ms.size(); ++i) worst = std::max(worst, std::abs(rho_dense[i] - rho_poly[i]));
  // Every root (the route before the radius-only one), end to end as above, and the root finding
  // alone on the same polynomials: all roots against the radius-only route.
  use_radius_only_routes(false);
  std::vector<double> rho_all(ms.size());
  t0 = Clock::now();
  for (size_t i = 0; i < ms.size(); ++i) rho_all[i] = spectral_radius_of(ms[i], SpectrumMethod::kPolynomial);
  const double all_roots = seconds_since(t0) / configs;
  use_radius_only_routes(true);
  std::vector<SplitPolynomial> ps;
  for (const IterationModel& x : ms) {
    const WaypointInterval w = waypoint_interval(x.waypoint_duration(), x.b, x.kxi);
    ps.push_back(mismatch_polynomial(plant_block(x.plant, w, x.mode), w, x.n, x.kf_ss, x.kl_lateral));
  }
  t0 = Clock::now();
  for (const SplitPolynomial& p : ps) all_roots_spectral_radius(p);
  const double roots_only = seconds_since(t0) / configs;
  long certified = 0, identical = 0;
  const int reps = 10;
  t0 = Clock::now();
  for (int r = 0; r < reps; ++r) {
    for (size_t i = 0; i < ps.size(); ++i) {
      const RadiusOnly x = radius_only(ps[i]);
      if (r == 0) {
        certified += x.certified;
        identical += x.spectral_radius == rho_all[i];
      }
    }
  }
  const double radius_only_time = seconds_since(t0) / (configs * reps);
  IterationModel m = constant_gain_model(240, 2.4, 1.0, 1.0);
  m.plant.sample_time = 0.001;
  UncertaintyBox box;
  box.mass_error = {-0.1, 0.2};
  box.height_error = {-0.05, 0.05};
  box.actuation_lag = {0.0, 0.02};
  box.delay_samples = {0, 3};
  t0 = Clock::now();
  const WorstCase w = worst_case(m, box, RobustOptions{});
  const double robust = seconds_since(t0);
  use_radius_only_routes(false);
  t0 = Clock::now();
  const WorstCase w_all = worst_case(m, box, RobustOptions{});
  const double robust_all = seconds_since(t0);
  use_radius_only_routes(true);
  out << std::setprecision(3)
      << "mismatch model, n = 240, sampled at 1 ms, random lag/delay/mass/height errors (" << configs
      << " configs), one core\n"
      << "  dense " << dense * 1e3 << " ms, split polynomial " << poly * 1e3 << " ms per spectral radius ("
      << dense / poly << "x); max |rho_dense - rho_poly| = " << worst << "\n"
      << "  split polynomial by all roots " << all_roots * 1e3 << " ms per spectral radius ("
      << all_roots / poly << " x the radius-only time, plant blocks and polynomials included)\n"
      << "  root finding alone: all roots " << roots_only * 1e3 << " ms, radius only "
      << radius_only_time * 1e6 << " us (" << roots_only / radius_only_time << "x; " << certified << " of "
      << configs << " certified, the same double as all roots in " << identical << ")\n"
      << "  robust worst case, k_f = k_l = 1, 5 x 5 x 5 x 4 grid + BOBYQA (" << w.evaluations
      << " spectra): " << robust << " s, worst rho " << std::setprecision(15) << w.spectral_radius
      << std::setprecision(3) << "; by all roots " << robust_all << " s (" << robust_all / robust
      << "x), worst rho " << std::setprecision(15) << w_all.spectral_radius << "\n";
  out << std::setprecision(6);
  return {{"dense_ms", dense * 1e3},
          {"poly_ms", poly * 1e3},
          {"all_roots_ms", all_roots * 1e3},
          {"root_finding_all_roots_ms", roots_only * 1e3},
          {"root_finding_radius_only_ms", radius_only_time * 1e3},
          {"radius_only_certified", certified},
          {"radius_only_identical", identical},
          {"max_rho_difference", worst},
          {"robust_seconds", robust},
          {"robust_all_roots_seconds", robust_all},
          {"robust_evaluations", w.evaluations},
          {"robust_worst_rho", w.spectral_radius},
          {"robust_all_roots_worst_rho", w_all.spectral_radius}};
}

// Per-phase gains (k_f = 1 in SS, 0.5 in DS: no polynomial route) at growing n: the dense route
// against the matrix-free Arnoldi route, one axis and the turning plane with the TORO gains.
nlohmann::json bench_arnoldi(std::ostream& out, bool quick) {
  nlohmann::json rows = nlohmann::json::array();
  out << "per-phase gains (k_f 1 / 0.5, T_iter = 2.4 s): dense vs matrix-free Arnoldi (Spectra), one core\n";
  const std::vector<int> sizes =
      quick ? std::vector<int>{240, 480, 4800} : std::vector<int>{240, 480, 960, 1920, 4800, 24000};
  for (bool planar : {false, true}) {
    for (int n : sizes) {
      if (planar && n > (quick ? 480 : 1920)) continue;
      IterationModel m = constant_gain_model(n, 2.4, 1.0, 1.0);
      m.kf_ds = 0.5;
      if (planar) {
        m.kl_lateral = 0.5;
        m.turn_angle = 10.0 * M_PI / 180.0;
      }
      const long dim = iteration_matrix_dimension(m);
      auto t0 = Clock::now();
      const ArnoldiSpectrum a = arnoldi_spectrum(m);
      const double t_arnoldi = seconds_since(t0);
      nlohmann::json row = {{"n", n},
                            {"planar", planar},
                            {"dimension", dim},
                            {"arnoldi_seconds", t_arnoldi},
                            {"arnoldi_products", a.products},
                            {"rho", a.spectral_radius},
                            {"rho_uncertainty", a.rho_uncertainty}};
      out << "  " << (planar ? "plane, 10 deg, k_l 1 / 0.5" : "one axis, k_l 1") << ", n = " << n
          << " (dimension " << dim << "): arnoldi " << std::setprecision(3) << t_arnoldi * 1e3 << " ms ("
          << a.products << " products), rho = " << std::setprecision(12) << a.spectral_radius << " +- "
          << std::setprecision(2) << a.rho_uncertainty;
      if (dim <= 2000) {
        t0 = Clock::now();
        const double dense = spectral_radius_of(m, SpectrumMethod::kDense);
        const double t_dense = seconds_since(t0);
        row["dense_seconds"] = t_dense;
        row["abs_rho_difference"] = std::abs(dense - a.spectral_radius);
        out << "; dense " << std::setprecision(3) << t_dense * 1e3
            << " ms, |delta rho| = " << std::setprecision(2) << std::abs(dense - a.spectral_radius);
      }
      out << "\n";
      rows.push_back(row);
    }
  }
  out << std::setprecision(6);
  return rows;
}

// What the cost estimates that refuse long work (sweeps/work_cost.h) say against the time the
// same work takes here: estimate / measured above 1 is conservative; below 1 the limits would let
// through more than they promise. Six cases: a dense spectrum (per-phase k_f), one with the
// transient search of its powers, the robust search of the README (`oilc robust --gains
// examples/toro_gains_uncertain.yaml`), `oilc tune` and its Pareto front on that file, and a
// nominal region of radius-only cells.
nlohmann::json bench_estimates(std::ostream& out, bool quick) {
  nlohmann::json rows = nlohmann::json::array();
  auto report = [&](const std::string& name, const WorkEstimate& e, double measured) {
    out << "  " << std::left << std::setw(46) << name << std::right << std::setprecision(3) << " estimated "
        << e.seconds() << " s, measured " << measured << " s: estimate / measured " << e.seconds() / measured
        << "\n";
    rows.push_back({{"case", name},
                    {"estimated_seconds", e.seconds()},
                    {"measured_seconds", measured},
                    {"ratio", e.seconds() / measured},
                    {"workers", e.workers}});
  };
  out << "cost estimates against measured times (" << tbb::this_task_arena::max_concurrency()
      << " threads)\n";
  {
    const int n = quick ? 480 : 1000;
    IterationModel m = constant_gain_model(n, 2.4, 1.0, 0.5);
    m.kf_ds = 0.5;
    SpectrumOptions so;
    so.method = SpectrumMethod::kDense;
    so.norms = false;
    const auto t0 = Clock::now();
    analyse_spectrum(m, so);
    report("dense spectrum, k_f 1 / 0.5, n = " + std::to_string(n), spectrum_cost(m, SpectrumMethod::kDense),
           seconds_since(t0));
  }
  {
    // The transient search of `oilc check`: measured-error learning under a 15 ms lag contracts
    // slowly (rho 0.98), so every power up to --max-power is taken.
    const int n = quick ? 240 : 480, powers = 20;
    IterationModel m = constant_gain_model(n, 2.4, 1.0, 0.5);
    m.kf_ds = 0.5;
    m.kl_sagittal = 1.0;
    m.plant.actuation_lag = 0.015;
    SpectrumOptions so;
    so.max_power = powers;
    const auto t0 = Clock::now();
    analyse_spectrum(m, so);
    report("spectrum + " + std::to_string(powers) + " powers, lag 15 ms, n = " + std::to_string(n),
           spectrum_cost(m, SpectrumMethod::kAuto, true, powers), seconds_since(t0));
  }
  {
    // examples/toro_gains_uncertain.yaml: T_SS 0.9 s, T_DS 0.3 s, dt_ILC 10 ms, k_f 1 / 0.5,
    // k_l 1 (sagittal) / 0.5 (lateral), commanded, and its box.
    IterationModel m = constant_gain_model(240, 2.4, 1.0, 0.5);
    m.kf_ds = 0.5;
    m.kl_sagittal = 1.0;
    m.mode = ErrorSignal::kCommanded;
    const UncertaintyBox box = toro_uncertain_box();
    RobustOptions o;
    if (quick) o.grid = 3;
    const auto t0 = Clock::now();
    robust_analysis(m, box, o);
    report("robust, toro_gains_uncertain box, grid " + std::to_string(o.grid), robust_cost(m, box, o),
           seconds_since(t0));
  }
  {
    // `oilc tune --gains examples/toro_gains_uncertain.yaml` (k_l on both axes over the box's quick
    // grid) and its Pareto front as docs/gain-selection.md runs it (--points 6 --kl-range 0.05:0.8).
    TuningSpec spec;
    spec.base = constant_gain_model(240, 2.4, 1.0, 0.5);
    spec.base.kf_ds = 0.5;
    spec.base.kl_sagittal = 1.0;
    spec.base.mode = ErrorSignal::kCommanded;
    spec.box = toro_uncertain_box();
    spec.max_evaluations = quick ? 20 : 200;
    auto t0 = Clock::now();
    tune_gains(spec);
    report("tune, toro_gains_uncertain box, " + std::to_string(spec.max_evaluations) + " evaluations",
           tuning_cost(spec), seconds_since(t0));
    ParetoSpec front;
    front.tuning = spec;
    front.tuning.kl_lo = 0.05;
    front.tuning.kl_hi = 0.8;
    front.points = quick ? 3 : 6;
    t0 = Clock::now();
    pareto_front(front);
    report("Pareto front, toro_gains_uncertain box, " + std::to_string(front.points) + " points",
           tuning_cost(front.tuning, &front), seconds_since(t0));
  }
  {
    RegionSpec spec;
    spec.base = constant_gain_model(240, 2.4, 1.0, 1.0);
    spec.kf = quick ? "0:1.5:0.0075" : "0:1.5:0.0015";
    spec.kl = quick ? "-1:2.5:0.0175" : "-1:2.5:0.0035";
    spec.progress = false;
    const auto t0 = Clock::now();
    const RegionMap map = compute_region(spec);  // with its exact rows, as `oilc region` computes it
    report("nominal region, " + std::to_string(map.cells) + " cells, n = 240", region_cost(spec, false),
           seconds_since(t0));
  }
  out << std::setprecision(6);
  return rows;
}

nlohmann::json run_benchmarks(const BenchOptions& o, std::ostream& out) {
  const auto limit = limit_threads(o.threads);
  nlohmann::json j;
  j["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}};
  j["simulation"] = bench_simulation(out);
  j["humanoid"] = bench_humanoid(out, o.quick);
  j["routes"] = bench_routes(out, o.quick ? 10 : 40);
  j["figure_3_7"] = bench_figure37(out);
  j["map"] = bench_map(out, o.quick ? 200 : 1000);
  j["robust_region"] = bench_robust_region(out, o.quick);
  j["large_n"] = bench_large_n(out);
  j["mismatch"] = bench_mismatch(out, o.quick ? 10 : 40);
  j["arnoldi"] = bench_arnoldi(out, o.quick);
  j["numpy"] = bench_numpy(out, o);
  j["estimates"] = bench_estimates(out, o.quick);
  return j;
}

}  // namespace oilc
