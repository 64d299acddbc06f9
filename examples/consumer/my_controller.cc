// A robot controller's use of oilc, built against the installed package: the VRP learner of
// Algorithm 1 in a 1 kHz control loop, and the check of its gains with the analysis library.
//
//   my_controller [--kf KF] [--kl KL] [--margin M]
//
// Exit status 0: the gains pass (rho <= 1 - M) and the loop allocated nothing per sample;
// 1: the gains fail the check or the loop allocated; 2: bad arguments.
#include <oilc/oilc.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

// Count every heap allocation of the process (the real-time loop must make none).
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

int main(int argc, char** argv) {
  double kf = 0.9, kl = 0.8, margin = 0.05;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    double* target = std::strcmp(argv[i], "--kf") == 0       ? &kf
                     : std::strcmp(argv[i], "--kl") == 0     ? &kl
                     : std::strcmp(argv[i], "--margin") == 0 ? &margin
                                                             : nullptr;
    if (!target || !has_value) {
      std::fprintf(stderr, "usage: my_controller [--kf KF] [--kl KL] [--margin M]\n");
      return 2;
    }
    char* end = nullptr;
    *target = std::strtod(argv[++i], &end);
    if (*end != '\0' || !std::isfinite(*target)) {
      std::fprintf(stderr, "my_controller: %s: expected a finite number\n", argv[i - 1]);
      return 2;
    }
  }
  try {
    // The walking pattern of the robot: the thesis's timing (T_SS 0.9 s, T_DS 0.3 s), so one
    // iteration (two steps) is T_iter = 2.4 s, learned every dt_ILC = 10 ms.
    oilc::WalkParameters walk;
    walk.iterations = 4;
    const oilc::StepPlan plan(walk);
    oilc::LearnerSettings settings;
    settings.dt_ilc = 0.01;
    settings.dt_s = 0.001;  // the 1 kHz control loop
    settings.ticks_per_waypoint = 10;
    settings.waypoints = static_cast<int>(std::lround(plan.iteration_duration() / settings.dt_ilc));
    settings.gains = {kf, kf, kl, kl};

    // 1. The gain check, as in the robot's CI: rho of the lifted iteration matrix.
    const oilc::IterationModel model =
        oilc::constant_gain_model(settings.waypoints, plan.iteration_duration(), kf, kl);
    const double rho = oilc::spectral_radius_of(model);
    std::printf("oilc %s: n = %d, T_iter = %.3f s, k_f = %g, k_l = %g: rho = %.6g\n", OILC_VERSION,
                settings.waypoints, plan.iteration_duration(), kf, kl, rho);

    // 2. The learner in the control loop on a simulated signal: the robot's measured VRP lags
    //    the learned one by a constant 5 mm lateral offset (a steady side push).
    const long ticks_per_iteration = static_cast<long>(settings.waypoints) * settings.ticks_per_waypoint;
    const long ticks = 3 * ticks_per_iteration;
    oilc::VrpOilcLearner learner(settings,
                                 plan.waypoint_samples(settings.dt_ilc, 6L * settings.waypoints + 10));
    const Eigen::Vector2d push(0.0, 0.005);
    oilc::ErrorSample last;
    double last_iteration_error = 0.0;  // largest |v_d - v_m| in the last iteration [m]
    long allocations = 0;
    for (long tick = 0; tick < ticks; ++tick) {
      if (tick == 1) allocations = g_allocations.load();  // the first update may set up
      const double t = plan.oilc_start() + static_cast<double>(tick) * settings.dt_s;
      const oilc::PlanSample desired = plan.evaluate(t, false);
      const oilc::LearnedReference ref = learner.update(tick, desired, last);
      const Eigen::Vector2d measured = ref.vrp.head<2>() + push;
      last.measured = desired.vrp.head<2>() - measured;
      last.commanded = desired.vrp.head<2>() - ref.vrp.head<2>();
      if (!ref.vrp.allFinite() || !ref.dcm.allFinite()) {
        std::printf("learner produced a non-finite reference at tick %ld\n", tick);
        return 1;
      }
      if (tick >= ticks - ticks_per_iteration)
        last_iteration_error = std::max(last_iteration_error, last.measured.norm());
    }
    allocations = g_allocations.load() - allocations;
    // Where the learning settles for a constant offset d: u = k_f u + k_l (-u - d) at every
    // waypoint, so v_d - v_m = -d (1 - k_f) / (1 - k_f + k_l).
    const double settled = push.norm() * std::abs(1.0 - kf) / std::abs(1.0 - kf + kl);
    std::printf(
        "loop: %ld ticks at 1 kHz, %ld heap allocations after the first tick; |v_d - v_m| in the last "
        "iteration up to %.4g m (settles at %.4g m; the push is %.3g m)\n",
        ticks, allocations, last_iteration_error, settled, push.norm());
    if (allocations != 0) {
      std::printf("loop FAILED: the learner allocated in the control loop\n");
      return 1;
    }
    if (!(rho <= 1.0 - margin)) {
      std::printf("gain check FAILED: rho = %.6g > 1 - margin = %.3g (the learning %s)\n", rho, 1.0 - margin,
                  rho >= 1.0 ? "diverges" : "converges too slowly for the margin");
      return 1;
    }
    std::printf("gain check passed: rho = %.6g <= 1 - margin = %.3g\n", rho, 1.0 - margin);
    return 0;
  } catch (const oilc::InputError& e) {
    std::fprintf(stderr, "my_controller: %s\n", e.what());
    return 2;
  }
}
